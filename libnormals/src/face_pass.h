// The face pass every vertex and corner method starts from: unit normals and areas of all faces, in double.
#pragma once

#include <span>

#include "normals/face_normals.h"

namespace normals::detail {

// Writes normals (and areas, unless empty) for every face; returns the number of degenerate faces.
// Checks the mesh structure first (std::invalid_argument).
template <class T, class Out>
std::size_t compute_face_normals(const MeshView<T>& mesh, std::span<Vec3<Out>> normals, std::span<Out> areas,
                                 int threads);

}  // namespace normals::detail
