// The face pass every vertex and corner method starts from: unit normals and areas of all faces, in double.
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include "huge_pages.h"
#include "normals/face_normals.h"
#include "normals/vertex_corners.h"
#include "normals/vertex_normals.h"

namespace normals::detail {

// Writes normals (and areas, unless empty) for every face; returns the number of degenerate faces.
// Checks the mesh structure first (std::invalid_argument).
template <class T, class Out>
std::size_t compute_face_normals(const MeshView<T>& mesh, std::span<Vec3<Out>> normals, std::span<Out> areas,
                                 int threads);

// The adjacency must be this mesh's (else std::invalid_argument naming `caller`).
inline void check_adjacency(std::size_t vertices, std::size_t corners, const VertexCorners& adjacency,
                            const char* caller) {
  if (adjacency.vertex_count() != vertices || adjacency.corners.size() != corners ||
      adjacency.faces.size() != corners || (!adjacency.closed_ring.empty() && adjacency.closed_ring.size() != vertices))
    throw std::invalid_argument(std::string(caller) + ": adjacency was built for another mesh");
  // A listed vertex is read at once: one beyond the mesh would read outside the offsets.
  for (const Index v : adjacency.long_span_vertices)
    if (v >= vertices) throw std::invalid_argument(std::string(caller) + ": adjacency was built for another mesh");
}

// The face pass of the quadric fit (which needs unit normals and areas of whole faces): fills `workspace`
// (the caller's, or `own`) with face normals (face_vectors) and areas (face_scalars), after
// check_adjacency. Returns the workspace used and the number of degenerate faces.
template <class T>
std::pair<NormalsWorkspace*, std::size_t> prepare_faces(const MeshView<T>& mesh, const VertexCorners& adjacency,
                                                        int threads, NormalsWorkspace* workspace, NormalsWorkspace& own,
                                                        const char* caller) {
  check_adjacency(mesh.vertex_count(), mesh.corner_count(), adjacency, caller);
  NormalsWorkspace& scratch = workspace ? *workspace : own;
  resize_huge(scratch.face_vectors, mesh.face_count());
  resize_huge(scratch.face_scalars, mesh.face_count());
  const std::size_t degenerate =
      compute_face_normals(mesh, std::span(scratch.face_vectors), std::span(scratch.face_scalars), threads);
  return {&scratch, degenerate};
}

}  // namespace normals::detail
