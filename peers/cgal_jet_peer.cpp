// CGAL's jet fitting (Monge_via_jet_fitting, Cazals & Pouget) as a normal method: the peer of our jet. Each
// vertex's fit is over the same neighbourhood ours uses, the two-ring, widened ring by ring while it has fewer
// points than the jet of degree d needs with three to spare; the normal is the Monge normal, turned to agree
// with the one-ring's area-weighted normal (the fit's sign is arbitrary). Where no fit is possible (an isolated
// vertex, too few points even at the fourth ring) the area-weighted normal stays.
#include <algorithm>
#include <vector>

#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>

#include "normals/vertex_corners.h"
#include "normals/vertex_normals.h"
#include "peers.h"

namespace normals::peers {
namespace {

class CgalJetPeer : public Peer {
 public:
  CgalJetPeer(const PolygonMesh& mesh, int degree)
      : mesh_(mesh), adjacency_(build_vertex_corners(view(mesh_))), degree_(degree), normals_(mesh.vertex_count()) {}

  void compute_vertex_normals() override {
    per_vertex_normals(view(mesh_), adjacency_, {Weighting::area, 1}, std::span(normals_));
    const std::size_t needed = static_cast<std::size_t>((degree_ + 1) * (degree_ + 2) / 2 + 3);
    std::vector<Index> ring;
    std::vector<std::uint32_t> in_ring(mesh_.vertex_count(), 0);
    std::vector<Kernel::Point_3> points;
    for (std::size_t v = 0; v < mesh_.vertex_count(); ++v) {
      if (adjacency_.offsets[v] == adjacency_.offsets[v + 1]) continue;
      const auto stamp = static_cast<std::uint32_t>(v + 1);
      in_ring[v] = stamp;
      ring.assign(1, static_cast<Index>(v));
      std::size_t outer = 0;
      for (int rings = 0; rings < 4 && (rings < 2 || ring.size() < needed); ++rings) {
        const std::size_t inner = ring.size();
        for (std::size_t k = outer; k < inner; ++k)
          for (Index e = adjacency_.offsets[ring[k]]; e < adjacency_.offsets[ring[k] + 1]; ++e) {
            const Index face = adjacency_.faces[e];
            for (Index c = mesh_.face_offsets[face]; c < mesh_.face_offsets[face + 1]; ++c) {
              const Index w = mesh_.face_indices[c];
              if (in_ring[w] != stamp) {
                in_ring[w] = stamp;
                ring.push_back(w);
              }
            }
          }
        outer = inner;
      }
      if (ring.size() < needed) continue;
      points.clear();  // the vertex first: the Monge form is computed there
      for (const Index w : ring) points.emplace_back(mesh_.positions[w].x, mesh_.positions[w].y, mesh_.positions[w].z);
      const Vec3d n0 = normals_[v];
      Fitting::Monge_form monge = fitting_(points.begin(), points.end(), degree_, 1);
      monge.comply_wrt_given_normal(Kernel::Vector_3(n0.x, n0.y, n0.z));
      const Kernel::Vector_3 n = monge.normal_direction();
      const Vec3d fitted = normalized_or_zero(Vec3d{n.x(), n.y(), n.z()});
      if (fitted != Vec3d{}) normals_[v] = fitted;
    }
  }

  void vertex_normals(std::span<Vec3d> out) const override { std::copy(normals_.begin(), normals_.end(), out.begin()); }

 private:
  using Kernel = CGAL::Simple_cartesian<double>;
  using Fitting = CGAL::Monge_via_jet_fitting<Kernel>;
  const PolygonMesh& mesh_;
  VertexCorners adjacency_;
  int degree_;
  std::vector<Vec3d> normals_;
  Fitting fitting_;
};

}  // namespace

std::unique_ptr<Peer> make_cgal_jet_peer(const PolygonMesh& mesh, int degree) {
  return std::make_unique<CgalJetPeer>(mesh, degree);
}

}  // namespace normals::peers
