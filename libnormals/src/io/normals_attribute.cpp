#include "normals/io/normals_attribute.h"

#include <numeric>
#include <stdexcept>

namespace normals::io {

std::vector<Vec3d> per_corner_values(const PolygonMesh& mesh, const NormalsAttribute& normals) {
  std::vector<Vec3d> corners(mesh.corner_count());
  for (std::size_t c = 0; c < mesh.corner_count(); ++c) {
    const Index i = normals.per_corner() ? normals.corner_values[c] : mesh.face_indices[c];
    if (i < normals.values.size()) corners[c] = normals.values[i];
  }
  return corners;
}

NormalsAttribute group_by_vertex(const PolygonMesh& mesh, const NormalsAttribute& normals) {
  if (normals.corner_values.size() != mesh.corner_count())
    throw std::invalid_argument("group_by_vertex: one normal index per corner expected");
  constexpr Index none = ~Index(0);
  const std::size_t vertices = mesh.vertex_count();
  NormalsAttribute result;
  result.values.resize(vertices);
  result.corner_values.resize(mesh.corner_count());
  // Per output value, the input index it holds; the values of one vertex are chained through next_value, so a
  // corner compares with as many as the vertex has distinct ones.
  std::vector<Index> source(vertices, none), next_value(vertices, none);
  for (std::size_t c = 0; c < mesh.corner_count(); ++c) {
    const Index from = normals.corner_values[c];
    if (from >= normals.values.size()) throw std::invalid_argument("group_by_vertex: normal index out of range");
    Index i = mesh.face_indices[c];
    if (source[i] == none) {
      source[i] = from;
      result.values[i] = normals.values[from];
    }
    while (source[i] != from) {
      if (next_value[i] == none) {
        next_value[i] = static_cast<Index>(result.values.size());
        result.values.push_back(normals.values[from]);
        source.push_back(from);
        next_value.push_back(none);
      }
      i = next_value[i];
    }
    result.corner_values[c] = i;
  }
  if (result.values.size() == vertices) result.corner_values = {};
  return result;
}

VertexSplit split_vertices_by_corner_normals(const PolygonMesh& mesh, std::span<const Index> corner_values) {
  if (corner_values.size() != mesh.corner_count())
    throw std::invalid_argument("split_vertices_by_corner_normals: one normal index per corner expected");
  constexpr Index unused = ~Index(0);
  const std::size_t vertices = mesh.vertex_count();
  VertexSplit split;
  split.source_vertex.resize(vertices);
  std::iota(split.source_vertex.begin(), split.source_vertex.end(), Index(0));
  split.normal.assign(vertices, unused);
  split.corner_vertex.resize(corner_values.size());
  // Copies of vertex v are chained through next_copy so each corner finds its (vertex, normal) pair in
  // O(copies of v), which is small: the number of smooth fans around v.
  std::vector<Index> next_copy(vertices, unused);
  for (std::size_t c = 0; c < corner_values.size(); ++c) {
    Index v = mesh.face_indices[c];
    const Index n = corner_values[c];
    while (true) {
      if (split.normal[v] == unused) split.normal[v] = n;
      if (split.normal[v] == n) break;
      if (next_copy[v] == unused) {
        next_copy[v] = static_cast<Index>(split.source_vertex.size());
        split.source_vertex.push_back(split.source_vertex[v]);
        split.normal.push_back(n);
        next_copy.push_back(unused);
      }
      v = next_copy[v];
    }
    split.corner_vertex[c] = v;
  }
  return split;
}

}  // namespace normals::io
