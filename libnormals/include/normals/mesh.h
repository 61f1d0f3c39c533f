// The indexed polygon mesh: plain arrays, polygons of any size mixed freely.
//
// Layout (compressed rows, as in CSR): face f has the corners c in [face_offsets[f], face_offsets[f+1]),
// corner c refers to vertex face_indices[c]. face_offsets has F+1 entries and starts at 0.
// Nothing is required of the topology: non-manifold edges and vertices, isolated vertices, duplicate faces,
// faces repeating a vertex and faces of fewer than 3 corners are all representable (the normal functions
// give the last a zero normal, see face_normals.h).
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "normals/vec3.h"

namespace normals {

using Index = std::uint32_t;

// An axis-aligned box; empty (low above high) until a point is added.
struct BoundingBox {
  Vec3d low{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
            std::numeric_limits<double>::infinity()};
  Vec3d high = -low;

  void add(Vec3d p) {
    for (int i = 0; i < 3; ++i) {
      low[i] = p[i] < low[i] ? p[i] : low[i];
      high[i] = p[i] > high[i] ? p[i] : high[i];
    }
  }
  bool empty() const { return !(low.x <= high.x); }
};

// The box of the finite positions (empty when there is none).
BoundingBox bounding_box(std::span<const Vec3d> positions);

// Whether float coordinates hold a mesh in this box to float's precision: none past float's largest, and an
// extent of at least float's smallest normal over its epsilon (about 1e-31), below which the coordinates fall
// among the subnormals and lose precision, down to zero (a triangle 1e-46 across becomes a point). True for an
// empty box or a single point.
bool float_holds(const BoundingBox& box);

// Owning mesh, double positions.
struct PolygonMesh {
  std::vector<Vec3d> positions;
  std::vector<Index> face_offsets{0};  // F+1 entries, face_offsets[0] == 0
  std::vector<Index> face_indices;     // one vertex index per corner

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t face_count() const { return face_offsets.empty() ? 0 : face_offsets.size() - 1; }
  std::size_t corner_count() const { return face_indices.size(); }

  // Appends a face; returns its index.
  Index add_face(std::span<const Index> vertices);
  Index add_face(std::initializer_list<Index> vertices) {
    return add_face(std::span(vertices.begin(), vertices.size()));
  }
};

// Non-owning view of a mesh with positions of type T (float or double): what every normal function takes,
// so callers with their own arrays (or float positions) need no copy.
template <class T>
struct MeshView {
  std::span<const Vec3<T>> positions;
  std::span<const Index> face_offsets;  // F+1 entries
  std::span<const Index> face_indices;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t face_count() const { return face_offsets.empty() ? 0 : face_offsets.size() - 1; }
  std::size_t corner_count() const { return face_indices.size(); }
};

inline MeshView<double> view(const PolygonMesh& mesh) {
  return {mesh.positions, mesh.face_offsets, mesh.face_indices};
}

// An undirected edge {a, b} as one 64-bit key, (min << 32) | max: equal for both directions, and ordered as
// the (min, max) pairs are.
inline std::uint64_t edge_key(Index a, Index b) {
  return a < b ? (std::uint64_t{a} << 32) | b : (std::uint64_t{b} << 32) | a;
}

// Whether a face lists some vertex twice (readers warn about it; the normal functions accept it).
bool repeats_a_vertex(std::span<const Index> face);

// Checks the structural preconditions every function relies on: offsets start at 0, never decrease and end at
// the corner count, every index is below the vertex count. Returns an empty string when they hold, otherwise
// what is wrong and where ("face 12, corner 2: vertex index 80 >= vertex count 64"). Geometry is not checked:
// non-finite positions are the caller's to reject (the readers do); the normal functions treat them as
// degenerate.
std::string find_structural_error(std::size_t vertex_count, std::span<const Index> face_offsets,
                                  std::span<const Index> face_indices);

// Throws std::invalid_argument("<context>: <error>") when find_structural_error finds something. The verdict
// is reached by up to `threads` workers (0: all; every normal function checks on entry, and one thread reads
// a 2.6M-vertex mesh's offsets and indices in about 3 ms).
void check_structure(std::size_t vertex_count, std::span<const Index> face_offsets, std::span<const Index> face_indices,
                     const char* context, int threads = 1);

template <class T>
void check_structure(const MeshView<T>& mesh, const char* context = "mesh", int threads = 1) {
  check_structure(mesh.vertex_count(), mesh.face_offsets, mesh.face_indices, context, threads);
}

}  // namespace normals
