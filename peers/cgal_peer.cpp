#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Surface_mesh.h>

#include "peers.h"

namespace normals::peers {
namespace {

class CgalPeer : public Peer {
 public:
  explicit CgalPeer(const PolygonMesh& source) {
    std::vector<Mesh::Vertex_index> handles;
    for (const Vec3d& p : source.positions) handles.push_back(mesh_.add_vertex(Kernel::Point_3(p.x, p.y, p.z)));
    for (std::size_t f = 0; f < source.face_count(); ++f) {
      const Index* c = source.face_indices.data() + source.face_offsets[f];
      const Index size = source.face_offsets[f + 1] - source.face_offsets[f];
      for (Index k = 1; k + 1 < size; ++k) mesh_.add_face(handles[c[0]], handles[c[k]], handles[c[k + 1]]);
    }
    normals_ = mesh_.add_property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:normal", CGAL::NULL_VECTOR).first;
  }
  void compute_vertex_normals() override { CGAL::Polygon_mesh_processing::compute_vertex_normals(mesh_, normals_); }
  void vertex_normals(std::span<Vec3d> out) const override {
    for (std::size_t v = 0; v < out.size(); ++v) {
      const Kernel::Vector_3 n = normals_[Mesh::Vertex_index(static_cast<Mesh::size_type>(v))];
      out[v] = {n.x(), n.y(), n.z()};
    }
  }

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

}  // namespace normals::peers
