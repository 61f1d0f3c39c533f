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
    center_ = center;
    vertices_.clear();
    if (stamp_of_.empty() || ++stamp_ == 0) {
      stamp_of_.assign(mesh_.vertex_count(), 0);
      stamp_ = 1;
    }
  }

  // Adds the face's vertices not yet present.
  void add_face(Index face) {
    for (Index c = mesh_.face_offsets[face]; c < mesh_.face_offsets[face + 1]; ++c) {
      const Index w = mesh_.face_indices[c];
      if (w != center_ && stamp_of_[w] != stamp_) {
        stamp_of_[w] = stamp_;
        vertices_.push_back(w);
      }
    }
  }

  // Adds the vertices of every face around the vertices from `outer` on (the outermost ring): one ring more.
  void widen(std::size_t outer) {
    const std::size_t inner = vertices_.size();
    for (std::size_t k = outer; k < inner; ++k) {
      const Index w = vertices_[k];
      for (Index e = adjacency_.offsets[w]; e < adjacency_.offsets[w + 1]; ++e) add_face(adjacency_.faces[e]);
    }
  }

  std::size_t size() const { return vertices_.size(); }
  std::span<const Index> vertices() const { return vertices_; }

  // The positions of the first `count` vertices, in scratch that the fits reorder and overwrite.
  std::span<Vec3d> points(std::size_t count) {
    points_.clear();
    for (std::size_t k = 0; k < count; ++k) points_.push_back(to_double(mesh_.positions[vertices_[k]]));
    return points_;
  }

 private:
  const MeshView<T>& mesh_;
  const VertexCorners& adjacency_;
  Index center_ = 0;
  std::vector<Index> vertices_;
  std::vector<std::uint32_t> stamp_of_;  // per mesh vertex: stamp_ while it is in vertices_
  std::uint32_t stamp_ = 0;
  std::vector<Vec3d> points_;
};

}  // namespace normals::detail
