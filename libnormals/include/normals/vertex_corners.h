// The vertex -> corner adjacency: which face corners sit on each vertex.
//
// Built once per connectivity and reusable while only positions change (a deforming mesh), it lets every
// vertex gather its own normal independently, which is what makes the parallel results bit-identical for
// any thread count.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "normals/mesh.h"
#include "normals/uninitialized_vector.h"

namespace normals {

struct VertexCorners {
  // Entries of vertex v are [offsets[v], offsets[v+1]); V+1 offsets.
  UninitializedVector<Index> offsets;
  // Corner index of each entry, ascending within a vertex.
  UninitializedVector<Index> corners;
  // Face of each entry (parallel to corners).
  UninitializedVector<Index> faces;
  // Per vertex, 1 when its corners form one closed ring: each neighbour w is the next vertex of exactly one of
  // its corners and the previous vertex of exactly one, those links run around all the corners in one cycle,
  // and no face repeats the vertex (an interior vertex of a consistently oriented manifold); else 0. Where it
  // is 1 only a crease can split the vertex's corners, which lets corner normals skip the ring analysis on
  // smooth parts. Empty (e.g. an adjacency assembled by hand): every vertex is analysed.
  UninitializedVector<std::uint8_t> closed_ring;
  // The vertices whose last face exceeds their first by more than long_span (face indices), ascending. Any other
  // vertex with faces on both sides of a face index b has its first face within long_span below b, so that a
  // split of the faces into shares finds the vertices across its borders without reading every vertex's
  // entries. long_span 0 (an adjacency assembled by hand, or one with too many such vertices to be worth
  // listing): not known, every vertex is read.
  Index long_span = 0;
  UninitializedVector<Index> long_span_vertices;

  std::size_t vertex_count() const { return offsets.empty() ? 0 : offsets.size() - 1; }
};

// Builds the adjacency of a mesh with vertex_count vertices, on up to `threads` workers (0: all cores; the
// result is the same for any count). Preconditions: those of check_structure (throws std::invalid_argument
// otherwise).
VertexCorners build_vertex_corners(std::size_t vertex_count, std::span<const Index> face_offsets,
                                   std::span<const Index> face_indices, int threads = 1);

template <class T>
VertexCorners build_vertex_corners(const MeshView<T>& mesh, int threads = 1) {
  return build_vertex_corners(mesh.vertex_count(), mesh.face_offsets, mesh.face_indices, threads);
}

}  // namespace normals
