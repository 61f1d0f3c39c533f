#include "normals/vertex_corners.h"

namespace normals {

VertexCorners build_vertex_corners(std::size_t vertex_count, std::span<const Index> face_offsets,
                                   std::span<const Index> face_indices) {
  check_structure(vertex_count, face_offsets, face_indices, "build_vertex_corners");

  VertexCorners adjacency;
  adjacency.offsets.assign(vertex_count + 1, 0);
  for (const Index v : face_indices) ++adjacency.offsets[v + 1];
  for (std::size_t v = 0; v < vertex_count; ++v) adjacency.offsets[v + 1] += adjacency.offsets[v];

  adjacency.corners.resize(face_indices.size());
  adjacency.faces.resize(face_indices.size());
  std::vector<Index> cursor(adjacency.offsets.begin(), adjacency.offsets.end() - 1);
  const std::size_t faces = face_offsets.size() - 1;
  // Corners are visited in ascending order, so each vertex's entries come out ascending (a counting sort).
  for (std::size_t f = 0; f < faces; ++f) {
    for (Index c = face_offsets[f]; c < face_offsets[f + 1]; ++c) {
      const Index slot = cursor[face_indices[c]]++;
      adjacency.corners[slot] = c;
      adjacency.faces[slot] = static_cast<Index>(f);
    }
  }
  return adjacency;
}

}  // namespace normals
