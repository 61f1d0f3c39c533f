#include "normals/io/normals_attribute.h"

#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace normals::io {

std::vector<Vec3d> per_corner_values(const PolygonMesh& mesh, const NormalsAttribute& normals) {
  std::vector<Vec3d> corners(mesh.corner_count());
  for (std::size_t c = 0; c < mesh.corner_count(); ++c) {
    const Index i = normals.per_corner() ? normals.corner_values[c] : mesh.face_indices[c];
    if (i < normals.values.size()) corners[c] = normals.values[i];
  }
  return corners;
}

namespace {

constexpr Index none = ~Index(0);

// Corners regrouped by (vertex, key) in one pass in corner order: a vertex's first key keeps the vertex's
// index, each further key of it a new group after the vertices, in the order their first corners come. A
// vertex's groups are chained, so a corner compares with as many keys as its vertex has, which is small (its
// smooth fans, its distinct file normals) until a hostile file gives one vertex thousands (a fan of 30000
// faces on one edge took 22 s): past chain_limit its groups go to a map instead.
class CornerGroups {
 public:
  explicit CornerGroups(std::size_t vertices)
      : source_(vertices), key_(vertices, none), next_(vertices, none), count_(vertices, 0) {
    std::iota(source_.begin(), source_.end(), Index(0));
  }

  // The group of a corner of vertex v whose key is `key`, made when it is the first.
  Index group(Index v, Index key) {
    if (count_[v] > chain_limit) {
      const auto [it, made] = large_.try_emplace(pair(v, key), static_cast<Index>(source_.size()));
      if (made) append(v, key);
      return it->second;
    }
    if (count_[v] == 0) {  // its first corner
      key_[v] = key;
      count_[v] = 1;
      return v;
    }
    Index g = v;
    while (key_[g] != key) {
      if (next_[g] == none) {
        next_[g] = append(v, key);
        if (++count_[v] > chain_limit)
          for (Index h = v; h != none; h = next_[h]) large_.emplace(pair(v, key_[h]), h);
      }
      g = next_[g];
    }
    return g;
  }

  std::vector<Index>& sources() { return source_; }
  std::vector<Index>& keys() { return key_; }  // none for a vertex no corner uses

 private:
  static constexpr Index chain_limit = 8;
  static std::uint64_t pair(Index v, Index key) { return (std::uint64_t{v} << 32) | key; }

  Index append(Index v, Index key) {
    const auto g = static_cast<Index>(source_.size());
    source_.push_back(v);
    key_.push_back(key);
    next_.push_back(none);
    return g;
  }

  std::vector<Index> source_, key_;                 // per group: its vertex and key
  std::vector<Index> next_;                         // per group: the next group of its vertex, while chained
  std::vector<Index> count_;                        // per vertex: its groups (0: no corner yet), up to chain_limit + 1
  std::unordered_map<std::uint64_t, Index> large_;  // (vertex, key) -> group, for vertices past chain_limit
};

}  // namespace

NormalsAttribute group_by_vertex(const PolygonMesh& mesh, const NormalsAttribute& normals) {
  if (normals.corner_values.size() != mesh.corner_count())
    throw std::invalid_argument("group_by_vertex: one normal index per corner expected");
  NormalsAttribute result;
  result.corner_values.resize(mesh.corner_count());
  CornerGroups groups(mesh.vertex_count());
  for (std::size_t c = 0; c < mesh.corner_count(); ++c) {
    const Index from = normals.corner_values[c];
    if (from >= normals.values.size()) throw std::invalid_argument("group_by_vertex: normal index out of range");
    result.corner_values[c] = groups.group(mesh.face_indices[c], from);
  }
  result.values.resize(groups.keys().size());
  for (std::size_t g = 0; g < result.values.size(); ++g)
    if (groups.keys()[g] != none) result.values[g] = normals.values[groups.keys()[g]];
  if (result.values.size() == mesh.vertex_count()) result.corner_values = {};
  return result;
}

VertexSplit split_vertices_by_corner_normals(const PolygonMesh& mesh, std::span<const Index> corner_values) {
  if (corner_values.size() != mesh.corner_count())
    throw std::invalid_argument("split_vertices_by_corner_normals: one normal index per corner expected");
  VertexSplit split;
  split.corner_vertex.resize(corner_values.size());
  CornerGroups groups(mesh.vertex_count());
  for (std::size_t c = 0; c < corner_values.size(); ++c)
    split.corner_vertex[c] = groups.group(mesh.face_indices[c], corner_values[c]);
  split.source_vertex = std::move(groups.sources());
  split.normal = std::move(groups.keys());
  return split;
}

}  // namespace normals::io
