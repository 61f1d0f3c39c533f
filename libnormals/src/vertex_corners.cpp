#include "normals/vertex_corners.h"

#include <algorithm>

#include "huge_pages.h"

namespace normals {
namespace {

// Above this many corners a vertex is left to the general analysis: the ring test is quadratic in them.
constexpr Index max_ring_corners = 32;

// Whether the corners of vertex v, with next[i] and prev[i] the vertices after and before corner i in its
// face, form one closed ring (VertexCorners::closed_ring).
bool is_closed_ring(Index v, std::span<const Index> next, std::span<const Index> prev) {
  const std::size_t k = next.size();
  if (k < 3 || k > max_ring_corners) return false;
  Index successor[max_ring_corners];
  for (std::size_t a = 0; a < k; ++a) {
    if (next[a] == v || prev[a] == v || next[a] == prev[a]) return false;
    std::size_t found = k;
    for (std::size_t b = 0; b < k; ++b) {
      if (b != a && (next[b] == next[a] || prev[b] == prev[a])) return false;
      if (prev[b] == next[a]) found = b;
    }
    if (found == k) return false;  // a boundary edge
    successor[a] = static_cast<Index>(found);
  }
  std::size_t ring = 1;
  for (Index a = successor[0]; a != 0 && ring <= k; a = successor[a]) ++ring;
  return ring == k;
}

}  // namespace

VertexCorners build_vertex_corners(std::size_t vertex_count, std::span<const Index> face_offsets,
                                   std::span<const Index> face_indices) {
  check_structure(vertex_count, face_offsets, face_indices, "build_vertex_corners");

  VertexCorners adjacency;
  detail::reserve_huge(adjacency.offsets, vertex_count + 1);
  adjacency.offsets.assign(vertex_count + 1, 0);
  for (const Index v : face_indices) ++adjacency.offsets[v + 1];
  for (std::size_t v = 0; v < vertex_count; ++v) adjacency.offsets[v + 1] += adjacency.offsets[v];

  detail::resize_huge(adjacency.corners, face_indices.size());
  detail::resize_huge(adjacency.faces, face_indices.size());
  // Each entry's neighbours in its face, read here where the faces are walked in order (the ring test per
  // vertex would otherwise read them scattered over the face array).
  std::vector<Index> next, prev;
  detail::resize_huge(next, face_indices.size());
  detail::resize_huge(prev, face_indices.size());
  std::vector<Index> cursor(adjacency.offsets.begin(), adjacency.offsets.end() - 1);
  const std::size_t faces = face_offsets.size() - 1;
  // Corners are visited in ascending order, so each vertex's entries come out ascending (a counting sort).
  for (std::size_t f = 0; f < faces; ++f) {
    const Index first = face_offsets[f];
    const Index last = face_offsets[f + 1] - 1;
    for (Index c = first; c <= last; ++c) {
      const Index slot = cursor[face_indices[c]]++;
      adjacency.corners[slot] = c;
      adjacency.faces[slot] = static_cast<Index>(f);
      next[slot] = face_indices[c == last ? first : c + 1];
      prev[slot] = face_indices[c == first ? last : c - 1];
    }
  }
  detail::resize_huge(adjacency.closed_ring, vertex_count);
  for (std::size_t v = 0; v < vertex_count; ++v) {
    const Index begin = adjacency.offsets[v];
    const std::size_t k = adjacency.offsets[v + 1] - begin;
    adjacency.closed_ring[v] =
        is_closed_ring(static_cast<Index>(v), std::span(next).subspan(begin, k), std::span(prev).subspan(begin, k));
  }
  return adjacency;
}

}  // namespace normals
