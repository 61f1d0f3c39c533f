#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Surface_mesh.h>

#include "peers.h"

namespace normals::bench {
namespace {

class CgalPeer : public Peer {
 public:
  explicit CgalPeer(const PolygonMesh& source) {
    std::vector<Mesh::Vertex_index> handles;
    for (const Vec3d& p : source.positions) handles.push_back(mesh_.add_vertex(Kernel::Point_3(p.x, p.y, p.z)));
    for (std::size_t f = 0; f < source.face_count(); ++f) {
      const Index* c = source.face_indices.data() + source.face_offsets[f];
      mesh_.add_face(handles[c[0]], handles[c[1]], handles[c[2]]);
    }
    normals_ = mesh_.add_property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:normal", CGAL::NULL_VECTOR).first;
  }
  void compute_vertex_normals() override { CGAL::Polygon_mesh_processing::compute_vertex_normals(mesh_, normals_); }

 private:
  using Kernel = CGAL::Epick;
  using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
  Mesh mesh_;
  Mesh::Property_map<Mesh::Vertex_index, Kernel::Vector_3> normals_;
};

}  // namespace

std::unique_ptr<Peer> make_cgal_peer(const PolygonMesh& mesh) {
  return std::make_unique<CgalPeer>(mesh);
}

}  // namespace normals::bench
