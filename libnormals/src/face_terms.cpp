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

// A term handed from the worker whose share of the faces holds it to the worker that owns the vertex: the value
// the owner would have added (the weight's product already taken: the same bits), added after the walk.
struct HandedTerm {
  Index vertex;
  Lanes value;
};

// Adds face f's term (times each corner's weight, when weighted) to the sums of its corners' vertices, except
// at the corners of `handed` (ascending; `next` the first not yet passed), whose terms go to `out` instead.
// Size 3: a triangle at corners 3f..3f+2; 0: read the offsets. Tested: whether any of handed's corners may lie
// in this face (the untested form is the common one, without a comparison a corner).
template <bool Weighted, int Size, bool Tested>
[[gnu::always_inline]] inline void scatter_face(std::size_t f, const FaceTerm& face_term, const double* weights,
                                                Index weight_base, std::span<const Index> face_offsets,
                                                const Index* __restrict indices, FaceTerm* __restrict sum,
                                                std::span<const Index> handed, std::size_t& next,
                                                std::vector<HandedTerm>& out) {
  const Index first = Size == 3 ? static_cast<Index>(3 * f) : face_offsets[f];
  const Index last = Size == 3 ? first + 3 : face_offsets[f + 1];
  if (face_term[3] == 0) {  // degenerate face: contributes nothing (a NaN norm does: it must reach the sum)
    if constexpr (Tested)
      while (next < handed.size() && handed[next] < last) ++next;
    return;
  }
  const Lanes term = load_lanes(face_term);
  for (Index c = first; c < last; ++c) {
    const Index v = indices[c];
    Lanes value;
    if constexpr (Weighted)
      value = weights[c - weight_base] * term;
    else
      value = term;
    if (Tested && next < handed.size() && handed[next] == c) {
      out.push_back({v, value});
      ++next;
      continue;
    }
    store_lanes(sum[v], load_lanes(sum[v]) + value);
  }
}

// scatter_face for the faces [begin, end), whose terms start at block_terms: a function of its own, with the
// tested form chosen once a block, so that the walk keeps its pointers in registers (inline, with the choice a
// face, they were reloaded from the stack: one thread 4% slower).
template <bool Weighted, int Size, bool Tested>
void scatter_block(std::size_t begin, std::size_t end, const FaceTerm* block_terms, const double* weights,
                   Index weight_base, std::span<const Index> face_offsets, const Index* __restrict indices,
                   FaceTerm* __restrict sum, std::span<const Index> handed, std::size_t& next,
                   std::vector<HandedTerm>& out) {
  for (std::size_t f = begin; f < end; ++f)
    scatter_face<Weighted, Size, Tested>(f, block_terms[f - begin], weights, weight_base, face_offsets, indices, sum,
                                         handed, next, out);
}

// The degenerate faces among `count` terms (a zero 1-norm).
std::size_t degenerate_terms(const FaceTerm* terms, std::size_t count) {
  std::size_t degenerate = 0;
  for (std::size_t k = 0; k < count; ++k) degenerate += terms[k][3] == 0;
  return degenerate;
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

// Where part w of `parts` equal parts of [0, count) begins (w = parts: count).
inline std::size_t part_begin(std::size_t count, int w, int parts) {
  return count * static_cast<std::size_t>(w) / static_cast<std::size_t>(parts);
}

// The scatter's split: worker w walks the faces [begin(w), begin(w + 1)); a vertex belongs to the first share
// holding one of its faces. The shares' first faces are kept, so that finding a face's share divides nothing.
class Shares {
 public:
  Shares(std::size_t faces, int workers) : workers_(workers) {
    for (int w = 0; w <= workers; ++w) begins_[w] = part_begin(faces, w, workers);
  }
  int workers() const { return workers_; }
  std::size_t begin(int w) const { return begins_[w]; }
  int of(std::size_t face) const {
    int w = 0;
    while (w + 1 < workers_ && begins_[w + 1] <= face) ++w;
    return w;
  }

 private:
  int workers_;
  std::size_t begins_[max_workers + 1];
};

// Faces a block of the scatter: its terms and weights computed into buffers that stay in the first-level cache.
constexpr std::size_t scatter_block_faces = 512;

// Whether splitting the scatter between `workers` pays: each worker hands over the terms of its corners whose
// vertex an earlier share holds, and those are added one by one after the walk. On a mesh whose faces are in
// any spatial order they are the few vertices along the shares' borders; on one in no order (a shuffled mesh)
// nearly every vertex of a later share is in the first, and handing over is the whole work again. Judged on the
// first 32 faces of up to 64 blocks spread over the face array (a look-up of a vertex's first face each): it
// pays when fewer than one corner in 16 would be handed over.
template <class T>
bool split_scatter_pays(const MeshView<T>& mesh, const IncidentFaces& incident, const Shares& shares,
                        std::size_t block) {
  const std::size_t faces = mesh.face_count();
  const std::size_t blocks = (faces + block - 1) / block;
  const std::size_t samples = std::min<std::size_t>(64, blocks);
  std::size_t corners = 0, handed = 0;
  for (std::size_t k = 0; k < samples; ++k) {
    const std::size_t begin = blocks * k / samples * block;
    const std::size_t end = std::min(faces, begin + 32);
    const std::size_t share_begin = shares.begin(shares.of(begin));
    for (Index c = mesh.face_offsets[begin]; c < mesh.face_offsets[end]; ++c) {
      ++corners;
      handed += incident.first(mesh.face_indices[c]) < share_begin;
    }
  }
  return 16 * handed < corners;
}

// The handed corners (those whose vertex an earlier share holds) of faces [begin, end), all past the first
// share, from first faces alone: every corner tested. found[s]: share s's, ascending.
template <class T>
void find_handed_corners(const MeshView<T>& mesh, const IncidentFaces& incident, const Shares& shares,
                         std::size_t begin, std::size_t end, std::vector<Index>* found) {
  for (std::size_t f = begin; f < end; ++f) {
    const int share = shares.of(f);
    for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c)
      if (incident.first(mesh.face_indices[c]) < shares.begin(share)) found[share].push_back(c);
  }
}

// Vertex v's handed corners from an adjacency, where its first and last entries lie in different shares: its
// entries past its owner's share (the share of its first face). found[s]: share s's.
inline void add_handed_corners(const IncidentFaces& incident, const Shares& shares, std::size_t v,
                               std::vector<Index>* found) {
  const Index e_begin = incident.offsets[v], e_end = incident.offsets[v + 1];
  if (e_begin == e_end) return;
  const int owner = shares.of(incident.faces[e_begin]);
  if (incident.faces[e_end - 1] < shares.begin(owner + 1)) return;
  for (Index e = e_begin; e < e_end; ++e) {
    const int share = shares.of(incident.faces[e]);
    if (share != owner) found[share].push_back(incident.corners[e]);
  }
}

// The handed corners of the vertices whose first corner lies in faces [begin, end) of the share before `border`
// and whose faces reach past it, but not by more than the long span (the listed vertices are found apart).
inline void find_across_border(const IncidentFaces& incident, const Shares& shares, std::span<const Index> face_offsets,
                               std::span<const Index> face_indices, std::size_t begin, std::size_t end,
                               std::size_t border, std::vector<Index>* found) {
  for (std::size_t f = begin; f < end; ++f)
    for (Index c = face_offsets[f]; c < face_offsets[f + 1]; ++c) {
      const Index v = face_indices[c];
      const Index e_begin = incident.offsets[v];
      if (incident.corners[e_begin] != c) continue;  // not v's first corner: v is met there, or was before
      const Index last = incident.faces[incident.offsets[v + 1] - 1];
      if (last - static_cast<Index>(f) > incident.long_span || last < border) continue;
      add_handed_corners(incident, shares, v, found);
    }
}

// Part `part` of `parts` of the handed corners from an adjacency, found[s] share s's in no particular order. Where
// the adjacency lists its long-span vertices (VertexCorners::long_span): those, and at each border the vertices
// whose first face lies within the long span below it; no other vertex is read (at 2.6M vertices, reading every
// vertex's first and last entries was 3 ms of a 37 ms call on two threads). Otherwise every vertex, two
// entries each.
inline void find_handed_corners(const IncidentFaces& incident, const Shares& shares,
                                std::span<const Index> face_offsets, std::span<const Index> face_indices, int part,
                                int parts, std::vector<Index>* found) {
  const auto piece = [&](std::size_t first, std::size_t last) {  // [first, last) split into parts: this part's
    return std::pair{first + part_begin(last - first, part, parts), first + part_begin(last - first, part + 1, parts)};
  };
  if (incident.long_span == 0) {
    const auto [begin, end] = piece(0, incident.offsets.size() - 1);
    for (std::size_t v = begin; v < end; ++v) add_handed_corners(incident, shares, v, found);
    return;
  }
  const auto [list_begin, list_end] = piece(0, incident.long_span_vertices.size());
  for (std::size_t k = list_begin; k < list_end; ++k)
    add_handed_corners(incident, shares, incident.long_span_vertices[k], found);
  for (int s = 1; s < shares.workers(); ++s) {
    const std::size_t border = shares.begin(s), low = shares.begin(s - 1);
    const auto [begin, end] = piece(border - std::min<std::size_t>(incident.long_span, border - low), border);
    find_across_border(incident, shares, face_offsets, face_indices, begin, end, border, found);
  }
}

// Each share's handed corners, ascending, and the sums cleared, on all workers: each clears a part of the sums
// and finds a part of the handed corners (from an adjacency) or those of a part of the faces past the first
// share (from first faces alone); then each share's parts are joined in order (and sorted, from an adjacency).
template <class T>
void prepare_split(const MeshView<T>& mesh, const IncidentFaces& incident, const Shares& shares,
                   NormalsWorkspace& workspace, std::vector<Index> (&handed)[max_workers]) {
  const int workers = shares.workers();
  const auto part = [&](std::size_t count, int w) { return part_begin(count, w, workers); };
  const std::size_t vertices = mesh.vertex_count();
  const bool by_vertex = incident.has_adjacency();
  resize_huge(workspace.vertex_sums, vertices);
  std::vector<std::vector<Index>> found(static_cast<std::size_t>(workers * workers));  // [finder][share]
  parallel_for(static_cast<std::size_t>(workers), workers, 1, [&](int w, std::size_t, std::size_t) {
    // The sums cleared by the same workers (a serial clear of 32 bytes per vertex was a tenth of the pass).
    std::memset(workspace.vertex_sums.data() + part(vertices, w), 0,
                (part(vertices, w + 1) - part(vertices, w)) * sizeof(FaceTerm));
    std::vector<Index>* mine = found.data() + static_cast<std::size_t>(w * workers);
    const std::size_t later = mesh.face_count() - shares.begin(1);
    if (by_vertex)
      find_handed_corners(incident, shares, mesh.face_offsets, mesh.face_indices, w, workers, mine);
    else
      find_handed_corners(mesh, incident, shares, shares.begin(1) + part(later, w),
                          shares.begin(1) + part(later, w + 1), mine);
  });
  parallel_for(static_cast<std::size_t>(workers), workers, 1, [&](int s, std::size_t, std::size_t) {
    handed[s].clear();
    for (int w = 0; w < workers; ++w) {
      const std::vector<Index>& piece = found[static_cast<std::size_t>(w * workers + s)];
      handed[s].insert(handed[s].end(), piece.begin(), piece.end());
    }
    if (by_vertex) std::sort(handed[s].begin(), handed[s].end());
  });
}

// One worker's share of the scatter, in blocks of faces (terms stored, or computed into buffers): the terms at
// its handed corners (`handed`, ascending) go to `out` in face order, the others into the sums. Returns the
// degenerate faces of the share when computing.
template <class T, Weighting W>
std::size_t walk_share(const MeshView<T>& mesh, const Shares& shares, int worker, std::span<const Index> handed,
                       bool stored, NormalsWorkspace& workspace, std::vector<HandedTerm>& out) {
  constexpr std::size_t block = scatter_block_faces;
  constexpr bool weighted = W == Weighting::angle || W == Weighting::max;
  // Locals, so that the walk keeps them in registers (through the references it reloaded them a face).
  const Index* indices = mesh.face_indices.data();
  const std::span<const Index> face_offsets = mesh.face_offsets;
  FaceTerm* const sums = workspace.vertex_sums.data();
  const std::size_t share_end = shares.begin(worker + 1);
  std::size_t next = 0;
  std::vector<FaceTerm> terms(stored ? 0 : block);
  std::vector<double> weights;
  std::size_t degenerate = 0;
  const auto walk = [&](auto weighted_tag, auto size_tag) {
    constexpr bool weighted_flag = decltype(weighted_tag)::value;
    constexpr int size = decltype(size_tag)::value;
    for (std::size_t begin = shares.begin(worker); begin < share_end; begin += block) {
      const std::size_t end = std::min(share_end, begin + block);
      const Index corner_begin = face_offsets[begin];
      const Index corner_end = face_offsets[end];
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
        degenerate += degenerate_terms(block_terms, end - begin);
      }
      if (next < handed.size() && handed[next] < corner_end)
        scatter_block<weighted_flag, size, true>(begin, end, block_terms, block_weights, weight_base, face_offsets,
                                                 indices, sums, handed, next, out);
      else
        scatter_block<weighted_flag, size, false>(begin, end, block_terms, block_weights, weight_base, face_offsets,
                                                  indices, sums, handed, next, out);
    }
  };
  with_scatter_flags(mesh, W, walk);
  return degenerate;
}

// Faces from which gathering beats the one-worker scatter on a mesh in no spatial order (shuffled icospheres on
// two workers against one: 328k faces, whose sums stay in the last-level cache while the gather's values do
// not, angle 5.8 -> 7.8-9.5 ms, max 4.3 -> 8.2-9.0, uniform 4.3 -> 3.3-3.9; 1.3M faces, all of it in memory,
// angle 75 -> 36-37 ms, max 63-71 -> 37-39, uniform and area 60 -> 23-27).
constexpr std::size_t gather_faces_at_least = std::size_t{1} << 20;

// Each corner's weighted term (its weight times its face's term, the product the scatter adds) in
// workspace.corner_terms, from the face pass over blocks of faces into buffers in the first-level cache, on all
// workers: so that the weighted gather reads one value an entry where reading the face's term and the corner's
// weight apart cost two reads at random (shuffled 655k-vertex icosphere on two workers: angle 41-43 -> 37 ms,
// max 40-44 -> 34). Returns what compute_face_terms would.
template <class T, Weighting W>
FaceTermsSummary weighted_corner_terms(const MeshView<T>& mesh, int threads, NormalsWorkspace& workspace) {
  resize_huge(workspace.corner_terms, mesh.corner_count());
  std::size_t degenerate[max_workers] = {};
  parallel_for(mesh.face_count(), threads, 1 << 14, [&](int worker, std::size_t begin, std::size_t end) {
    std::vector<FaceTerm> terms(scatter_block_faces);
    std::vector<double> weights;
    for (std::size_t first = begin; first < end; first += scatter_block_faces) {
      const std::size_t last = std::min(end, first + scatter_block_faces);
      const Index corner_begin = mesh.face_offsets[first];
      weights.resize(mesh.face_offsets[last] - corner_begin);
      degenerate[worker] += face_terms_range<T, W>(mesh, first, last, TermsOut{terms, weights, first, corner_begin});
      for (std::size_t f = first; f < last; ++f) {
        const Lanes term = load_lanes(terms[f - first]);
        for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c)
          store_lanes(workspace.corner_terms[c], weights[c - corner_begin] * term);
      }
    }
  });
  FaceTermsSummary summary;
  for (const std::size_t d : degenerate) summary.degenerate_faces += d;
  return summary;
}

// Every vertex's sum gathered through the adjacency, whose entries are in face order, from the stored terms
// (face_terms') or, weighted, each corner's weighted term (weighted_corner_terms'): the scatter's additions in
// the scatter's order, so the same bits, on all workers at once (each vertex is its own).
template <bool Weighted>
void gather_sums(const IncidentFaces& incident, int threads, NormalsWorkspace& workspace) {
  const std::size_t vertices = incident.offsets.size() - 1;
  resize_huge(workspace.vertex_sums, vertices);
  // Weighted: a value a corner (weighted_corner_terms); otherwise a term a face (face_terms).
  const std::span<const Index> index = Weighted ? incident.corners : incident.faces;
  const FaceTerm* values = Weighted ? workspace.corner_terms.data() : workspace.face_terms.data();
  FaceTerm* sums = workspace.vertex_sums.data();
  const std::size_t entries = index.size();
  // The reads this many entries ahead asked for now: they are at random, and the loop waits for each (655k
  // vertices on two workers: 3-5% faster).
  constexpr std::size_t ahead = 24;
  parallel_for(vertices, threads, scatter_items_per_worker, [&](int, std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      Lanes sum{};
      for (Index e = incident.offsets[v]; e < incident.offsets[v + 1]; ++e) {
        if (e + ahead < entries) __builtin_prefetch(values + index[e + ahead]);
        const FaceTerm& value = values[index[e]];
        // A degenerate face contributes nothing, as in scatter_face; a weighted value of one is zero (a weight
        // is finite), and adding a zero changes no sum, which starts at +0 and so is never -0.
        if (!Weighted && value[3] == 0) continue;
        sum += load_lanes(value);
      }
      store_lanes(sums[v], sum);
    }
  });
}

// What vertex normals do on several workers where the faces are in no spatial order and splitting the scatter
// does not pay: the face pass on all workers (instead of inside one worker's walk), then the gather, whose reads
// at random are spread over all of them. Returns what compute_face_terms would.
template <class T, Weighting W>
FaceTermsSummary gathered_sums(const MeshView<T>& mesh, const IncidentFaces& incident, int workers,
                               NormalsWorkspace& workspace) {
  constexpr bool weighted = W == Weighting::angle || W == Weighting::max;
  const FaceTermsSummary summary =
      weighted ? weighted_corner_terms<T, W>(mesh, workers, workspace) : face_terms<T, W>(mesh, workers, workspace);
  gather_sums<weighted>(incident, workers, workspace);
  return summary;
}

// The one scatter: every vertex's terms summed in the order of its corners (the adjacency's order: faces in
// order), by walking blocks of faces in order. The terms are the stored ones (`stored`: compute_face_terms's,
// for corner normals) or, so that no per-face array is stored (vertex normals), computed block by block into
// buffers with the same code (face_terms_range), so the same bits. Split between workers by shares of the face
// array (Shares): a share's worker adds its terms to the sums of the vertices it owns and hands the others'
// over, which are added after the walk in the order of the shares, so every sum's additions are in face order
// for any thread count. Where more than one corner in 16 would be handed over (the faces in no spatial order;
// the sampled guess first, then the count): vertex normals on a large mesh with an adjacency gather their sums
// (gather_sums) on all workers, the others keep one worker.
template <class T, Weighting W>
FaceTermsSummary scatter_sums(const MeshView<T>& mesh, const IncidentFaces& incident, int threads,
                              NormalsWorkspace& workspace, bool stored) {
  const std::size_t faces = mesh.face_count();
  int workers = resolve_thread_count(threads, faces, scatter_items_per_worker);
  const Shares split(faces, workers);
  // Not for stored terms (corner normals'), computed on all workers already: there the one worker's scatter
  // took as long as the gather on two (shuffled 655k-vertex icosphere, crease 30: angle 43-51 against 51-59 ms,
  // area 35-37 against 37), the gather reading its terms and weights at random.
  const bool can_gather = !stored && workers > 1 && incident.has_adjacency() && faces >= gather_faces_at_least;
  if (workers > 1 && !split_scatter_pays(mesh, incident, split, scatter_block_faces)) {
    if (can_gather) return gathered_sums<T, W>(mesh, incident, workers, workspace);
    workers = 1;
  }
  std::vector<Index> handed[max_workers];  // the first share's stays empty: it is the one walk of one worker
  if (workers > 1) {
    prepare_split(mesh, incident, split, workspace, handed);
    std::size_t total = 0;
    for (const std::vector<Index>& h : handed) total += h.size();
    if (16 * total > mesh.corner_count()) {
      if (can_gather) return gathered_sums<T, W>(mesh, incident, workers, workspace);
      workers = 1;  // the sums are cleared
    }
  } else {
    reserve_huge(workspace.vertex_sums, mesh.vertex_count());
    workspace.vertex_sums.assign(mesh.vertex_count(), {});
  }
  const Shares shares(faces, workers);
  std::size_t degenerate[max_workers] = {};
  std::vector<HandedTerm> handed_terms[max_workers];
  parallel_for(static_cast<std::size_t>(workers), workers, 1, [&](int w, std::size_t, std::size_t) {
    degenerate[w] = walk_share<T, W>(mesh, shares, w, handed[w], stored, workspace, handed_terms[w]);
  });
  FaceTerm* sums = workspace.vertex_sums.data();
  for (int w = 1; w < workers; ++w)
    for (const HandedTerm& h : handed_terms[w]) store_lanes(sums[h.vertex], load_lanes(sums[h.vertex]) + h.value);
  FaceTermsSummary summary;
  for (const std::size_t d : degenerate) summary.degenerate_faces += d;
  return summary;
}

template <class T>
FaceTermsSummary scatter_sums(const MeshView<T>& mesh, const IncidentFaces& incident, Weighting weighting, int threads,
                              NormalsWorkspace& workspace, bool stored) {
  switch (weighting) {
    case Weighting::uniform: return scatter_sums<T, Weighting::uniform>(mesh, incident, threads, workspace, stored);
    case Weighting::area: return scatter_sums<T, Weighting::area>(mesh, incident, threads, workspace, stored);
    case Weighting::angle: return scatter_sums<T, Weighting::angle>(mesh, incident, threads, workspace, stored);
    case Weighting::max: return scatter_sums<T, Weighting::max>(mesh, incident, threads, workspace, stored);
    case Weighting::quadric:
    case Weighting::jet:
    case Weighting::automatic: break;
  }
  throw std::logic_error("scatter_sums: a fit has no per-corner terms");
}

}  // namespace

template <class T>
void accumulate_vertex_terms(const MeshView<T>& mesh, const IncidentFaces& incident, Weighting weighting, int threads,
                             NormalsWorkspace& workspace) {
  scatter_sums(mesh, incident, weighting, threads, workspace, true);
}

template <class T>
FaceTermsSummary sum_vertex_terms(const MeshView<T>& mesh, const IncidentFaces& incident, Weighting weighting,
                                  int threads, NormalsWorkspace& workspace) {
  return scatter_sums(mesh, incident, weighting, threads, workspace, false);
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
template void accumulate_vertex_terms(const MeshView<float>&, const IncidentFaces&, Weighting, int, NormalsWorkspace&);
template void accumulate_vertex_terms(const MeshView<double>&, const IncidentFaces&, Weighting, int, NormalsWorkspace&);
template FaceTermsSummary sum_vertex_terms(const MeshView<float>&, const IncidentFaces&, Weighting, int,
                                           NormalsWorkspace&);
template FaceTermsSummary sum_vertex_terms(const MeshView<double>&, const IncidentFaces&, Weighting, int,
                                           NormalsWorkspace&);

}  // namespace normals::detail
