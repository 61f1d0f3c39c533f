// The vertex -> corner adjacency: which face corners sit on each vertex.
//
// Built once per connectivity and reusable while only positions change (a deforming mesh), it lets every
// vertex gather its own normal independently, which is what makes the parallel results bit-identical for
// any thread count.
#pragma once

#include <span>
#include <vector>

#include "normals/mesh.h"

namespace normals {

struct VertexCorners {
  // Entries of vertex v are [offsets[v], offsets[v+1]); V+1 offsets.
  std::vector<Index> offsets;
  // Corner index of each entry, ascending within a vertex.
  std::vector<Index> corners;
  // Face of each entry (parallel to corners).
  std::vector<Index> faces;

  std::size_t vertex_count() const { return offsets.empty() ? 0 : offsets.size() - 1; }
};

// Builds the adjacency of a mesh with vertex_count vertices. Preconditions: those of check_structure
// (throws std::invalid_argument otherwise).
VertexCorners build_vertex_corners(std::size_t vertex_count, std::span<const Index> face_offsets,
                                   std::span<const Index> face_indices);

template <class T>
VertexCorners build_vertex_corners(const MeshView<T>& mesh) {
  return build_vertex_corners(mesh.vertex_count(), mesh.face_offsets, mesh.face_indices);
}

}  // namespace normals
