#include "normals/vertex_corners.h"

#include <algorithm>
#include <utility>

#include "huge_pages.h"
#include "parallel.h"
#include "vertex_entries.h"

namespace normals {
namespace {

// Above this many corners a vertex is left to the general analysis: the ring test is quadratic in them.
constexpr Index max_ring_corners = 32;

// The vertices after and before an entry's corner in its face.
struct Neighbours {
  Index next, prev;
};

// Whether the corners of vertex v, with ring[i] the vertices after and before corner i in its face, form one
// closed ring (VertexCorners::closed_ring). Walked from corner 0 to the corner whose previous
// vertex is the current one's next: one cycle through all k corners. That alone makes the next vertices
// distinct (two equal ones would lead to one corner twice) and so the previous ones too (they are the next
// ones, permuted): the definition's other conditions, in about k^2 / 2 comparisons instead of 3 k^2.
bool is_closed_ring(Index v, std::span<const Neighbours> ring) {
  const std::size_t k = ring.size();
  if (k < 3 || k > max_ring_corners) return false;
  for (const Neighbours& n : ring)
    if (n.next == v || n.prev == v || n.next == n.prev) return false;
  std::uint32_t visited = 1;  // a bit per corner (k <= 32)
  std::size_t a = 0;
  for (std::size_t step = 1; step < k; ++step) {
    std::size_t b = 0;
    while (b < k && ring[b].prev != ring[a].next) ++b;
    if (b == k || (visited >> b & 1)) return false;  // a boundary edge, or a cycle short of all corners
    visited |= std::uint32_t{1} << b;
    a = b;
  }
  return ring[0].prev == ring[a].next;  // and back to corner 0
}

// The faces [share(w), share(w + 1)) are worker w's: its entries of a vertex follow those of the workers
// before, so each vertex's entries come out ascending (a counting sort), as on one thread.
struct FaceShares {
  std::size_t faces;
  int workers;
  std::size_t operator()(int w) const {
    return faces * static_cast<std::size_t>(w) / static_cast<std::size_t>(workers);
  }
};

// Fills the offsets and returns each worker's first slot per vertex.
std::vector<std::vector<Index>> count_entries(std::span<const Index> face_offsets, std::span<const Index> face_indices,
                                              const FaceShares& share, std::span<Index> offsets) {
  const std::size_t vertex_count = offsets.size() - 1;
  std::vector<std::vector<Index>> cursors(static_cast<std::size_t>(share.workers));
  detail::parallel_for(cursors.size(), share.workers, 1, [&](int w, std::size_t, std::size_t) {
    std::vector<Index>& count = cursors[static_cast<std::size_t>(w)];
    detail::reserve_huge(count, vertex_count);
    count.assign(vertex_count, 0);
    const Index end = face_offsets[share(w + 1)];
    for (Index c = face_offsets[share(w)]; c < end; ++c) ++count[face_indices[c]];
  });
  offsets[0] = 0;
  for (std::size_t v = 0; v < vertex_count; ++v) {
    Index at = offsets[v];
    for (std::vector<Index>& cursor : cursors) at += std::exchange(cursor[v], at);  // count -> first slot
    offsets[v + 1] = at;
  }
  return cursors;
}

// Each entry's corner and face, and its neighbours in the face, read here where the faces are walked in order
// (the ring test per vertex would otherwise read them scattered over the face array); the two neighbours side
// by side, so that an entry's slot touches one cache line for them, not two.
void fill_entries(std::span<const Index> face_offsets, std::span<const Index> face_indices, const FaceShares& share,
                  std::vector<std::vector<Index>>& cursors, VertexCorners& adjacency, std::span<Neighbours> ring) {
  detail::parallel_for(cursors.size(), share.workers, 1, [&](int w, std::size_t, std::size_t) {
    // Plain pointers, so that the stores are not taken to change the vectors they come from.
    Index* cursor = cursors[static_cast<std::size_t>(w)].data();
    Index* corners = adjacency.corners.data();
    Index* faces = adjacency.faces.data();
    Neighbours* neighbours = ring.data();
    const std::size_t end = share(w + 1);
    for (std::size_t f = share(w); f < end; ++f) {
      const Index first = face_offsets[f];
      const Index last = face_offsets[f + 1] - 1;
      for (Index c = first; c <= last; ++c) {
        const Index slot = cursor[face_indices[c]]++;
        corners[slot] = c;
        faces[slot] = static_cast<Index>(f);
        neighbours[slot] = {face_indices[c == last ? first : c + 1], face_indices[c == first ? last : c - 1]};
      }
    }
  });
}

void mark_closed_rings(std::span<const Neighbours> ring, int workers, VertexCorners& adjacency) {
  const std::size_t vertex_count = adjacency.vertex_count();
  detail::resize_huge(adjacency.closed_ring, vertex_count);
  const Index* offsets = adjacency.offsets.data();
  std::uint8_t* closed_ring = adjacency.closed_ring.data();  // a plain pointer: a uint8_t store may alias anything
  detail::parallel_for(vertex_count, workers, detail::light_items_per_worker,
                       [&](int, std::size_t begin_vertex, std::size_t end_vertex) {
                         for (std::size_t v = begin_vertex; v < end_vertex; ++v) {
                           const Index begin = offsets[v];
                           const std::size_t k = offsets[v + 1] - begin;
                           closed_ring[v] = is_closed_ring(static_cast<Index>(v), ring.subspan(begin, k));
                         }
                       });
}

// VertexCorners::long_span: the width of the window below each border of a split's shares in which the scatter
// looks for the vertices across it; a vertex whose faces lie farther apart is listed. On the 2.6M-vertex
// icosphere (faces in spatial order) 28102 vertices are, against 56082 at 2^14 and 11326 at 2^18.
constexpr Index long_span_faces = Index{1} << 16;

// The long-span vertices, ascending, on `workers` (each lists a range of the vertices; the lists are joined in
// order); none, and long_span left 0, where more than one vertex in 16 is one (faces in no spatial order, where
// the split does not pay and the list would cost memory for nothing).
void list_long_span_vertices(int workers, VertexCorners& adjacency) {
  const std::size_t vertex_count = adjacency.vertex_count();
  std::vector<std::vector<Index>> found(static_cast<std::size_t>(workers));
  detail::parallel_for(vertex_count, workers, detail::light_items_per_worker,
                       [&](int w, std::size_t begin_vertex, std::size_t end_vertex) {
                         std::vector<Index>& mine = found[static_cast<std::size_t>(w)];
                         for (std::size_t v = begin_vertex; v < end_vertex; ++v) {
                           const Index begin = adjacency.offsets[v], end = adjacency.offsets[v + 1];
                           if (end - begin > 1 && adjacency.faces[end - 1] - adjacency.faces[begin] > long_span_faces)
                             mine.push_back(static_cast<Index>(v));
                         }
                       });
  std::size_t total = 0;
  for (const std::vector<Index>& part : found) total += part.size();
  if (total > vertex_count / 16) return;
  adjacency.long_span = long_span_faces;
  adjacency.long_span_vertices.resize(total);
  Index* out = adjacency.long_span_vertices.data();
  for (const std::vector<Index>& part : found) out = std::copy(part.begin(), part.end(), out);
}

// The adjacency, with its closed rings marked and its long-span vertices listed when `closed_rings` (else
// closed_ring stays empty and long_span 0).
VertexCorners build(std::size_t vertex_count, std::span<const Index> face_offsets, std::span<const Index> face_indices,
                    int threads, bool closed_rings) {
  check_structure(vertex_count, face_offsets, face_indices, "build_vertex_corners", threads);
  const FaceShares share{face_offsets.size() - 1,
                         detail::resolve_thread_count(threads, face_indices.size(), detail::light_items_per_worker)};
  VertexCorners adjacency;
  detail::resize_huge(adjacency.offsets, vertex_count + 1);
  std::vector<std::vector<Index>> cursors = count_entries(face_offsets, face_indices, share, adjacency.offsets);
  detail::resize_huge(adjacency.corners, face_indices.size());
  detail::resize_huge(adjacency.faces, face_indices.size());
  UninitializedVector<Neighbours> ring;
  detail::resize_huge(ring, face_indices.size());
  fill_entries(face_offsets, face_indices, share, cursors, adjacency, ring);
  cursors = {};
  if (closed_rings) mark_closed_rings(ring, share.workers, adjacency);
  if (closed_rings) list_long_span_vertices(share.workers, adjacency);
  return adjacency;
}

}  // namespace

VertexCorners build_vertex_corners(std::size_t vertex_count, std::span<const Index> face_offsets,
                                   std::span<const Index> face_indices, int threads) {
  return build(vertex_count, face_offsets, face_indices, threads, true);
}

namespace detail {

VertexCorners build_vertex_entries(std::size_t vertex_count, std::span<const Index> face_offsets,
                                   std::span<const Index> face_indices) {
  return build(vertex_count, face_offsets, face_indices, 1, false);
}

}  // namespace detail

}  // namespace normals
