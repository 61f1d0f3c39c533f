#include "normals/weld.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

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
// coordinates, found in an open-addressing table (a node-based map costs several times more on large meshes,
// and this runs on every file by default).
std::vector<Index> exact_representatives(const PolygonMesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  std::vector<Index> representative(n);
  std::size_t slots = 16;
  while (slots < 2 * n) slots *= 2;
  constexpr Index empty_slot = ~Index(0);
  std::vector<Index> table(slots, empty_slot);
  const TripleHash hash;
  for (std::size_t v = 0; v < n; ++v) {
    representative[v] = static_cast<Index>(v);
    const Vec3d p = mesh.positions[v];
    if (!is_finite(p)) continue;
    const std::array<std::uint64_t, 3> key = position_bits(p);
    for (std::size_t slot = hash(key) & (slots - 1);; slot = (slot + 1) & (slots - 1)) {
      const Index other = table[slot];
      if (other == empty_slot) {
        table[slot] = static_cast<Index>(v);
        break;
      }
      if (position_bits(mesh.positions[other]) == key) {
        representative[v] = other;
        break;
      }
    }
  }
  return representative;
}

}  // namespace

std::vector<Index> weld_vertices(const PolygonMesh& mesh, double tolerance) {
  if (!(tolerance >= 0) || !std::isfinite(tolerance))
    throw std::invalid_argument("weld_vertices: tolerance must be finite and >= 0");
  if (tolerance == 0) return exact_representatives(mesh);
  const std::size_t n = mesh.vertex_count();
  std::vector<Index> parent(n);
  for (std::size_t v = 0; v < n; ++v) parent[v] = static_cast<Index>(v);
  {
    // Within tolerance: a grid of cells the size of the tolerance; close pairs lie in neighbouring cells.
    std::unordered_map<std::array<std::int64_t, 3>, std::vector<Index>, TripleHash> cells;
    const auto cell_of = [&](Vec3d p) {
      return std::array<std::int64_t, 3>{static_cast<std::int64_t>(std::floor(p.x / tolerance)),
                                         static_cast<std::int64_t>(std::floor(p.y / tolerance)),
                                         static_cast<std::int64_t>(std::floor(p.z / tolerance))};
    };
    constexpr double limit = 0x1p62;  // cells beyond this cannot be indexed: such points only weld exactly
    for (std::size_t v = 0; v < n; ++v) {
      const Vec3d p = mesh.positions[v];
      if (!is_finite(p) || max_abs_component(p) / tolerance >= limit) continue;
      cells[cell_of(p)].push_back(static_cast<Index>(v));
    }
    const double squared = tolerance * tolerance;
    for (const auto& [cell, members] : cells) {
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            const auto other = cells.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
            if (other == cells.end()) continue;
            for (const Index a : members)
              for (const Index b : other->second) {
                if (b <= a) continue;
                const Vec3d d = mesh.positions[a] - mesh.positions[b];
                if (dot(d, d) <= squared) unite(parent, a, b);
              }
          }
    }
  }
  for (std::size_t v = 0; v < n; ++v) parent[v] = find_root(parent, static_cast<Index>(v));
  return parent;
}

PolygonMesh welded_connectivity(const PolygonMesh& mesh, const std::vector<Index>& representative) {
  if (representative.size() != mesh.vertex_count())
    throw std::invalid_argument("welded_connectivity: one representative per vertex expected");
  PolygonMesh welded = mesh;
  for (Index& v : welded.face_indices) v = representative[v];
  return welded;
}

double bounding_box_diagonal(const PolygonMesh& mesh) {
  Vec3d low{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
            std::numeric_limits<double>::infinity()};
  Vec3d high = -low;
  bool any = false;
  for (const Vec3d& p : mesh.positions) {
    if (!is_finite(p)) continue;
    any = true;
    for (int i = 0; i < 3; ++i) {
      low[i] = std::min(low[i], p[i]);
      high[i] = std::max(high[i], p[i]);
    }
  }
  return any ? length(high - low) : 0;
}

}  // namespace normals
