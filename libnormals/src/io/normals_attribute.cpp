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
