#include "fit_starts.h"

#include <algorithm>
#include <limits>

#include "face_terms.h"
#include "fan_gatherer.h"
#include "parallel.h"

namespace normals::detail {
namespace {

// The sum of vertex v's stored Max terms (compute_face_terms's) in order of value, so that it does not depend on
// the order of faces or vertices in the input, and its direction: false (the careful path decides) unless every
// term is finite and the sum plainly nonzero. `terms`: scratch.
bool sorted_max_normal(const VertexCorners& adjacency, const NormalsWorkspace& scratch, std::size_t v,
                       std::vector<FaceTerm>& terms, Vec3d& normal) {
  terms.clear();
  for (Index e = adjacency.offsets[v]; e < adjacency.offsets[v + 1]; ++e) {
    const FaceTerm& face = scratch.face_terms[adjacency.faces[e]];
    const double w = scratch.corner_weights[adjacency.corners[e]];
    const FaceTerm term{w * face[0], w * face[1], w * face[2], w * face[3]};
    if (!(term[3] <= std::numeric_limits<double>::max())) return false;  // NaN or Inf: no order of those
    if (term[3] > 0) terms.push_back(term);                              // else a degenerate face's
  }
  std::sort(terms.begin(), terms.end());
  FaceTerm sum{};
  for (const FaceTerm& t : terms)
    for (int k = 0; k < 4; ++k) sum[k] += t[k];
  if (!plainly_nonzero(sum, adjacency.offsets[v + 1] - adjacency.offsets[v])) return false;
  normal = normalized_or_zero(Vec3d{sum[0], sum[1], sum[2]});
  return true;
}

}  // namespace

template <class T>
FitStarts max_fit_starts(const MeshView<T>& mesh, const VertexCorners& adjacency, int threads,
                         NormalsWorkspace& scratch) {
  const std::size_t vertices = mesh.vertex_count();
  FitStarts starts{std::vector<Vec3d>(vertices), std::vector<NormalStatus>(vertices)};
  compute_face_terms(mesh, Weighting::max, threads, scratch);
  const auto large = large_face_normals(mesh);
  parallel_for(vertices, threads, 1 << 13, [&](int, std::size_t begin, std::size_t end) {
    FanGatherer<T, RecomputedFaces<T>> careful(mesh, adjacency, Weighting::max, {&mesh, &large});
    std::vector<FaceTerm> terms;
    for (std::size_t v = begin; v < end; ++v) {
      if (sorted_max_normal(adjacency, scratch, v, terms, starts.normals[v])) {
        starts.status[v] = NormalStatus::ok;
        continue;
      }
      const VertexResult r = careful.fit_start(v);
      starts.normals[v] = r.normal;
      starts.status[v] = r.status;
    }
  });
  return starts;
}

template FitStarts max_fit_starts(const MeshView<float>&, const VertexCorners&, int, NormalsWorkspace&);
template FitStarts max_fit_starts(const MeshView<double>&, const VertexCorners&, int, NormalsWorkspace&);

}  // namespace normals::detail
