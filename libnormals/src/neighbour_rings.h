// The vertices around a centre vertex, ring by ring, for the fits and the error estimates. Internal.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "geometry.h"
#include "normals/mesh.h"
#include "normals/vertex_corners.h"

namespace normals::detail {

// Reused across the vertices one worker visits: membership is a stamp per mesh vertex (constant time, where a
// search of the ring would be quadratic in its size), renewed by start() without clearing.
template <class T>
class NeighbourRings {
 public:
  NeighbourRings(const MeshView<T>& mesh, const VertexCorners& adjacency) : mesh_(mesh), adjacency_(adjacency) {}

  // Empties the rings around `center` (which is never added).
  void start(Index center) {
    count_ = 0;
    if (stamp_of_.empty() || ++stamp_ == 0) {
      stamp_of_.assign(mesh_.vertex_count(), 0);
      stamp_ = 1;
    }
    stamp_of_[center] = stamp_;  // as if present: never added
  }

  // Adds the face's vertices not yet present.
  void add_face(Index face) {
    for (Index c = mesh_.face_offsets[face]; c < mesh_.face_offsets[face + 1]; ++c) add(mesh_.face_indices[c]);
  }

  // Adds the vertices of every face around the vertices from `outer` on (the outermost ring): one ring more.
  // Around a closed ring of triangles those are the next vertices of its corners (each neighbour is the next
  // of one corner and the previous of another): a third of the vertices to test, the same set.
  void widen(std::size_t outer) {
    const std::size_t inner = count_;
    for (std::size_t k = outer; k < inner; ++k) {
      const Index w = vertices_[k];
      const bool closed = !adjacency_.closed_ring.empty() && adjacency_.closed_ring[w];
      for (Index e = adjacency_.offsets[w]; e < adjacency_.offsets[w + 1]; ++e) {
        const Index face = adjacency_.faces[e];
        const Index first = mesh_.face_offsets[face], end = mesh_.face_offsets[face + 1];
        if (!closed || end - first != 3) {
          add_face(face);
          continue;
        }
        const Index corner = adjacency_.corners[e];
        add(mesh_.face_indices[corner + 1 == end ? first : corner + 1]);
      }
    }
  }

  std::size_t size() const { return count_; }
  std::span<const Index> vertices() const { return std::span(vertices_).first(count_); }

  // The positions of the first `count` vertices, in scratch that the fits reorder and overwrite.
  std::span<Vec3d> points(std::size_t count) {
    if (points_.size() < count) points_.resize(count);
    for (std::size_t k = 0; k < count; ++k) points_[k] = to_double(mesh_.positions[vertices_[k]]);
    return std::span(points_).first(count);
  }

 private:
  // Adds w if not yet present. Branch-free: w is written at the end and counted only if new (which vertices
  // of a neighbour's faces are new is as unpredictable as the mesh; the branch on it was most of the rings'
  // time).
  void add(Index w) {
    if (count_ == vertices_.size()) vertices_.resize(2 * count_ + 64);
    const bool fresh = stamp_of_[w] != stamp_;
    stamp_of_[w] = stamp_;
    vertices_[count_] = w;
    count_ += fresh;
  }

  const MeshView<T>& mesh_;
  const VertexCorners& adjacency_;
  std::vector<Index> vertices_;  // the rings' vertices in its first count_ entries
  std::size_t count_ = 0;
  std::vector<std::uint32_t> stamp_of_;  // per mesh vertex: stamp_ while it is in vertices_
  std::uint32_t stamp_ = 0;
  std::vector<Vec3d> points_;
};

}  // namespace normals::detail
