// Consistent face orientation: inconsistently oriented neighbours make sharp, inward-pointing normals.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "normals/mesh.h"

namespace normals {

struct Orientation {
  std::vector<std::uint8_t> flipped;  // per face: 1 if reversing it makes its component consistent (and outward)
  std::size_t flipped_faces = 0;
  std::size_t components = 0;                 // connected through edges with exactly two face sides
  std::size_t closed_components = 0;          // every edge of the component has two sides: oriented outward
  std::size_t non_orientable_components = 0;  // a Moebius-like conflict; left partly inconsistent
};

// Chooses which faces to reverse so that faces sharing a manifold edge traverse it in opposite directions,
// within each connected component. A closed component is turned outward (positive signed volume); an open one
// keeps the orientation that reverses fewer faces. Non-manifold edges do not connect components.
Orientation orient_faces(const PolygonMesh& mesh);

// The mesh with the flagged faces reversed, keeping each face's first corner: (v0, v1, ..., vn-1) becomes
// (v0, vn-1, ..., v1), so corner k of a face swaps with corner (n - k) mod n (flipped_corner).
PolygonMesh with_faces_flipped(const PolygonMesh& mesh, const std::vector<std::uint8_t>& flipped);

// Where corner `local` (0-based within a face of `size` corners) goes when the face is reversed; an involution.
inline Index flipped_corner(Index local, Index size) {
  return local == 0 ? 0 : size - local;
}

// Reorders a per-corner array (laid out like face_indices) as with_faces_flipped reorders the corners; an
// empty array (an attribute the mesh does not have) stays empty.
template <class Value>
void flip_corner_values(std::span<const Index> face_offsets, const std::vector<std::uint8_t>& flipped,
                        std::vector<Value>& values) {
  if (values.empty()) return;
  for (std::size_t f = 0; f + 1 < face_offsets.size(); ++f) {
    if (!flipped[f]) continue;
    const Index first = face_offsets[f], size = face_offsets[f + 1] - first;
    for (Index k = 1; k < size - k; ++k) std::swap(values[first + k], values[first + size - k]);
  }
}

}  // namespace normals
