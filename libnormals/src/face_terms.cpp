#include "face_terms.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "geometry.h"
#include "huge_pages.h"
#include "parallel.h"

namespace normals::detail {
namespace {

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

FaceTerm term_of(Vec3d v) {
  return {v.x, v.y, v.z, std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z)};
}

// Where the face pass writes: terms indexed by face - face_base, weights by corner - corner_base
// (the whole workspace from 0, or a block's buffers).
struct TermsOut {
  std::span<FaceTerm> terms;
  std::span<double> weights;  // angle and max only
  std::size_t face_base = 0;
  Index corner_base = 0;

  FaceTerm& term(std::size_t face) const { return terms[face - face_base]; }
  std::span<double> weights_from(Index corner) const {
    return weights.empty() ? weights : weights.subspan(corner - corner_base);
  }
};

// A face the fast formulas do not cover (a polygon, or a triangle whose edges need rescaling): the careful
// face normal and corner weights, as FanGatherer would compute them. Returns whether it is degenerate.
// corner_weights: from the face's first corner on, or empty when the weighting has none.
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
    for (Index c = first; c < last; ++c)
      corner_weights[c - first] = corner_weight(mesh, weighting, face, c, f.normal, f.area);
  return false;
}

// Faces [begin, end), all triangles, in a loop without branches so that it vectorizes: the arithmetic of
// triangle_cross where no rescaling is needed, written with selects. A face it cannot judge that way (edges
// needing rescaling, subnormal or non-finite squares) gets a NaN term, to be redone carefully by the caller.
// Angle weights are 0 for the faces not live (a marked face's weights are redone carefully after, a
// degenerate face's multiply a zero term). Returns the degenerate faces among the others and the marked ones.
// Not inlined, and over plain pointers: inlined into a worker lambda, or reading positions through the
// mesh's span of Vec3<double>, GCC 12 leaves the loop scalar (for double positions it finds no vector type
// for the gathered loads). weight is null for the weightings that have none.
template <class T, Weighting W>
[[gnu::noinline]] RunCounts triangle_terms_loop(const T* __restrict coordinates, const Index* __restrict corner,
                                                std::size_t count, FaceTerm* __restrict term,
                                                double* __restrict weight) {
  // __restrict: the outputs never overlap the inputs (the caller's mesh, our workspace); without the promise
  // the vectorized loop is versioned behind an overlap test.
  std::size_t degenerate = 0;
  std::size_t marked = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const RunTriangle r = run_triangle(coordinates, corner + 3 * k);
    const TriangleCross& t = r.t;
    const Vec3d& e0 = t.edges[0];
    const Vec3d& e1 = t.edges[1];
    const Vec3d& e2 = t.edges[2];
    const double l0 = t.edge_squared[0];
    const double l1 = t.edge_squared[1];
    const double l2 = t.edge_squared[2];
    const Vec3d c = t.cross;
    const bool zero = r.zero;
    const bool live = r.live;
    degenerate += zero;
    marked += !(zero | live);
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
      const double magnitude = r.magnitude;
      v = divided_by_length(c, magnitude);
      if constexpr (W == Weighting::angle) {
        // Every corner's sine part is |cross| (twice the area), from the two shortest edges: more accurate on
        // slivers than each corner's own cross product; (0, 1), an angle of 0, for a face not live.
        const double sine = live ? magnitude : 0.0;
        weight[3 * k] = corner_angle(sine, live ? -dot(e0, e2) : 1.0);
        weight[3 * k + 1] = corner_angle(sine, live ? -dot(e0, e1) : 1.0);
        weight[3 * k + 2] = corner_angle(sine, live ? -dot(e1, e2) : 1.0);
      }
    }
    const double norm = std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z);
    term[k] = {live ? v.x : (zero ? 0.0 : not_a_number), live ? v.y : 0.0, live ? v.z : 0.0,
               live ? norm : (zero ? 0.0 : not_a_number)};
  }
  return {degenerate, marked};
}

template <class T, Weighting W>
RunCounts triangle_terms(const MeshView<T>& mesh, std::size_t begin, std::size_t end, const TermsOut& out) {
  const Index first = mesh.face_offsets[begin];
  return triangle_terms_loop<T, W>(flat_coordinates(mesh.positions), mesh.face_indices.data() + first, end - begin,
                                   out.terms.data() + (begin - out.face_base),
                                   out.weights.empty() ? nullptr : out.weights.data() + (first - out.corner_base));
}

// The faces [begin, end): runs of triangles by the fast loop (and its marked faces carefully), polygons
// carefully. Returns the number of degenerate faces.
template <class T, Weighting W>
std::size_t face_terms_range(const MeshView<T>& mesh, std::size_t begin, std::size_t end, const TermsOut& out) {
  const auto careful = [&](std::size_t f) -> std::size_t {
    return careful_face_terms(mesh, W, static_cast<Index>(f), out.term(f), out.weights_from(mesh.face_offsets[f]));
  };
  const auto fast = [&](std::size_t run_begin, std::size_t run_end) {
    const RunCounts counts = triangle_terms<T, W>(mesh, run_begin, run_end, out);
    return counts;
  };
  return walk_triangle_runs(
      mesh.face_offsets, begin, end, fast, [&](std::size_t f) { return std::isnan(out.term(f)[0]); }, careful);
}

template <class T, Weighting W>
FaceTermsSummary face_terms(const MeshView<T>& mesh, int threads, NormalsWorkspace& workspace) {
  const std::size_t faces = mesh.face_count();
  resize_huge(workspace.face_terms, faces);
  constexpr bool weighted = W == Weighting::angle || W == Weighting::max;
  if constexpr (weighted) resize_huge(workspace.corner_weights, mesh.corner_count());
  std::size_t degenerate[max_workers] = {};
  parallel_for(faces, threads, 1 << 14, [&](int worker, std::size_t begin, std::size_t end) {
    const TermsOut out{workspace.face_terms, weighted ? std::span(workspace.corner_weights) : std::span<double>()};
    degenerate[worker] += face_terms_range<T, W>(mesh, begin, end, out);
  });
  FaceTermsSummary summary;
  for (const std::size_t d : degenerate) summary.degenerate_faces += d;
  return summary;
}

// Adds face f's term (times each corner's weight, when weighted) to the sums of its corners' vertices in
// [vertex_begin, vertex_begin + owned) only. Size 3: a triangle at corners 3f..3f+2; 0: read the offsets.
// Owns(v): whether this worker adds to vertex v.
template <bool Weighted, int Size, class Owns>
inline void scatter_face(std::size_t f, const FaceTerm& face_term, const double* weights, Index weight_base,
                         std::span<const Index> face_offsets, const Index* __restrict indices, const Owns& owns,
                         FaceTerm* __restrict sum) {
  if (face_term[3] == 0) return;  // degenerate face: contributes nothing (a NaN norm does: it must reach the sum)
  const Lanes term = load_lanes(face_term);
  const Index first = Size == 3 ? static_cast<Index>(3 * f) : face_offsets[f];
  const Index last = Size == 3 ? first + 3 : face_offsets[f + 1];
  for (Index c = first; c < last; ++c) {
    const Index v = indices[c];
    if (!owns(v)) continue;
    Lanes total = load_lanes(sum[v]);
    if constexpr (Weighted)
      total += weights[c - weight_base] * term;
    else
      total += term;
    store_lanes(sum[v], total);
  }
}

// Calls run(weighted, size) with the compile-time flags of scatter_face for this mesh and weighting.
template <class T, class Run>
void with_scatter_flags(const MeshView<T>& mesh, Weighting weighting, const Run& run) {
  const bool weighted = weighting == Weighting::angle || weighting == Weighting::max;
  using yes = std::true_type;
  using no = std::false_type;
  using three = std::integral_constant<int, 3>;
  using any = std::integral_constant<int, 0>;
  const bool triangles = all_triangles(mesh);
  if (weighted)
    triangles ? run(yes{}, three{}) : run(yes{}, any{});
  else
    triangles ? run(no{}, three{}) : run(no{}, any{});
}

// Whether splitting the scatter between `workers` pays. A worker walks every block holding one of its
// vertices; on a mesh whose faces are in no spatial order a vertex's first face (the smallest of its faces)
// lies nearly always in the first share, so the first worker walks (and, computing, computes) nearly every
// block and two workers were 10-15% slower than one on a shuffled 655k mesh. Judged on the first 32 faces of
// up to 64 blocks spread over the face array (on such a mesh each look-up of a vertex's first face is a cache
// miss): it pays unless some worker would walk more than three quarters of them.
template <class T>
bool split_scatter_pays(const MeshView<T>& mesh, const FirstFace& first_face, int workers, std::size_t block) {
  const std::size_t faces = mesh.face_count();
  const std::size_t blocks = (faces + block - 1) / block;
  const std::size_t samples = std::min<std::size_t>(64, blocks);
  std::size_t walked[max_workers] = {};
  for (std::size_t k = 0; k < samples; ++k) {
    const std::size_t begin = blocks * k / samples * block;
    const std::size_t end = std::min(faces, begin + 32);
    std::uint64_t owners = 0;  // a bit per worker met (workers <= 64)
    for (Index c = mesh.face_offsets[begin]; c < mesh.face_offsets[end]; ++c) {
      const Index face = first_face(mesh.face_indices[c]);
      owners |= std::uint64_t{1} << (std::size_t{face} * static_cast<std::size_t>(workers) / faces);
    }
    for (int w = 0; w < workers; ++w) walked[w] += (owners >> w) & 1;
  }
  return 4 * *std::max_element(walked, walked + workers) <= 3 * samples;
}

// The one scatter: every vertex's terms summed in the order of its corners, by walking blocks of faces in
// order. The terms are the stored ones (`stored`: compute_face_terms's, for corner normals) or, so that no
// per-face array is stored (vertex normals), computed block by block into buffers with the same code
// (face_terms_range), so the same bits. Vertex v belongs to the worker whose share of the face array holds v's
// first face, so that on a mesh whose faces are in any spatial order the workers mostly walk their own shares;
// a block touching two workers' vertices is walked by both. Computing, degenerate faces are counted by the
// owner of their first corner's vertex.
template <class T, Weighting W>
FaceTermsSummary scatter_sums(const MeshView<T>& mesh, const FirstFace& first_face, int threads,
                              NormalsWorkspace& workspace, bool stored) {
  constexpr std::size_t block = 512;
  constexpr bool weighted = W == Weighting::angle || W == Weighting::max;
  const std::size_t faces = mesh.face_count();
  const std::size_t vertices = mesh.vertex_count();
  int workers = resolve_thread_count(threads, faces, scatter_items_per_worker);
  if (workers > 1 && !split_scatter_pays(mesh, first_face, workers, block)) workers = 1;
  UninitializedVector<std::uint8_t>& owner = workspace.vertex_owners;
  owner.resize(workers > 1 ? vertices : 0);
  if (workers == 1) {
    reserve_huge(workspace.vertex_sums, vertices);
    workspace.vertex_sums.assign(vertices, {});
  } else {
    resize_huge(workspace.vertex_sums, vertices);
    // The sums cleared by the same workers (a serial clear of 32 bytes per vertex was a tenth of the pass).
    parallel_for(vertices, workers, light_items_per_worker, [&](int, std::size_t begin, std::size_t end) {
      std::fill(workspace.vertex_sums.begin() + static_cast<std::ptrdiff_t>(begin),
                workspace.vertex_sums.begin() + static_cast<std::ptrdiff_t>(end), FaceTerm{});
      for (std::size_t v = begin; v < end; ++v) {
        const Index face = first_face(v);  // no face: an isolated vertex, worker 0's
        owner[v] = static_cast<std::uint8_t>(face >= faces ? 0 : std::size_t{face} * workers / faces);
      }
    });
  }
  std::size_t degenerate[max_workers] = {};
  parallel_for(static_cast<std::size_t>(workers), workers, 1, [&](int worker, std::size_t, std::size_t) {
    const auto me = static_cast<std::uint8_t>(worker);
    const auto owns = [&](Index v) { return workers == 1 || owner[v] == me; };
    const Index* indices = mesh.face_indices.data();
    std::vector<FaceTerm> terms(stored ? 0 : block);
    std::vector<double> weights;
    std::size_t local_degenerate = 0;
    // A vertex's first face is its smallest, so no face before this worker's share has one of its vertices.
    const std::size_t share_begin = faces * static_cast<std::size_t>(worker) / static_cast<std::size_t>(workers);
    const auto walk = [&](auto weighted_tag, auto size_tag) {
      for (std::size_t begin = share_begin / block * block; begin < faces; begin += block) {
        const std::size_t end = std::min(faces, begin + block);
        const Index corner_begin = mesh.face_offsets[begin];
        const Index corner_end = mesh.face_offsets[end];
        bool touches = workers == 1;
        for (Index c = corner_begin; c < corner_end && !touches; ++c) touches = owns(indices[c]);
        if (!touches) continue;
        // The block's terms and weights, and the corner its weights start at.
        const FaceTerm* block_terms = workspace.face_terms.data() + begin;
        const double* block_weights = workspace.corner_weights.data();
        Index weight_base = 0;
        if (!stored) {
          if (weighted) weights.resize(corner_end - corner_begin);
          face_terms_range<T, W>(mesh, begin, end, TermsOut{terms, weights, begin, corner_begin});
          block_terms = terms.data();
          block_weights = weights.data();
          weight_base = corner_begin;
        }
        for (std::size_t f = begin; f < end; ++f) {
          const FaceTerm& term = block_terms[f - begin];
          if (!stored) local_degenerate += term[3] == 0 && owns(indices[mesh.face_offsets[f]]);
          scatter_face<decltype(weighted_tag)::value, decltype(size_tag)::value>(
              f, term, block_weights, weight_base, mesh.face_offsets, indices, owns, workspace.vertex_sums.data());
        }
      }
    };
    with_scatter_flags(mesh, W, walk);
    degenerate[worker] = local_degenerate;
  });
  FaceTermsSummary summary;
  for (const std::size_t d : degenerate) summary.degenerate_faces += d;
  return summary;
}

template <class T>
FaceTermsSummary scatter_sums(const MeshView<T>& mesh, const FirstFace& first_face, Weighting weighting, int threads,
                              NormalsWorkspace& workspace, bool stored) {
  switch (weighting) {
    case Weighting::uniform: return scatter_sums<T, Weighting::uniform>(mesh, first_face, threads, workspace, stored);
    case Weighting::area: return scatter_sums<T, Weighting::area>(mesh, first_face, threads, workspace, stored);
    case Weighting::angle: return scatter_sums<T, Weighting::angle>(mesh, first_face, threads, workspace, stored);
    case Weighting::max: return scatter_sums<T, Weighting::max>(mesh, first_face, threads, workspace, stored);
    case Weighting::quadric:
    case Weighting::jet:
    case Weighting::automatic: break;
  }
  throw std::logic_error("scatter_sums: a fit has no per-corner terms");
}

}  // namespace

template <class T>
void accumulate_vertex_terms(const MeshView<T>& mesh, const FirstFace& first_face, Weighting weighting, int threads,
                             NormalsWorkspace& workspace) {
  scatter_sums(mesh, first_face, weighting, threads, workspace, true);
}

template <class T>
FaceTermsSummary sum_vertex_terms(const MeshView<T>& mesh, const FirstFace& first_face, Weighting weighting,
                                  int threads, NormalsWorkspace& workspace) {
  return scatter_sums(mesh, first_face, weighting, threads, workspace, false);
}

template <class T>
FaceTermsSummary compute_face_terms(const MeshView<T>& mesh, Weighting weighting, int threads,
                                    NormalsWorkspace& workspace) {
  switch (weighting) {
    case Weighting::uniform: return face_terms<T, Weighting::uniform>(mesh, threads, workspace);
    case Weighting::area: return face_terms<T, Weighting::area>(mesh, threads, workspace);
    case Weighting::angle: return face_terms<T, Weighting::angle>(mesh, threads, workspace);
    case Weighting::max: return face_terms<T, Weighting::max>(mesh, threads, workspace);
    case Weighting::quadric:
    case Weighting::jet:
    case Weighting::automatic: break;
  }
  throw std::logic_error("compute_face_terms: a fit has no per-corner terms");
}

template FaceTermsSummary compute_face_terms(const MeshView<float>&, Weighting, int, NormalsWorkspace&);
template FaceTermsSummary compute_face_terms(const MeshView<double>&, Weighting, int, NormalsWorkspace&);
template void accumulate_vertex_terms(const MeshView<float>&, const FirstFace&, Weighting, int, NormalsWorkspace&);
template void accumulate_vertex_terms(const MeshView<double>&, const FirstFace&, Weighting, int, NormalsWorkspace&);
template FaceTermsSummary sum_vertex_terms(const MeshView<float>&, const FirstFace&, Weighting, int, NormalsWorkspace&);
template FaceTermsSummary sum_vertex_terms(const MeshView<double>&, const FirstFace&, Weighting, int,
                                           NormalsWorkspace&);

}  // namespace normals::detail
