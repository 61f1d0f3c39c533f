// The face pass every vertex and corner method starts from: unit normals and areas of all faces, in double.
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include "normals/face_normals.h"
#include "normals/vertex_corners.h"
#include "normals/vertex_normals.h"

namespace normals::detail {

// Writes normals (and areas, unless empty) for every face; returns the number of degenerate faces.
// Checks the mesh structure first (std::invalid_argument).
template <class T, class Out>
std::size_t compute_face_normals(const MeshView<T>& mesh, std::span<Vec3<Out>> normals, std::span<Out> areas,
                                 int threads);

// What vertex and corner normals share before their gather: the adjacency must be this mesh's (else
// std::invalid_argument naming `caller`), and the face pass fills `workspace` (the caller's, or `own`).
// Returns the workspace used and the number of degenerate faces.
template <class T>
std::pair<NormalsWorkspace*, std::size_t> prepare_faces(const MeshView<T>& mesh, const VertexCorners& adjacency,
                                                        int threads, NormalsWorkspace* workspace, NormalsWorkspace& own,
                                                        const char* caller) {
  if (adjacency.vertex_count() != mesh.vertex_count() || adjacency.corners.size() != mesh.corner_count() ||
      adjacency.faces.size() != mesh.corner_count())
    throw std::invalid_argument(std::string(caller) + ": adjacency was built for another mesh");
  NormalsWorkspace& scratch = workspace ? *workspace : own;
  scratch.face_normals.resize(mesh.face_count());
  scratch.face_areas.resize(mesh.face_count());
  const std::size_t degenerate =
      compute_face_normals(mesh, std::span(scratch.face_normals), std::span(scratch.face_areas), threads);
  return {&scratch, degenerate};
}

}  // namespace normals::detail
