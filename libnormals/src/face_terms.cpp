#include "face_terms.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "geometry.h"
#include "parallel.h"

namespace normals::detail {
namespace {

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

FaceTerm term_of(Vec3d v) {
  return {v.x, v.y, v.z, std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z)};
}

// A face the fast formulas do not cover (a polygon, or a triangle whose edges need rescaling): the careful
// face normal and corner weights, as FanGatherer would compute them. Returns whether it is degenerate.
template <class T>
bool careful_face_terms(const MeshView<T>& mesh, Weighting weighting, Index face, FaceTerm& term,
                        std::span<double> corner_weights) {
  const Index first = mesh.face_offsets[face];
  const Index last = mesh.face_offsets[face + 1];
  const FaceNormal f = face_normal(mesh.positions, mesh.face_indices.subspan(first, last - first));
  if (f.normal == Vec3d{}) {
    term = {};
    return true;
  }
  term = term_of(f.normal);
  if (weighting == Weighting::area)
    term = std::isfinite(f.area) ? term_of(f.area * f.normal) : FaceTerm{not_a_number, 0, 0, not_a_number};
  if (!corner_weights.empty())
    for (Index c = first; c < last; ++c) corner_weights[c] = corner_weight(mesh, weighting, face, c, f.normal, f.area);
  return false;
}

// Faces [begin, end), all triangles, in a loop without branches so that it vectorizes: the arithmetic of
// triangle_cross where no rescaling is needed, written with selects. A face it cannot judge that way (edges
// needing rescaling, subnormal or non-finite squares) gets a NaN term, to be redone carefully by the caller.
// For angle weights it leaves cosines in the corner weights and |cross| in `sines` (0 and 1 for degenerate
// faces, -1 for the marked ones). Returns the number of degenerate faces among the others.
// Not inlined: inlined into a worker lambda, GCC 12 stops vectorizing the loop.
template <class T, Weighting W>
[[gnu::noinline]] std::size_t triangle_terms(const MeshView<T>& mesh, std::size_t begin, std::size_t end,
                                             std::span<FaceTerm> terms, std::span<double> sines,
                                             std::span<double> corner_weights) {
  // __restrict: the outputs never overlap the inputs (the caller's mesh, our workspace); without the promise
  // the vectorized loop is versioned behind an overlap test.
  const Index first = mesh.face_offsets[begin];
  const Index* __restrict corner = mesh.face_indices.data() + first;
  const T* __restrict coordinates = flat_coordinates(mesh.positions);
  FaceTerm* __restrict term = terms.data() + begin;
  double* __restrict weight = corner_weights.data() + first;  // angle and max only
  double* __restrict sine = sines.data() + begin;             // angle only
  std::size_t degenerate = 0;
  const std::size_t count = end - begin;
  for (std::size_t k = 0; k < count; ++k) {
    const Vec3d p0 = load_position(coordinates, corner[3 * k]);
    const Vec3d p1 = load_position(coordinates, corner[3 * k + 1]);
    const Vec3d p2 = load_position(coordinates, corner[3 * k + 2]);
    const TriangleCross t = cross_of_edges(p1 - p0, p2 - p1, p0 - p2);
    const Vec3d& e0 = t.edges[0];
    const Vec3d& e1 = t.edges[1];
    const Vec3d& e2 = t.edges[2];
    const double l0 = t.edge_squared[0];
    const double l1 = t.edge_squared[1];
    const double l2 = t.edge_squared[2];
    const Vec3d c = t.cross;
    const double q = t.squared_length;
    const double bound = t.bound_squared;
    const bool judged = judged_unscaled(t);
    const bool zero = judged & !(q > bound);
    const bool live = judged & !zero;
    degenerate += zero;
    Vec3d v;
    if constexpr (W == Weighting::area) {
      v = 0.5 * c;
    } else if constexpr (W == Weighting::max) {
      v = c;
      // Corner 0 lies between e0 and e2, corner 1 between e0 and e1, corner 2 between e1 and e2.
      weight[3 * k] = live ? 1 / (l0 * l2) : 0.0;
      weight[3 * k + 1] = live ? 1 / (l0 * l1) : 0.0;
      weight[3 * k + 2] = live ? 1 / (l1 * l2) : 0.0;
    } else {
      // The bits of face_normals.h's triangle normal.
      const double magnitude = std::sqrt(live ? q : 1.0);
      v = {c.x / magnitude + 0.0, c.y / magnitude + 0.0, c.z / magnitude + 0.0};
      if constexpr (W == Weighting::angle) {
        // Every corner's sine part is |cross| (twice the area), from the two shortest edges: more accurate on
        // slivers than each corner's own cross product.
        sine[k] = live ? magnitude : (zero ? 0.0 : -1.0);
        weight[3 * k] = live ? -dot(e0, e2) : 1.0;
        weight[3 * k + 1] = live ? -dot(e0, e1) : 1.0;
        weight[3 * k + 2] = live ? -dot(e1, e2) : 1.0;
      }
    }
    const double norm = std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z);
    term[k] = {live ? v.x : (zero ? 0.0 : not_a_number), live ? v.y : 0.0, live ? v.z : 0.0,
               live ? norm : (zero ? 0.0 : not_a_number)};
  }
  return degenerate;
}

// Turns the (sine, cosine) pairs triangle_terms left into corner angles, where the sine is not negative
// (negative: a careful face, whose weights are final). Arithmetic blends, so that the loop vectorizes.
void corner_angles(std::size_t begin, std::size_t end, std::span<const Index> face_offsets,
                   std::span<const double> sines, std::span<double> corner_weights) {
  double* __restrict w = corner_weights.data() + face_offsets[begin];
  const double* __restrict s = sines.data();
  for (std::size_t f = begin; f < end; ++f, w += 3) {
    const double keep = s[f] < 0;  // 1: a careful face's final weight, 0: a cosine to turn into an angle
    const double sine = (1 - keep) * s[f];
    for (std::size_t k = 0; k < 3; ++k) {
      const double cosine = w[k];
      // keep + cosine: an angle of 0 rather than 0/0 for a kept weight of 0; exact for a cosine.
      w[k] = keep * cosine + (1 - keep) * corner_angle(sine, keep + cosine);
    }
  }
}

// The faces [begin, end): runs of triangles by the fast loop (and its marked faces carefully), polygons
// carefully. Returns the number of degenerate faces.
template <class T, Weighting W>
std::size_t face_terms_range(const MeshView<T>& mesh, std::size_t begin, std::size_t end, std::span<FaceTerm> terms,
                             std::span<double> sines, std::span<double> corner_weights) {
  constexpr bool weighted = W == Weighting::angle || W == Weighting::max;
  const std::span<double> careful_weights = weighted ? corner_weights : std::span<double>();
  std::size_t degenerate = 0;
  for (std::size_t f = begin; f < end;) {
    std::size_t run_end = f;
    while (run_end < end && mesh.face_offsets[run_end + 1] - mesh.face_offsets[run_end] == 3) ++run_end;
    if (run_end == f) {
      if constexpr (W == Weighting::angle) sines[f] = -1;
      degenerate += careful_face_terms(mesh, W, static_cast<Index>(f), terms[f], careful_weights);
      ++f;
      continue;
    }
    degenerate += triangle_terms<T, W>(mesh, f, run_end, terms, sines, corner_weights);
    for (std::size_t g = f; g < run_end; ++g) {
      if (!std::isnan(terms[g][0])) continue;
      degenerate += careful_face_terms(mesh, W, static_cast<Index>(g), terms[g], careful_weights);
    }
    if constexpr (W == Weighting::angle) corner_angles(f, run_end, mesh.face_offsets, sines, corner_weights);
    f = run_end;
  }
  return degenerate;
}

template <class T, Weighting W>
FaceTermsSummary face_terms(const MeshView<T>& mesh, int threads, NormalsWorkspace& workspace) {
  const std::size_t faces = mesh.face_count();
  workspace.face_terms.resize(faces);
  if constexpr (W == Weighting::angle) workspace.face_scalars.resize(faces);
  if constexpr (W == Weighting::angle || W == Weighting::max) workspace.corner_weights.resize(mesh.corner_count());
  std::size_t degenerate[max_workers] = {};
  parallel_for(faces, threads, 1 << 14, [&](int worker, std::size_t begin, std::size_t end) {
    degenerate[worker] = face_terms_range<T, W>(mesh, begin, end, workspace.face_terms, workspace.face_scalars,
                                                workspace.corner_weights);
  });
  FaceTermsSummary summary;
  for (const std::size_t d : degenerate) summary.degenerate_faces += d;
  return summary;
}

// Four doubles as one value (a GCC/clang vector extension), so that a term is added to a sum by one vector
// instruction where the machine has one: consecutive faces share vertices, so the additions to one sum form a
// chain through memory, and four scalar chains are four times as long. The results are those of the scalar
// additions, lane by lane.
typedef double Lanes __attribute__((vector_size(32)));
inline Lanes load(const FaceTerm& a) {
  Lanes l;
  std::memcpy(&l, a.data(), sizeof l);
  return l;
}
inline void store(FaceTerm& a, Lanes l) {
  std::memcpy(a.data(), &l, sizeof l);
}

// One worker's share of the scatter: every face in order, adding to the vertices in [vertex_begin,
// vertex_end) only. Triangles: Size 3; mixed meshes: Size 0 (read the offsets).
template <bool Weighted, int Size>
void accumulate_range(std::span<const Index> face_offsets, std::span<const Index> face_indices,
                      std::span<const FaceTerm> terms, std::span<const double> weights, Index vertex_begin,
                      Index vertex_end, std::span<FaceTerm> sums) {
  const std::size_t faces = face_offsets.size() - 1;
  const Index owned = vertex_end - vertex_begin;
  const Index* __restrict indices = face_indices.data();
  FaceTerm* __restrict sum = sums.data();
  for (std::size_t f = 0; f < faces; ++f) {
    const Lanes term = load(terms[f]);
    if (terms[f][3] == 0) continue;  // degenerate face: contributes nothing (a NaN norm does: it must reach the sum)
    const Index first = Size == 3 ? static_cast<Index>(3 * f) : face_offsets[f];
    const Index last = Size == 3 ? first + 3 : face_offsets[f + 1];
    for (Index c = first; c < last; ++c) {
      const Index v = indices[c];
      if (v - vertex_begin >= owned) continue;  // another worker's vertex (unsigned: also below the range)
      Lanes total = load(sum[v]);
      if constexpr (Weighted)
        total += weights[c] * term;
      else
        total += term;
      store(sum[v], total);
    }
  }
}

}  // namespace

template <class T>
void accumulate_vertex_terms(const MeshView<T>& mesh, Weighting weighting, int threads, NormalsWorkspace& workspace) {
  workspace.vertex_sums.assign(mesh.vertex_count(), {});
  const bool weighted = weighting == Weighting::angle || weighting == Weighting::max;
  const bool triangles = mesh.corner_count() == 3 * mesh.face_count() &&
                         std::adjacent_find(mesh.face_offsets.begin(), mesh.face_offsets.end(),
                                            [](Index a, Index b) { return b - a != 3; }) == mesh.face_offsets.end();
  parallel_for(mesh.vertex_count(), threads, 1 << 15, [&](int, std::size_t begin, std::size_t end) {
    const auto run = [&](auto weighted_tag, auto size_tag) {
      accumulate_range<decltype(weighted_tag)::value, decltype(size_tag)::value>(
          mesh.face_offsets, mesh.face_indices, workspace.face_terms, workspace.corner_weights,
          static_cast<Index>(begin), static_cast<Index>(end), workspace.vertex_sums);
    };
    using yes = std::true_type;
    using no = std::false_type;
    using three = std::integral_constant<int, 3>;
    using any = std::integral_constant<int, 0>;
    if (weighted)
      triangles ? run(yes{}, three{}) : run(yes{}, any{});
    else
      triangles ? run(no{}, three{}) : run(no{}, any{});
  });
}

template <class T>
FaceTermsSummary compute_face_terms(const MeshView<T>& mesh, Weighting weighting, int threads,
                                    NormalsWorkspace& workspace) {
  switch (weighting) {
    case Weighting::uniform: return face_terms<T, Weighting::uniform>(mesh, threads, workspace);
    case Weighting::area: return face_terms<T, Weighting::area>(mesh, threads, workspace);
    case Weighting::angle: return face_terms<T, Weighting::angle>(mesh, threads, workspace);
    case Weighting::max: return face_terms<T, Weighting::max>(mesh, threads, workspace);
    case Weighting::quadric: break;
  }
  throw std::logic_error("compute_face_terms: the quadric fit has no per-corner terms");
}

template FaceTermsSummary compute_face_terms(const MeshView<float>&, Weighting, int, NormalsWorkspace&);
template FaceTermsSummary compute_face_terms(const MeshView<double>&, Weighting, int, NormalsWorkspace&);
template void accumulate_vertex_terms(const MeshView<float>&, Weighting, int, NormalsWorkspace&);
template void accumulate_vertex_terms(const MeshView<double>&, Weighting, int, NormalsWorkspace&);

}  // namespace normals::detail
