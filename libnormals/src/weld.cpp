#include "normals/weld.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <unordered_map>

#include "geometry.h"
#include "parallel.h"
#include "union_find.h"

namespace normals {
namespace {

using detail::find_root;
using detail::unite;

// Hash of three 64-bit words (grid cells, or coordinate bits).
struct TripleHash {
  template <class Word>
  std::size_t operator()(const std::array<Word, 3>& c) const {
    const auto h = static_cast<std::uint64_t>(c[0]) * 0x9E3779B97F4A7C15ull ^
                   static_cast<std::uint64_t>(c[1]) * 0xC2B2AE3D27D4EB4Full ^
                   static_cast<std::uint64_t>(c[2]) * 0x165667B19E3779F9ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

std::array<std::uint64_t, 3> position_bits(Vec3d p) {
  return {std::bit_cast<std::uint64_t>(p.x + 0.0), std::bit_cast<std::uint64_t>(p.y + 0.0),
          std::bit_cast<std::uint64_t>(p.z + 0.0)};  // + 0.0: -0 welds with +0
}

// Exact welding is an equivalence, so no union-find: each vertex's representative is the first vertex with its
// coordinates, found in an open-addressing table. This runs on every file by default, so it is built for
// speed: each slot holds a vertex and 32 bits of its hash (a probe reads a vertex's coordinates only when those
// match), and the slot of the vertex a few steps ahead is prefetched, so that the table's cache misses overlap
// instead of following one another (a node-based map is several times slower on large meshes).
std::vector<Index> exact_representatives(const PolygonMesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  std::vector<Index> representative(n);
  // At most 2/3 full; any size, a hash's high bits scaled to it (fresh memory costs as much as the probes).
  const std::size_t slots = n + n / 2 + 16;
  const auto slot_of = [slots](std::uint64_t h) { return static_cast<std::size_t>((h >> 32) * slots >> 32); };
  constexpr std::uint64_t empty_slot = ~std::uint64_t{0};
  std::vector<std::uint64_t> table(slots, empty_slot);  // (hash >> 32) << 32 | vertex
  const TripleHash hash;
  const auto hash_of = [&](std::size_t v) -> std::uint64_t { return hash(position_bits(mesh.positions[v])); };
  constexpr std::size_t ahead = 16;
  for (std::size_t v = 0; v < n; ++v) {
    if (v + ahead < n) __builtin_prefetch(&table[slot_of(hash_of(v + ahead))]);
    representative[v] = static_cast<Index>(v);
    const Vec3d p = mesh.positions[v];
    if (!is_finite(p)) continue;
    const std::array<std::uint64_t, 3> key = position_bits(p);
    const std::uint64_t h = hash(key);
    const std::uint64_t tag = h >> 32 << 32;
    for (std::size_t slot = slot_of(h);; slot = slot + 1 == slots ? 0 : slot + 1) {
      const std::uint64_t entry = table[slot];
      if (entry == empty_slot) {
        table[slot] = tag | v;
        break;
      }
      const auto other = static_cast<Index>(entry);
      if ((entry & ~std::uint64_t{0xffffffffu}) == tag && position_bits(mesh.positions[other]) == key) {
        representative[v] = other;
        break;
      }
    }
  }
  return representative;
}

// The vertices of one eighth of a grid cell: closer to each other than the tolerance (its diagonal is 0.87 of
// it), so one set, united without a comparison.
struct Group {
  std::vector<Index> members;
  BoundingBox box;  // the members' bounding box
};

// A grid cell as wide as the tolerance, by eighths (x, y, z halves as the bits of the index).
struct Cell {
  std::array<std::int32_t, 8> group{-1, -1, -1, -1, -1, -1, -1, -1};  // into the groups array; -1: none
};

BoundingBox box_of(const PolygonMesh& mesh, std::span<const Index> members) {
  BoundingBox box;
  for (const Index v : members) box.add(mesh.positions[v]);
  return box;
}

// The smallest and the largest distance between points of two boxes, squared (0 where they overlap).
double squared_gap(const BoundingBox& a, const BoundingBox& b) {
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    const double gap = std::max({0.0, a.low[i] - b.high[i], b.low[i] - a.high[i]});
    sum += gap * gap;
  }
  return sum;
}
double squared_span(const BoundingBox& a, const BoundingBox& b) {
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    const double span = std::max(a.high[i] - b.low[i], b.high[i] - a.low[i]);
    sum += span * span;
  }
  return sum;
}

// Whether some point of `a` lies within sqrt(squared) of some point of `b`: pairs compared directly when few,
// else the larger side halved along its box's longest axis and each half tried, so that boxes farther apart
// than the tolerance, or wholly within it, are settled without comparing their points (two groups along
// parallel lines just beyond the tolerance compared every pair: 20000 x 20000 took 0.4 s). The members are
// reordered.
std::optional<std::array<Index, 2>> close_pair(const PolygonMesh& mesh, std::span<Index> a, const BoundingBox& box_a,
                                               std::span<Index> b, const BoundingBox& box_b, double squared) {
  if (squared_gap(box_a, box_b) > squared) return std::nullopt;
  if (squared_span(box_a, box_b) <= squared) return std::array<Index, 2>{a.front(), b.front()};
  if (a.size() * b.size() <= 256) {
    for (const Index u : a)
      for (const Index w : b) {
        const Vec3d d = mesh.positions[u] - mesh.positions[w];
        if (dot(d, d) <= squared) return std::array<Index, 2>{u, w};
      }
    return std::nullopt;
  }
  const bool split_a = a.size() >= b.size();
  const std::span<Index> side = split_a ? a : b;
  const BoundingBox& box = split_a ? box_a : box_b;
  int axis = 0;
  for (int i = 1; i < 3; ++i)
    if (box.high[i] - box.low[i] > box.high[axis] - box.low[axis]) axis = i;
  const std::size_t half = side.size() / 2;
  std::nth_element(side.begin(), side.begin() + static_cast<std::ptrdiff_t>(half), side.end(),
                   [&](Index u, Index w) { return mesh.positions[u][axis] < mesh.positions[w][axis]; });
  for (const std::span<Index> part : {side.first(half), side.subspan(half)}) {
    const BoundingBox part_box = box_of(mesh, part);
    const auto found = split_a ? close_pair(mesh, part, part_box, b, box_b, squared)
                               : close_pair(mesh, a, box_a, part, part_box, squared);
    if (found) return found;
  }
  return std::nullopt;
}

// Unites every two vertices within `tolerance` of each other. Close pairs lie in neighbouring cells of a grid
// as wide as the tolerance; inside a cell, the vertices of each eighth are one set already (Group). Two groups
// in one set need no look; for the others close_pair looks for one close pair (one suffices). (Every pair
// of vertices in neighbouring cells was compared: --weld 1 took 11 s on 110000 vertices, and a large mesh at
// --weld 0.01 did not finish.)
void weld_within(const PolygonMesh& mesh, double tolerance, std::vector<Index>& parent) {
  std::unordered_map<std::array<std::int64_t, 3>, Cell, TripleHash> cells;
  std::vector<Group> groups;
  constexpr double limit = 0x1p61;  // cells beyond this cannot be indexed: such points do not weld
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3d p = mesh.positions[v];
    if (!is_finite(p) || max_abs_component(p) / tolerance >= limit) continue;
    std::array<std::int64_t, 3> key;
    int eighth = 0;
    for (int i = 0; i < 3; ++i) {
      const double q = p[i] / tolerance;
      key[i] = static_cast<std::int64_t>(std::floor(q));
      // 2q is exact, so its floor is 2 key or 2 key + 1.
      eighth |= static_cast<int>(static_cast<std::int64_t>(std::floor(2 * q)) - 2 * key[i]) << i;
    }
    std::int32_t& g = cells[key].group[eighth];
    if (g < 0) {
      g = static_cast<std::int32_t>(groups.size());
      groups.emplace_back();
    }
    Group& group = groups[g];
    if (!group.members.empty()) unite(parent, group.members.front(), static_cast<Index>(v));
    group.box.add(p);
    group.members.push_back(static_cast<Index>(v));
  }
  const double squared = tolerance * tolerance;
  const auto join_if_close = [&](Group& a, Group& b) {
    if (find_root(parent, a.members.front()) == find_root(parent, b.members.front())) return;
    if (const auto pair = close_pair(mesh, a.members, a.box, b.members, b.box, squared))
      unite(parent, (*pair)[0], (*pair)[1]);
  };
  for (auto& [key, cell] : cells)
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const std::array<std::int64_t, 3> near{key[0] + dx, key[1] + dy, key[2] + dz};
          if (near < key) continue;  // each pair of cells once, and the cell with itself
          const auto other = cells.find(near);
          if (other == cells.end()) continue;
          for (int a = 0; a < 8; ++a)
            for (int b = near == key ? a + 1 : 0; b < 8; ++b)
              if (cell.group[a] >= 0 && other->second.group[b] >= 0)
                join_if_close(groups[cell.group[a]], groups[other->second.group[b]]);
        }
}

}  // namespace

std::vector<Index> weld_vertices(const PolygonMesh& mesh, double tolerance) {
  if (!(tolerance >= 0) || !std::isfinite(tolerance))
    throw std::invalid_argument("weld_vertices: tolerance must be finite and >= 0");
  if (tolerance == 0) return exact_representatives(mesh);
  const std::size_t n = mesh.vertex_count();
  std::vector<Index> parent(n);
  for (std::size_t v = 0; v < n; ++v) parent[v] = static_cast<Index>(v);
  weld_within(mesh, tolerance, parent);
  for (std::size_t v = 0; v < n; ++v) parent[v] = find_root(parent, static_cast<Index>(v));
  return parent;
}

namespace {

// A directed edge's hash: edge_hash(a, b) - edge_hash(b, a) over a mesh's edges sums to zero when each edge
// has its reverse.
inline std::uint64_t edge_hash(Index a, Index b) {
  std::uint64_t h = (std::uint64_t{a} << 32 | b) * 0x9E3779B97F4A7C15ull;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  return h ^ (h >> 29);
}

// The sum over `count` triangles' directed edges, in a loop without branches so that it vectorizes (the
// faces' variable-length loop stayed scalar, and the check was a third of compute on a large mesh).
[[gnu::noinline]] std::uint64_t triangle_edge_sum(const Index* __restrict corners, std::size_t count) {
  std::uint64_t sum = 0;
  for (std::size_t t = 0; t < count; ++t) {
    const Index a = corners[3 * t], b = corners[3 * t + 1], c = corners[3 * t + 2];
    sum += edge_hash(a, b) - edge_hash(b, a) + edge_hash(b, c) - edge_hash(c, b) + edge_hash(c, a) - edge_hash(a, c);
  }
  return sum;
}

// Faces [begin, end): runs of triangles by the loop above, other faces corner by corner.
std::uint64_t edge_sum(const PolygonMesh& mesh, std::size_t begin, std::size_t end) {
  const Index* offsets = mesh.face_offsets.data();
  std::uint64_t sum = 0;
  for (std::size_t face = begin; face < end;) {
    const std::size_t run = detail::triangle_run_end(mesh.face_offsets, face, end);
    if (run > face) {
      sum += triangle_edge_sum(mesh.face_indices.data() + offsets[face], run - face);
      face = run;
      continue;
    }
    const Index first = offsets[face], last = offsets[face + 1];
    for (Index c = first; c < last; ++c) {
      const Index a = mesh.face_indices[c];
      const Index b = mesh.face_indices[c + 1 == last ? first : c + 1];
      sum += edge_hash(a, b) - edge_hash(b, a);
    }
    ++face;
  }
  return sum;
}

}  // namespace

bool every_edge_paired(const PolygonMesh& mesh, int threads) {
  // The sum over directed edges of edge_hash(a, b) - edge_hash(b, a): each edge and its reverse cancel, so it
  // is zero when every edge is paired, and for any other mesh nonzero but with probability 2^-64 (the hash
  // mixes its inputs).
  // Sums modulo 2^64 in any grouping are the same, so the workers' partial sums add up to the one sum.
  std::uint64_t sums[detail::max_workers] = {};
  detail::parallel_for(
      mesh.face_count(), threads, detail::light_items_per_worker,
      [&](int worker, std::size_t begin, std::size_t end) { sums[worker] = edge_sum(mesh, begin, end); });
  std::uint64_t total = 0;
  for (const std::uint64_t sum : sums) total += sum;
  return total == 0;
}

PolygonMesh welded_connectivity(const PolygonMesh& mesh, const std::vector<Index>& representative) {
  if (representative.size() != mesh.vertex_count())
    throw std::invalid_argument("welded_connectivity: one representative per vertex expected");
  PolygonMesh welded = mesh;
  for (Index& v : welded.face_indices) v = representative[v];
  return welded;
}

double bounding_box_diagonal(const PolygonMesh& mesh) {
  const BoundingBox box = bounding_box(mesh.positions);
  return box.empty() ? 0 : length(box.high - box.low);
}

}  // namespace normals
