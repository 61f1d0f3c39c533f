#include "normals/corner_normals.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

#include "automatic_choices.h"
#include "face_pass.h"
#include "face_terms.h"
#include "fan_gatherer.h"
#include "huge_pages.h"
#include "normals/methods.h"
#include "parallel.h"
#include "union_find.h"

namespace normals {
namespace {

using detail::find_root;

struct Counts {
  std::size_t by_kind[7] = {};
  std::size_t fans = 0, split_vertices = 0, fallback = 0, undefined = 0, isolated = 0;
};

// One side of an edge at the vertex being processed: the corner (its slot among the vertex's entries) whose
// face has the edge, and whether the face runs v -> w (outgoing) or w -> v.
struct EdgeSide {
  Index other;  // w
  Index slot;
  bool outgoing;
};

// Where the fans' normals go: one per corner (corner_normals), or indexed (IndexedCornerNormals: the first
// fan of vertex v at first_fan[v], the further fans in the worker's own list, to be placed after all
// vertices in worker order, which is vertex order, so for any thread count the same).
template <class T>
struct FanSink {
  std::span<Vec3<T>> corner_normals;   // per corner, or empty: indexed
  std::span<Vec3<T>> first_fan;        // indexed: one per vertex
  std::span<Index> corner_fan;         // indexed: one per corner
  std::vector<Vec3<T>> further;        // indexed: this worker's further fans, in vertex order
  std::vector<Index> further_corners;  // indexed: the corners holding an index into `further`

  // The fan of `entries` (adjacency entries; `first`: the vertex's first fan) has `normal`.
  template <class Entries>
  void store(const VertexCorners& adjacency, Index v, bool first, Vec3<T> normal, const Entries& entries) {
    if (!corner_normals.empty()) {
      for (const Index e : entries) corner_normals[adjacency.corners[e]] = normal;
    } else if (first) {
      first_fan[v] = normal;
      for (const Index e : entries) corner_fan[adjacency.corners[e]] = v;
    } else {
      const auto local = static_cast<Index>(further.size());
      further.push_back(normal);
      for (const Index e : entries) {
        corner_fan[adjacency.corners[e]] = local;
        further_corners.push_back(adjacency.corners[e]);
      }
    }
  }
};

// In a vertex sum's 1-norm slot (never negative): the sum was plainly nonzero, and the rest of the slot is
// its direction (normalize_vertex_sums).
constexpr double unit_sum_mark = -1;

// The sums [begin, end) of normalize_vertex_sums, each divided by its length as one vector (its three
// divisions one instruction).
void normalize_sums(std::size_t begin, std::size_t end, const Index* offsets, std::array<double, 4>* sums) {
  for (std::size_t v = begin; v < end; ++v) {
    const detail::Lanes s = detail::load_lanes(sums[v]);
    const double length_squared = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
    if (!detail::plainly_nonzero(length_squared, s[3], offsets[v + 1] - offsets[v])) continue;
    detail::Lanes unit = s / std::sqrt(length_squared) + 0.0;
    unit[3] = unit_sum_mark;
    detail::store_lanes(sums[v], unit);
  }
}

// Each plainly nonzero vertex sum replaced by its direction, marked (unit_sum_mark): normalized_or_zero's bits,
// which inside plainly_nonzero's bounds divide by the plain length. The other sums stay as they are, for the full
// gather. Clears each vertex's cone flag.
void normalize_vertex_sums(std::span<const Index> offsets, std::span<std::array<double, 4>> sums,
                           std::span<std::uint8_t> outside, int threads) {
  detail::parallel_for(sums.size(), threads, detail::sums_items_per_worker,
                       [&](int, std::size_t begin, std::size_t end) {
                         normalize_sums(begin, end, offsets.data(), sums.data());
                         std::fill(outside.begin() + static_cast<std::ptrdiff_t>(begin),
                                   outside.begin() + static_cast<std::ptrdiff_t>(end), std::uint8_t{0});
                       });
}

// The faces [begin, end) of mark_cones_and_write_smooth, over plain pointers and with the choices as template
// parameters: the byte arrays may alias anything, so through spans or a closure every store would reload the
// face's term, the offsets, the arrays' addresses, the bound and the choices. normals: null when Indexed,
// fans null otherwise; status null unless WithStatus.
template <class T, bool Test, bool Indexed, bool WithStatus>
void write_smooth_faces(std::size_t begin, std::size_t end, const Index* offsets, const Index* indices,
                        const std::array<double, 4>* terms, const std::array<double, 4>* sums, double cos_half_squared,
                        std::uint8_t* marks, Vec3<T>* normals, Index* fans, NormalStatus* status) {
  constexpr Index ahead = 96;  // corners between asking for a vertex sum and using it
  const Index prefetched_end = offsets[end] < ahead ? 0 : offsets[end] - ahead;
  for (std::size_t f = begin; f < end; ++f) {
    const double dx = terms[f][0], dy = terms[f][1], dz = terms[f][2];
    // d . n >= |d| cos(half) for the unit n of a marked sum, with cos(half) >= 0: squared where d . n > 0
    // (|n|^2 is 1 to within 2 ulps: far inside the 1e-9 radians above). A degenerate face (a term exactly
    // zero, as classify_interior_edge sees it) joins any fan; a term too small or too large to square safely
    // (whose direction the full analysis sees unscaled or recomputes) or not finite is outside.
    const double bound = cos_half_squared * (dx * dx + dy * dy + dz * dz);
    const int zero = int{dx == 0} & int{dy == 0} & int{dz == 0};
    const int usable = int{std::isfinite(terms[f][3])} & int{bound > 0x1p-1000} & int{bound < 0x1p+1000};
    const Index first = offsets[f], last = offsets[f + 1];
    for (Index c = first; c < last; ++c) {
      if (c < prefetched_end) __builtin_prefetch(&sums[indices[c + ahead]]);
      const Index v = indices[c];
      const std::array<double, 4>& n = sums[v];
      if (n[3] != unit_sum_mark) continue;  // no smooth_ring: neither marked nor written
      if constexpr (Test) {
        const double along = dx * n[0] + dy * n[1] + dz * n[2];
        // Branch-free (ints, not &&) up to the mark, which is rare where it matters.
        const int inside = zero | (usable & int{along > 0} & int{along * along >= bound});
        // Relaxed: workers on faces around one vertex may all mark it, always with 1.
        if (!inside) std::atomic_ref<std::uint8_t>(marks[v]).store(1, std::memory_order_relaxed);
      }
      if constexpr (Indexed)
        fans[c] = v;
      else
        normals[c] = detail::from_double<T>(Vec3d{n[0], n[1], n[2]});
      if constexpr (WithStatus) status[c] = NormalStatus::ok;
    }
  }
}

// Where the vertex pass's smooth_ring will answer most corners: each corner whose vertex sum is a direction
// gets it (or, indexed, its vertex's first fan), walking the corners in order, before the vertex pass
// overwrites the corners of the vertices that do not take smooth_ring. With `crease_degrees` below 180, also
// marks each such vertex with a face further than half the crease angle from its sum's direction (or whose
// term is not plainly usable): where none is, no two of its faces can be a crease apart. Half the crease less
// 1e-9 radians, so that the rounding of this test and of classify_interior_edge together cannot let through a
// face pair that the latter calls a crease; the faces' directions are their term vectors (any length),
// compared without a square root.
template <class T>
void mark_cones_and_write_smooth(const MeshView<T>& mesh, const NormalsWorkspace& workspace, double crease_degrees,
                                 int threads, std::span<std::uint8_t> outside, std::span<Vec3<T>> corner_normals,
                                 std::span<Index> corner_fan, std::span<NormalStatus> corner_status) {
  const double half = crease_degrees * std::numbers::pi / 360 - 1e-9;
  const double cos_half_squared = std::cos(half) * std::cos(half);
  const auto write = [&](auto test, auto indexed, auto with_status) {
    detail::parallel_for(
        mesh.face_count(), threads, detail::light_items_per_worker, [&](int, std::size_t begin, std::size_t end) {
          write_smooth_faces<T, decltype(test)::value, decltype(indexed)::value, decltype(with_status)::value>(
              begin, end, mesh.face_offsets.data(), mesh.face_indices.data(), workspace.face_terms.data(),
              workspace.vertex_sums.data(), cos_half_squared, outside.data(), corner_normals.data(), corner_fan.data(),
              corner_status.data());
        });
  };
  const auto with_status = [&](auto test, auto indexed) {
    if (corner_status.empty())
      write(test, indexed, std::false_type{});
    else
      write(test, indexed, std::true_type{});
  };
  const auto indexed = [&](auto test) {
    if (corner_normals.empty())
      with_status(test, std::true_type{});
    else
      with_status(test, std::false_type{});
  };
  if (crease_degrees < 180)
    indexed(std::true_type{});
  else
    indexed(std::false_type{});
}

// Gatherer: detail::TermGatherer or detail::FanGatherer (fan() and direction()).
template <class T, class Gatherer>
class CornerFans {
 public:
  CornerFans(const MeshView<T>& mesh, const VertexCorners& adjacency, const CornerNormalsOptions& options,
             const SharpEdgeMarks& marks, const std::vector<std::uint64_t>& marked, Gatherer gather,
             std::span<NormalStatus> corner_status, std::vector<ClassifiedEdge>* edges,
             std::span<const std::uint8_t> outside_cone, FanSink<T>& sink)
      : mesh_(mesh),
        adjacency_(adjacency),
        marks_(marks),
        marked_(marked),
        cos_crease_(std::cos(options.crease_degrees * std::numbers::pi / 180)),
        sin_crease_(std::sin(options.crease_degrees * std::numbers::pi / 180)),
        every_edge_sharp_(options.crease_degrees == 0),
        no_crease_(options.crease_degrees >= 180),
        gather_(std::move(gather)),
        corner_status_(corner_status),
        edges_(edges),
        outside_cone_(outside_cone),
        sink_(sink) {}

  // Asks for the face data vertex(w) will read: the faces around a vertex lie anywhere in the face array, and
  // waiting for each in turn dominates this pass.
  // A closed ring most likely takes smooth_ring, which reads no face.
  void prefetch(Index w) const {
    if (!outside_cone_.empty() && adjacency_.closed_ring[w]) return;
    for (Index i = adjacency_.offsets[w]; i < adjacency_.offsets[w + 1]; ++i) {
      const Index face = adjacency_.faces[i];
      __builtin_prefetch(&mesh_.face_indices[mesh_.face_offsets[face]]);
      gather_.prefetch(face);
    }
  }

  // `vertex_sums`: the accumulated sums of vertex normals' fast path (face_terms.h), or empty.
  void vertex(Index v, Counts& counts, std::span<const std::array<double, 4>> vertex_sums) {
    const Index begin = adjacency_.offsets[v];
    const Index end = adjacency_.offsets[v + 1];
    const Index k = end - begin;
    if (k == 0) {
      ++counts.isolated;
      return;
    }
    if (smooth_ring(v, vertex_sums)) {
      ++counts.fans;
      return;
    }
    if (k <= max_fast_corners && fast_vertex(v, counts, vertex_sums)) return;
    sides_.clear();
    for (Index slot = 0; slot < k; ++slot) {
      const auto [next, prev] = neighbours(begin + slot);
      if (next != v) sides_.push_back({next, slot, true});
      if (prev != v) sides_.push_back({prev, slot, false});
    }
    std::sort(sides_.begin(), sides_.end(), [](const EdgeSide& a, const EdgeSide& b) {
      return a.other != b.other ? a.other < b.other : (a.slot != b.slot ? a.slot < b.slot : a.outgoing < b.outgoing);
    });
    parent_.resize(k);
    for (Index i = 0; i < k; ++i) parent_[i] = i;
    for (std::size_t i = 0; i < sides_.size();) {
      std::size_t j = i;
      while (j < sides_.size() && sides_[j].other == sides_[i].other) ++j;
      const EdgeKind kind = classify_edge(v, begin, std::span(sides_).subspan(i, j - i));
      if (kind == EdgeKind::smooth) detail::unite(parent_, sides_[i].slot, sides_[i + 1].slot);
      if (v < sides_[i].other) count_edge(v, sides_[i].other, kind, counts);
      i = j;
    }
    const std::size_t fans_here = write_fans(
        v, begin, k, [&](Index slot) { return find_root(parent_, slot); }, counts);
    counts.fans += fans_here;
    counts.split_vertices += fans_here > 1;
  }

 private:
  static constexpr Index max_fast_corners = 16;

  // The vertices after and before the corner of adjacency entry i in its face.
  std::pair<Index, Index> neighbours(Index i) const {
    const Index corner = adjacency_.corners[i];
    const Index face = adjacency_.faces[i];
    const Index first = mesh_.face_offsets[face];
    const Index size = mesh_.face_offsets[face + 1] - first;
    const Index local = corner - first;
    return {mesh_.face_indices[first + (local + 1 == size ? 0 : local + 1)],
            mesh_.face_indices[first + (local == 0 ? size - 1 : local - 1)]};
  }

  // The commonest vertex, answered from the vertex sum without looking at its edges: a closed ring
  // (VertexCorners::closed_ring) with a plainly nonzero sum and no face outside its cone
  // (mark_cones_and_write_smooth), so that no two of its faces can be a crease apart. Then its corners form one
  // fan whose gather is the vertex sum, and only that fan is counted (its edges are all smooth): what
  // fast_vertex would find, without reading the faces' corners. Its corners already hold the normal
  // (mark_cones_and_write_smooth); indexed, its first fan is set here. Returns false (having changed nothing)
  // for any other vertex.
  bool smooth_ring(Index v, std::span<const std::array<double, 4>> vertex_sums) {
    if (outside_cone_.empty() || !adjacency_.closed_ring[v]) return false;
    const std::array<double, 4>& s = vertex_sums[v];
    if (s[3] != unit_sum_mark || outside_cone_[v]) return false;
    if (sink_.corner_normals.empty()) sink_.first_fan[v] = detail::from_double<T>(Vec3d{s[0], s[1], s[2]});
    return true;
  }

  // The common vertex without sorting or allocating: every neighbour w is the next vertex of at most one corner
  // and the previous vertex of at most one (so every edge is a boundary or a consistently oriented manifold
  // edge), and no face repeats v or folds back (next != prev). Fans are then the chains of corners linked
  // across smooth edges: the same edges, kinds, fans and entry orders as the general path below, so the same
  // bits. Returns false (having written and counted nothing) for any other vertex.
  bool fast_vertex(Index v, Counts& counts, std::span<const std::array<double, 4>> vertex_sums) {
    const Index begin = adjacency_.offsets[v];
    const Index k = adjacency_.offsets[v + 1] - begin;
    Index next[max_fast_corners], prev[max_fast_corners], root[max_fast_corners];
    for (Index slot = 0; slot < k; ++slot) {
      std::tie(next[slot], prev[slot]) = neighbours(begin + slot);
      if (next[slot] == v || prev[slot] == v || next[slot] == prev[slot]) return false;
      root[slot] = slot;
    }
    for (Index a = 0; a < k; ++a)
      for (Index b = a + 1; b < k; ++b)
        if (next[a] == next[b] || prev[a] == prev[b]) return false;

    // Each face's direction read once (two edges ask for it; the faces around a vertex lie anywhere in the
    // face array, so these reads are the cache misses of this pass).
    // Kept as separate coordinates: a Vec3d stored member by member and reloaded whole makes the compiler
    // reload it with one wide load, which cannot be forwarded from the narrow stores and stalls.
    double dx[max_fast_corners], dy[max_fast_corners], dz[max_fast_corners];
    bool known[max_fast_corners] = {};
    const auto direction_of = [&](Index slot) {
      if (!known[slot]) {
        const Vec3d d = gather_.direction(adjacency_.faces[begin + slot]);
        dx[slot] = d.x;
        dy[slot] = d.y;
        dz[slot] = d.z;
        known[slot] = true;
      }
      return Vec3d{dx[slot], dy[slot], dz[slot]};
    };
    Counts local;
    Index successor[max_fast_corners];
    bool closed = true;      // every edge has two sides
    bool all_smooth = true;  // and is smooth
    for (Index a = 0; a < k; ++a) {
      // The edge {v, next[a]}: its other side is the corner whose previous vertex it is, if any.
      Index b = k;
      for (Index c = 0; c < k; ++c) b = prev[c] == next[a] ? c : b;
      successor[a] = b;
      EdgeKind kind = EdgeKind::boundary;
      if (b < k) {
        const Index face_a = adjacency_.faces[begin + a];
        const Index face_b = adjacency_.faces[begin + b];
        kind = classify_interior_edge(v, next[a], face_a, face_b,
                                      [&](Index face) { return direction_of(face == face_a ? a : b); });
        if (kind == EdgeKind::smooth) {
          // Union by smallest slot, as the general path's union-find ends up: each fan's root is its first slot.
          const Index ra = root_of(root, a);
          const Index rb = root_of(root, b);
          root[std::max(ra, rb)] = std::min(ra, rb);
        }
      }
      closed = closed && b < k;
      all_smooth = all_smooth && kind == EdgeKind::smooth;
      if (v < next[a]) count_edge(v, next[a], kind, local);
    }
    // With every next vertex matched, so is every previous one (both are k distinct values).
    if (!closed) {
      for (Index c = 0; c < k; ++c) {
        // A previous vertex that is no corner's next vertex: a boundary edge seen from this side only.
        bool matched = false;
        for (Index a = 0; a < k; ++a) matched = matched || next[a] == prev[c];
        if (!matched && v < prev[c]) count_edge(v, prev[c], EdgeKind::boundary, local);
      }
    }
    // The usual vertex: one closed ring of smooth edges (not two rings touching at v), so one fan of all its
    // corners, whose gather is the accumulated vertex sum.
    Index ring = 1;
    if (closed && all_smooth)
      for (Index a = successor[0]; a != 0 && ring <= k; a = successor[a]) ++ring;
    if (closed && all_smooth && ring == k) {
      detail::VertexResult result;
      if (!vertex_sums.empty() && vertex_sums[v][3] == unit_sum_mark) {
        const std::array<double, 4>& sum = vertex_sums[v];
        result.normal = {sum[0], sum[1], sum[2]};
      } else {
        result = gather_.fan(detail::IndexRange{begin, begin + k});
      }
      local.fallback += result.status == NormalStatus::fallback;
      local.undefined += result.status == NormalStatus::undefined;
      const Vec3<T> normal = detail::from_double<T>(result.normal);
      sink_.store(adjacency_, v, true, normal, detail::IndexRange{begin, begin + k});
      if (!corner_status_.empty())
        for (Index i = begin; i < begin + k; ++i) corner_status_[adjacency_.corners[i]] = result.status;
      add_counts(local, 1, counts);
      return true;
    }

    const std::size_t fans_here = write_fans(
        v, begin, k, [&](Index slot) { return root_of(root, slot); }, local);
    add_counts(local, fans_here, counts);
    return true;
  }

  // Each fan (the slots with one root, its smallest), in the order of its first corner: gathers its entries, in
  // slot order, and writes its normal to its corners. Returns the number of fans. The slots are bucketed by
  // root in one pass: a pass per fan over every slot was quadratic at a vertex of thousands of fans (100000
  // triangles on one edge took 22 s).
  template <class RootOf>
  std::size_t write_fans(Index v, Index begin, Index k, const RootOf& root_of_slot, Counts& counts) {
    fan_root_.resize(k);
    fan_start_.assign(k, 0);  // per root: first the size of its fan, then where its entries begin
    for (Index slot = 0; slot < k; ++slot) ++fan_start_[fan_root_[slot] = root_of_slot(slot)];
    Index at = 0;
    for (Index slot = 0; slot < k; ++slot)
      if (fan_root_[slot] == slot) at += std::exchange(fan_start_[slot], at);
    entries_.resize(k);
    fan_end_.assign(fan_start_.begin(), fan_start_.end());
    for (Index slot = 0; slot < k; ++slot) entries_[fan_end_[fan_root_[slot]]++] = begin + slot;
    std::size_t fans = 0;
    for (Index slot = 0; slot < k; ++slot) {
      if (fan_root_[slot] != slot) continue;
      const std::span<const Index> fan(entries_.data() + fan_start_[slot], fan_end_[slot] - fan_start_[slot]);
      const detail::VertexResult result = gather_.fan(fan);
      counts.fallback += result.status == NormalStatus::fallback;
      counts.undefined += result.status == NormalStatus::undefined;
      sink_.store(adjacency_, v, fans == 0, detail::from_double<T>(result.normal), fan);
      if (!corner_status_.empty())
        for (const Index entry : fan) corner_status_[adjacency_.corners[entry]] = result.status;
      ++fans;
    }
    return fans;
  }

  // Each edge once, from its smaller vertex.
  void count_edge(Index v, Index w, EdgeKind kind, Counts& counts) {
    ++counts.by_kind[static_cast<int>(kind)];
    if (edges_ && kind != EdgeKind::smooth) edges_->push_back({v, w, kind});
  }

  static void add_counts(const Counts& local, std::size_t fans_here, Counts& counts) {
    for (int i = 0; i < 7; ++i) counts.by_kind[i] += local.by_kind[i];
    counts.fallback += local.fallback;
    counts.undefined += local.undefined;
    counts.fans += fans_here;
    counts.split_vertices += fans_here > 1;
  }

  static Index root_of(Index* root, Index i) {
    while (root[i] != i) i = root[i];
    return i;
  }

  EdgeKind classify_edge(Index v, Index begin, std::span<const EdgeSide> sides) const {
    if (sides.size() == 1) return EdgeKind::boundary;
    if (sides.size() > 2) return EdgeKind::non_manifold;
    if (sides[0].outgoing == sides[1].outgoing) return EdgeKind::inconsistent;
    const Index face_a = adjacency_.faces[begin + sides[0].slot];
    const Index face_b = adjacency_.faces[begin + sides[1].slot];
    return classify_interior_edge(v, sides[0].other, face_a, face_b,
                                  [&](Index face) { return gather_.direction(face); });
  }

  // A consistently oriented manifold edge {v, w} between faces a and b; `direction` gives a face's normal
  // direction (any length; zero when degenerate), asked for only when the crease angle decides.
  template <class Direction>
  EdgeKind classify_interior_edge(Index v, Index w, Index face_a, Index face_b, const Direction& direction) const {
    if (every_edge_sharp_) return EdgeKind::crease;
    if (!marked_.empty() && std::binary_search(marked_.begin(), marked_.end(), edge_key(v, w))) return EdgeKind::marked;
    if (!marks_.face_smoothing_groups.empty()) {
      const std::uint32_t ga = marks_.face_smoothing_groups[face_a];
      const std::uint32_t gb = marks_.face_smoothing_groups[face_b];
      if (ga == 0 || gb == 0 || ga != gb) return EdgeKind::smoothing_group;
    }
    if (no_crease_) return EdgeKind::smooth;  // 180 degrees: sin(pi) rounds to 1e-16, which must not count
    const Vec3d na = direction(face_a);
    const Vec3d nb = direction(face_b);
    // A degenerate face has no direction to disagree with: it joins the fan.
    const bool a_zero = na.x == 0 && na.y == 0 && na.z == 0;
    const bool b_zero = nb.x == 0 && nb.y == 0 && nb.z == 0;
    if (a_zero || b_zero) return EdgeKind::smooth;
    // For normals at angle a in [0, pi] and a crease t in (0, pi]: a > t exactly when
    // sin(a - t) = sin a cos t - cos a sin t > 0. Sine and cosine parts as |na x nb| and na . nb keep small
    // angles accurate (acos of the dot product would not), with no transcendental call per edge; both scale
    // with |na| |nb|, so the directions need not be unit. Scalar by scalar, and length() only where the
    // square leaves the safe range: a Vec3d passed to a call goes through the stack, and reloading it stalls.
    const double cx = na.y * nb.z - na.z * nb.y;
    const double cy = na.z * nb.x - na.x * nb.z;
    const double cz = na.x * nb.y - na.y * nb.x;
    const double sine_squared = cx * cx + cy * cy + cz * cz;
    const double cosine = na.x * nb.x + na.y * nb.y + na.z * nb.z;
    const double cosine_squared = cosine * cosine;
    if (sine_squared < 0x1p+1000 && cosine_squared < 0x1p+1000 &&
        (sine_squared > 0x1p-1000 || cosine_squared > 0x1p-1000)) {
      // The same sign without a square root (its latency sat on every edge): with sin t > 0, compare the
      // squares of both sides where their signs agree.
      if (cos_crease_ >= 0) {
        const bool beyond = cosine <= 0 || sine_squared * cos_crease_squared_ > cosine_squared * sin_crease_squared_;
        return beyond ? EdgeKind::crease : EdgeKind::smooth;
      }
      const bool beyond = cosine < 0 && sine_squared * cos_crease_squared_ < cosine_squared * sin_crease_squared_;
      return beyond ? EdgeKind::crease : EdgeKind::smooth;
    }
    const double sine = length(Vec3d{cx, cy, cz});
    return sine * cos_crease_ - cosine * sin_crease_ > 0 ? EdgeKind::crease : EdgeKind::smooth;
  }

  const MeshView<T>& mesh_;
  const VertexCorners& adjacency_;
  const SharpEdgeMarks& marks_;
  const std::vector<std::uint64_t>& marked_;
  double cos_crease_, sin_crease_;  // of the crease angle
  double cos_crease_squared_ = cos_crease_ * cos_crease_;
  double sin_crease_squared_ = sin_crease_ * sin_crease_;
  bool every_edge_sharp_;
  bool no_crease_;
  Gatherer gather_;
  std::span<NormalStatus> corner_status_;  // details asked for, or empty / null
  std::vector<ClassifiedEdge>* edges_;
  std::vector<EdgeSide> sides_;  // scratch, reused across the vertices of one worker
  std::vector<Index> parent_;
  std::vector<Index> entries_;                         // write_fans' scratch: the fans' entries, fan after fan
  std::vector<Index> fan_root_, fan_start_, fan_end_;  // per slot
  std::span<const std::uint8_t> outside_cone_;  // per vertex (mark_cones_and_write_smooth), or empty: no smooth_ring
  FanSink<T>& sink_;
};

// Both outputs: per corner (corner_normals not empty) or indexed.
template <class T>
CornerNormalsReport corner_fans(const MeshView<T>& mesh, const VertexCorners& adjacency,
                                const CornerNormalsOptions& options, const SharpEdgeMarks& marks,
                                std::span<Vec3<T>> corner_normals, IndexedCornerNormals<T>* indexed,
                                NormalsWorkspace* workspace, const CornerNormalsDetails& details) {
  const std::size_t vertices = mesh.vertex_count();
  if (!marks.face_smoothing_groups.empty() && marks.face_smoothing_groups.size() != mesh.face_count())
    throw std::invalid_argument("per_corner_normals: one smoothing group per face expected");
  if (!(options.crease_degrees >= 0 && options.crease_degrees <= 180))
    throw std::invalid_argument("per_corner_normals: crease angle must be in [0, 180] degrees");
  if (!details.corner_status.empty() && details.corner_status.size() != mesh.corner_count())
    throw std::invalid_argument("per_corner_normals: corner_status.size() != corner count");
  std::vector<std::uint64_t> marked;
  marked.reserve(marks.sharp_edges.size());
  for (const auto& [a, b] : marks.sharp_edges) {
    if (a >= vertices || b >= vertices)
      throw std::invalid_argument("per_corner_normals: marked edge (" + std::to_string(a) + ", " + std::to_string(b) +
                                  ") has a vertex index >= vertex count " + std::to_string(vertices));
    marked.push_back(edge_key(a, b));
  }
  std::sort(marked.begin(), marked.end());

  detail::check_adjacency(vertices, mesh.corner_count(), adjacency, "per_corner_normals");
  detail::check_given_choices(options.automatic_choices, options.weighting, vertices, "per_corner_normals");
  NormalsWorkspace own_workspace;
  NormalsWorkspace& scratch = workspace ? *workspace : own_workspace;
  CornerNormalsReport report;
  Counts counts[detail::max_workers] = {};
  std::vector<ClassifiedEdge> edges[detail::max_workers];  // each worker's, for details.edges
  std::span<std::array<double, 4>> sums;                   // the fast path's vertex sums, when there is one
  std::span<const std::uint8_t> outside_cone;  // mark_cones_and_write_smooth's, when smooth_ring may be used
  FanSink<T> sinks[detail::max_workers];
  if (indexed) {  // after check_adjacency above, so that a wrong adjacency allocates nothing
    detail::reserve_huge(indexed->fan_normals, vertices);
    indexed->fan_normals.assign(vertices, Vec3<T>{});  // an isolated vertex keeps zero
    detail::resize_huge(indexed->corner_fan, mesh.corner_count());
  }
  for (FanSink<T>& sink : sinks) {
    sink.corner_normals = corner_normals;
    if (indexed) {
      sink.first_fan = indexed->fan_normals;
      sink.corner_fan = indexed->corner_fan;
    }
  }
  const auto gather_fans = [&](const auto& make_gatherer) {
    detail::parallel_for(vertices, options.threads, 1 << 12, [&](int worker, std::size_t begin, std::size_t end) {
      CornerFans fans(mesh, adjacency, options, marks, marked, make_gatherer(), details.corner_status,
                      details.edges ? &edges[worker] : nullptr, outside_cone, sinks[worker]);
      Counts local;
      constexpr std::size_t ahead = 16;  // vertices between asking for a vertex's faces and using them
      for (std::size_t v = begin; v < end; ++v) {
        if (v + ahead < end) fans.prefetch(static_cast<Index>(v + ahead));
        fans.vertex(static_cast<Index>(v), local, sums);
      }
      counts[worker] = local;
    });
  };
  if (is_fit(options.weighting)) {
    report.degenerate_faces =
        detail::prepare_faces(mesh, adjacency, options.threads, &scratch, own_workspace, "per_corner_normals").second;
    const detail::PrecomputedFaces faces{scratch.face_vectors, scratch.face_scalars};
    const detail::FitInputs fit =
        detail::fit_inputs(mesh, adjacency, options.weighting, options.threads, scratch, options.automatic_choices);
    gather_fans([&] {
      return detail::FanGatherer<T, detail::PrecomputedFaces>(mesh, adjacency, options.weighting, faces, fit.choices,
                                                              &fit.one_rings, &fit.starts);
    });
  } else {
    check_structure(mesh, "per_corner_normals", options.threads);
    report.degenerate_faces =
        detail::compute_face_terms(mesh, options.weighting, options.threads, scratch).degenerate_faces;
    detail::accumulate_vertex_terms(mesh, detail::IncidentFaces::of(adjacency), options.weighting, options.threads,
                                    scratch);
    sums = scratch.vertex_sums;
    detail::resize_huge(scratch.vertex_flags, vertices);
    normalize_vertex_sums(adjacency.offsets, sums, scratch.vertex_flags, options.threads);
    // smooth_ring: only without marks or smoothing groups (which can make a smooth-looking edge sharp), for a
    // crease above zero, and with an adjacency that knows its closed rings.
    if (marked.empty() && marks.face_smoothing_groups.empty() && options.crease_degrees > 1e-6 &&
        !adjacency.closed_ring.empty()) {
      outside_cone = scratch.vertex_flags;
      mark_cones_and_write_smooth(mesh, scratch, options.crease_degrees, options.threads, scratch.vertex_flags,
                                  corner_normals, indexed ? std::span(indexed->corner_fan) : std::span<Index>(),
                                  details.corner_status);
    }
    gather_fans([&] { return detail::TermGatherer<T>(mesh, adjacency, options.weighting, scratch); });
  }
  if (indexed) {  // the further fans after all vertices, in worker (so vertex) order
    for (const FanSink<T>& sink : sinks) {
      const auto base = static_cast<Index>(indexed->fan_normals.size());
      indexed->fan_normals.insert(indexed->fan_normals.end(), sink.further.begin(), sink.further.end());
      for (const Index c : sink.further_corners) indexed->corner_fan[c] += base;
    }
  }
  for (const Counts& c : counts) {
    report.boundary_edges += c.by_kind[static_cast<int>(EdgeKind::boundary)];
    report.non_manifold_edges += c.by_kind[static_cast<int>(EdgeKind::non_manifold)];
    report.inconsistent_edges += c.by_kind[static_cast<int>(EdgeKind::inconsistent)];
    report.marked_edges += c.by_kind[static_cast<int>(EdgeKind::marked)];
    report.smoothing_group_edges += c.by_kind[static_cast<int>(EdgeKind::smoothing_group)];
    report.crease_edges += c.by_kind[static_cast<int>(EdgeKind::crease)];
    report.fans += c.fans;
    report.split_vertices += c.split_vertices;
    report.fallback_fans += c.fallback;
    report.undefined_fans += c.undefined;
    report.isolated_vertices += c.isolated;
  }
  if (details.edges) {
    details.edges->clear();
    for (const auto& found : edges) details.edges->insert(details.edges->end(), found.begin(), found.end());
    std::sort(details.edges->begin(), details.edges->end(),
              [](const ClassifiedEdge& x, const ClassifiedEdge& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  }
  report.sharp_edges = report.non_manifold_edges + report.inconsistent_edges + report.marked_edges +
                       report.smoothing_group_edges + report.crease_edges;
  return report;
}

}  // namespace

template <class T>
CornerNormalsReport per_corner_normals(const MeshView<T>& mesh, const VertexCorners& adjacency,
                                       const CornerNormalsOptions& options, const SharpEdgeMarks& marks,
                                       std::span<Vec3<T>> corner_normals, NormalsWorkspace* workspace,
                                       const CornerNormalsDetails& details) {
  if (corner_normals.size() != mesh.corner_count())
    throw std::invalid_argument("per_corner_normals: corner_normals.size() != corner count");
  return corner_fans<T>(mesh, adjacency, options, marks, corner_normals, nullptr, workspace, details);
}

template <class T>
CornerNormalsReport per_corner_normals(const MeshView<T>& mesh, const VertexCorners& adjacency,
                                       const CornerNormalsOptions& options, const SharpEdgeMarks& marks,
                                       IndexedCornerNormals<T>& normals, NormalsWorkspace* workspace,
                                       const CornerNormalsDetails& details) {
  return corner_fans(mesh, adjacency, options, marks, std::span<Vec3<T>>(), &normals, workspace, details);
}

template CornerNormalsReport per_corner_normals(const MeshView<float>&, const VertexCorners&,
                                                const CornerNormalsOptions&, const SharpEdgeMarks&,
                                                std::span<Vec3<float>>, NormalsWorkspace*, const CornerNormalsDetails&);
template CornerNormalsReport per_corner_normals(const MeshView<double>&, const VertexCorners&,
                                                const CornerNormalsOptions&, const SharpEdgeMarks&,
                                                std::span<Vec3<double>>, NormalsWorkspace*,
                                                const CornerNormalsDetails&);

template CornerNormalsReport per_corner_normals(const MeshView<float>&, const VertexCorners&,
                                                const CornerNormalsOptions&, const SharpEdgeMarks&,
                                                IndexedCornerNormals<float>&, NormalsWorkspace*,
                                                const CornerNormalsDetails&);
template CornerNormalsReport per_corner_normals(const MeshView<double>&, const VertexCorners&,
                                                const CornerNormalsOptions&, const SharpEdgeMarks&,
                                                IndexedCornerNormals<double>&, NormalsWorkspace*,
                                                const CornerNormalsDetails&);

}  // namespace normals
