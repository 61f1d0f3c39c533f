// The vertices around a centre vertex, ring by ring, for the fits and the error estimates. Internal.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "geometry.h"
#include "normals/mesh.h"
#include "normals/vertex_corners.h"
#include "normals/weighting.h"
#include "parallel.h"
#include "stamped_set.h"

namespace normals::detail {

// Each vertex's one-ring (the other vertices of its faces, each once) as one list, for a mesh of triangles:
// vertex v's is vertices[offsets[v], offsets[v] + counts[v]). Widening a ring from these reads one short list per
// vertex, where walking the adjacency reads each entry's face, the face's offsets and its corners, one after
// another. Empty for a mesh with polygons (the rings walk the adjacency).
struct OneRings {
  std::vector<std::size_t> offsets;  // room for twice the vertex's corners (a closed ring: as many)
  std::vector<Index> counts;
  std::vector<Index> vertices;
};

// The vertex after `corner` in `face`, a triangle.
template <class T>
Index next_in_triangle(const MeshView<T>& mesh, Index face, Index corner) {
  const Index first = mesh.face_offsets[face];
  return mesh.face_indices[corner + 1 == first + 3 ? first : corner + 1];
}

// Rings widen through vertices of at most this many corners (and as many neighbours as that many triangles
// bring: NeighbourRings::is_hub): above any pole of a UV sphere or fan of an ordinary mesh, far below what
// makes a ring's cost quadratic in a hostile one.
constexpr Index hub_corners = 1024;

// Faces of this many corners or more are large: their normals are worth remembering (a triangle is cheaper to
// recompute than to look up), and a ring takes from one only the two neighbours along it of the vertex it
// reaches it by (a large polygon's far vertices are no sample of the surface near that vertex, and taking all
// k of them at each of its k vertices, and again at each neighbour as a ring widens, costs O(k^3): a cylinder
// with 2000-gon caps took 19 s for `jet`).
constexpr Index large_face_corners = 16;

// Reused across the vertices one worker visits: membership is a StampedSet of mesh vertices (constant time, where
// a search of the ring would be quadratic in its size), emptied by start() without clearing.
template <class T>
class NeighbourRings {
 public:
  // `one_rings`: one_rings(mesh, adjacency), or null (or empty) to walk the adjacency.
  NeighbourRings(const MeshView<T>& mesh, const VertexCorners& adjacency, const OneRings* one_rings = nullptr)
      : mesh_(mesh), adjacency_(adjacency), one_rings_(one_rings && !one_rings->counts.empty() ? one_rings : nullptr) {}

  // Empties the rings around `center` (which is never added).
  void start(Index center) {
    count_ = 0;
    present_.clear(mesh_.vertex_count());
    present_.insert(center);  // as if present: never added
  }

  // Adds the vertices of `face` not yet present, reached by its corner `corner`: all of them, or of a large
  // face only the corner's two neighbours along it.
  void add_face(Index face, Index corner) {
    const Index first = mesh_.face_offsets[face], last = mesh_.face_offsets[face + 1];
    if (last - first < large_face_corners) {
      for (Index c = first; c < last; ++c) add(mesh_.face_indices[c]);
      return;
    }
    add(mesh_.face_indices[corner + 1 == last ? first : corner + 1]);
    add(mesh_.face_indices[corner == first ? last - 1 : corner - 1]);
  }

  // Adds the vertices of every face around v (its one-ring) not yet present: its list where there are lists.
  // Around a closed ring of triangles those are the next vertices of its corners (each neighbour is the next of
  // one corner and the previous of another): a third of the vertices to test, the same set.
  void add_one_ring(Index v) {
    if (one_rings_) {
      const Index* ring = one_rings_->vertices.data() + one_rings_->offsets[v];
      for (Index j = 0, n = one_rings_->counts[v]; j < n; ++j) add(ring[j]);
      return;
    }
    const bool closed = !adjacency_.closed_ring.empty() && adjacency_.closed_ring[v];
    for (Index e = adjacency_.offsets[v]; e < adjacency_.offsets[v + 1]; ++e) {
      const Index face = adjacency_.faces[e];
      if (!closed || mesh_.face_offsets[face + 1] - mesh_.face_offsets[face] != 3) {
        add_face(face, adjacency_.corners[e]);
        continue;
      }
      add(next_in_triangle(mesh_, face, adjacency_.corners[e]));
    }
  }

  // The jet's neighbourhood of `center`, a whole vertex: its two-ring, and its three-ring where the two-ring has
  // fewer than the cubic's 12 points (a low valence, a boundary).
  void start_jet_rings(Index center) {
    start(center);
    add_one_ring(center);
    const std::size_t one_ring = count_;
    widen(0);
    if (count_ < 12) widen(one_ring);
  }

  // The error estimates' neighbourhood of `center` (normal_errors.h): its three-ring. Returns the sizes of its
  // one-ring and its two-ring, which are the first entries of vertices().
  std::array<std::size_t, 2> start_model_rings(Index center) {
    start(center);
    add_one_ring(center);
    const std::size_t one_ring = count_;
    widen(0);
    const std::size_t two_ring = count_;
    widen(one_ring);
    return {one_ring, two_ring};
  }

  // Adds the one-rings of the vertices from `outer` on (the outermost ring): one ring more, but not through a
  // hub (a vertex of more than hub_corners corners: the apex of a huge fan), whose whole ring would join the
  // ring of each of its neighbours, quadratic in its size (3000 faces around one vertex took seconds).
  void widen(std::size_t outer) {
    const std::size_t inner = count_;
    for (std::size_t k = outer; k < inner; ++k) {
      const Index w = vertices_[k];
      if (!is_hub(w)) add_one_ring(w);
    }
  }

  // Whether w is a hub: more than hub_corners corners, or as many neighbours as that many triangles would
  // bring (each face its other corners, a large face two: 200 pentadecagons around one vertex are a hub).
  bool is_hub(Index w) const {
    const Index begin = adjacency_.offsets[w], end = adjacency_.offsets[w + 1];
    if (end - begin > hub_corners) return true;
    if (std::size_t{end - begin} * (large_face_corners - 2) <= 2 * std::size_t{hub_corners}) return false;
    std::size_t neighbours = 0;  // with repeats, as add_one_ring meets them
    for (Index e = begin; e < end; ++e) {
      const Index face = adjacency_.faces[e];
      const Index size = mesh_.face_offsets[face + 1] - mesh_.face_offsets[face];
      neighbours += size < large_face_corners ? size - 1 : 2;
    }
    return neighbours > 2 * std::size_t{hub_corners};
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
    const bool fresh = present_.insert(w);
    vertices_[count_] = w;
    count_ += fresh;
  }

  const MeshView<T>& mesh_;
  const VertexCorners& adjacency_;
  const OneRings* one_rings_;
  std::vector<Index> vertices_;  // the rings' vertices in its first count_ entries
  std::size_t count_ = 0;
  StampedSet present_;  // the mesh vertices in vertices_ (and the center)
  std::vector<Vec3d> points_;
};

template <class T>
OneRings one_rings(const MeshView<T>& mesh, const VertexCorners& adjacency, int threads) {
  OneRings rings;
  const std::size_t vertices = mesh.vertex_count();
  if (vertices == 0) return rings;
  // Only for triangles, whose one-ring bounds below hold (an input may have faces of any size, two included).
  if (!all_triangles(mesh)) return rings;
  rings.offsets.resize(vertices + 1);
  rings.offsets[0] = 0;
  for (std::size_t v = 0; v < vertices; ++v) {
    const std::size_t corners = adjacency.offsets[v + 1] - adjacency.offsets[v];
    const bool closed = !adjacency.closed_ring.empty() && adjacency.closed_ring[v];
    rings.offsets[v + 1] = rings.offsets[v] + (closed ? corners : 2 * corners);
  }
  rings.counts.resize(vertices);
  rings.vertices.resize(rings.offsets[vertices]);
  parallel_for(vertices, threads, 1 << 13, [&](int, std::size_t begin, std::size_t end) {
    NeighbourRings<T> ring(mesh, adjacency);
    for (std::size_t v = begin; v < end; ++v) {
      const Index first = adjacency.offsets[v], last = adjacency.offsets[v + 1];
      if (!adjacency.closed_ring.empty() && adjacency.closed_ring[v]) {  // its corners' next vertices, all distinct
        Index* out = rings.vertices.data() + rings.offsets[v];
        for (Index e = first; e < last; ++e)
          out[e - first] = next_in_triangle(mesh, adjacency.faces[e], adjacency.corners[e]);
        rings.counts[v] = last - first;
        continue;
      }
      ring.start(static_cast<Index>(v));
      for (Index e = first; e < last; ++e) ring.add_face(adjacency.faces[e], adjacency.corners[e]);
      const std::span<const Index> found = ring.vertices();
      std::copy(found.begin(), found.end(), rings.vertices.begin() + rings.offsets[v]);
      rings.counts[v] = static_cast<Index>(found.size());
    }
  });
  return rings;
}

// The lists for a method that widens rings beyond the one-ring as a rule (the jet, and auto, whose choices and
// jets do); empty for the others, which widen only around a vertex of fewer than five neighbours.
template <class T>
OneRings one_rings_for(const MeshView<T>& mesh, const VertexCorners& adjacency, Weighting weighting, int threads) {
  if (weighting != Weighting::jet && weighting != Weighting::automatic) return {};
  return one_rings(mesh, adjacency, threads);
}

}  // namespace normals::detail
