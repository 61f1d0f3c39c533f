// Face normals and areas.
//
// Triangles: the cross product of the two edges at the corner opposite the longest edge (the two shortest
// edges, which gives the smallest rounding error), computed on edges rescaled by a power of two so that
// coordinates near 1e150 or 1e-150 neither overflow nor underflow.
// Polygons (planar, non-planar, concave, with any number of corners): Newell's vector, the sum of the fan
// cross products (p_i - p_0) x (p_{i+1} - p_0), which is the polygon's area vector for planar polygons and
// the area vector of its projection onto the best-fit plane for non-planar ones; its direction never flips on
// concave corners, unlike a normal taken from three points.
//
// Degeneracy policy: a face whose normal vector is below its own rounding-error bound (collinear or
// coincident points, fewer than 3 corners, non-finite positions) is degenerate: its normal is the zero vector
// and its area 0, so it contributes nothing to any vertex normal.
#pragma once

#include <span>

#include "normals/mesh.h"

namespace normals {

struct FaceNormalsOptions {
  int threads = 0;  // worker threads; 0 = all hardware threads. Results are bit-identical for any count.
};

// Writes face_count() unit normals (zero for degenerate faces) and, if areas is not empty, face_count() areas
// (in squared position units). Computation is in double whatever T is. Returns the number of degenerate faces.
// Preconditions: check_structure(mesh); normals.size() == face_count(); areas empty or of that size.
template <class T>
std::size_t per_face_normals(const MeshView<T>& mesh, std::span<Vec3<T>> normals, std::span<T> areas = {},
                             const FaceNormalsOptions& options = {});

// The unit normal and area of one face given its corner positions in order; the building block of
// per_face_normals, exposed for callers that walk their own structures.
struct FaceNormal {
  Vec3d normal;     // unit, or zero when degenerate
  double area = 0;  // 0 when degenerate
};
template <class T>
FaceNormal face_normal(std::span<const Vec3<T>> positions, std::span<const Index> corners);

}  // namespace normals
