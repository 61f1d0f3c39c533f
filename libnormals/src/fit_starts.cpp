#include "fit_starts.h"

#include <vector>

#include "fan_gatherer.h"
#include "parallel.h"

namespace normals::detail {
namespace {

// Vertex v's Max terms as corner_weight gives them for a triangle (twice its area over the product of the
// corner's squared edge lengths, times its unit normal) without corner_weight's power-of-two rescaling, which
// changes no bit while every quantity stays a normal double, summed in the canonical order (sum_canonically),
// so the same bits in any input order; false (the careful path decides) where an edge or the weight might
// leave the normal range, at a polygon, for fewer than two faces (one face's normal stands as it is) and where
// the sum is not nonzero. `terms`: scratch.
template <class T>
bool canonical_max_normal(const MeshView<T>& mesh, const VertexCorners& adjacency, const PrecomputedFaces& faces,
                          std::size_t v, std::vector<WeightedTerm>& terms, Vec3d& normal) {
  terms.clear();
  const Vec3d p = to_double(mesh.positions[v]);
  for (Index e = adjacency.offsets[v]; e < adjacency.offsets[v + 1]; ++e) {
    const Index face = adjacency.faces[e];
    const FaceNormal f = faces(face);
    if (f.normal == Vec3d{}) continue;  // a degenerate face contributes nothing
    const Index first = mesh.face_offsets[face];
    if (mesh.face_offsets[face + 1] - first != 3) return false;
    const Index local = adjacency.corners[e] - first;
    const Vec3d e1 = to_double(mesh.positions[mesh.face_indices[first + (local == 2 ? 0 : local + 1)]]) - p;
    const Vec3d e2 = to_double(mesh.positions[mesh.face_indices[first + (local == 0 ? 2 : local - 1)]]) - p;
    const double m1 = max_abs_component(e1), m2 = max_abs_component(e2), twice_area = 2 * f.area;
    if (!(m1 > 0x1p-250 && m1 < 0x1p+250 && m2 > 0x1p-250 && m2 < 0x1p+250)) return false;
    if (!(twice_area > 0x1p-900 && twice_area < 0x1p+900)) return false;
    const double weight = twice_area / (dot(e1, e1) * dot(e2, e2));
    if (!(weight > 0x1p-1000 && weight < 0x1p+1000)) return false;
    terms.push_back({weight * f.normal, weight});
  }
  Accumulator sum;
  if (terms.size() < 2 || sum_canonically(terms, sum) != Verdict::nonzero) return false;
  normal = normalized_or_zero(sum.sum);
  return true;
}

}  // namespace

template <class T>
FitStarts max_fit_starts(const MeshView<T>& mesh, const VertexCorners& adjacency, int threads,
                         const NormalsWorkspace& scratch) {
  const std::size_t vertices = mesh.vertex_count();
  FitStarts starts{std::vector<Vec3d>(vertices), std::vector<NormalStatus>(vertices),
                   std::vector<std::uint8_t>(vertices)};
  const PrecomputedFaces faces{scratch.face_vectors, scratch.face_scalars};
  parallel_for(vertices, threads, 1 << 13, [&](int, std::size_t begin, std::size_t end) {
    FanGatherer<T, PrecomputedFaces> careful(mesh, adjacency, Weighting::max, faces);
    std::vector<WeightedTerm> terms;
    for (std::size_t v = begin; v < end; ++v) {
      if (canonical_max_normal(mesh, adjacency, faces, v, terms, starts.normals[v])) {
        starts.status[v] = NormalStatus::ok;
        starts.refinable[v] = 1;
        continue;
      }
      bool refinable;
      const VertexResult r = careful.fit_start(v, refinable);
      starts.normals[v] = r.normal;
      starts.status[v] = r.status;
      starts.refinable[v] = refinable;
    }
  });
  return starts;
}

template FitStarts max_fit_starts(const MeshView<float>&, const VertexCorners&, int, const NormalsWorkspace&);
template FitStarts max_fit_starts(const MeshView<double>&, const VertexCorners&, int, const NormalsWorkspace&);

}  // namespace normals::detail
