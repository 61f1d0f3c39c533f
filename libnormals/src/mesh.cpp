#include "normals/mesh.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "parallel.h"

namespace normals {

Index PolygonMesh::add_face(std::span<const Index> vertices) {
  if (face_offsets.empty()) face_offsets.push_back(0);
  if (face_indices.size() + vertices.size() > std::numeric_limits<Index>::max())
    throw std::length_error("PolygonMesh::add_face: more than 2^32-1 corners");
  face_indices.insert(face_indices.end(), vertices.begin(), vertices.end());
  face_offsets.push_back(static_cast<Index>(face_indices.size()));
  return static_cast<Index>(face_offsets.size() - 2);
}

bool repeats_a_vertex(std::span<const Index> face) {
  // Pairwise for the usual small faces; a sorted copy beyond.
  if (face.size() <= 8) {
    for (std::size_t i = 1; i < face.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (face[i] == face[j]) return true;
    return false;
  }
  std::vector<Index> sorted(face.begin(), face.end());
  std::sort(sorted.begin(), sorted.end());
  return std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
}

BoundingBox bounding_box(std::span<const Vec3d> positions) {
  BoundingBox box;
  for (const Vec3d& p : positions)
    if (is_finite(p)) box.add(p);
  return box;
}

bool float_holds(const BoundingBox& box) {
  if (box.empty()) return true;
  const double reach = std::max(max_abs_component(box.low), max_abs_component(box.high));
  const double extent = max_abs_component(box.high - box.low);
  constexpr double smallest = std::numeric_limits<float>::min() / std::numeric_limits<float>::epsilon();
  return reach <= std::numeric_limits<float>::max() && (extent == 0 || extent >= smallest);
}

namespace {

// Whether faces [begin, end) have offsets that never decrease and stay within the corner count, and every
// index below vertex_count: the verdict, in loops that vectorize (find_structural_error's walk then names the
// first offender).
bool faces_hold(std::size_t vertex_count, std::span<const Index> face_offsets, std::span<const Index> face_indices,
                std::size_t begin, std::size_t end) {
  bool ascending = true;
  for (std::size_t f = begin; f < end; ++f) ascending &= face_offsets[f] <= face_offsets[f + 1];
  if (!ascending || face_offsets[end] > face_indices.size()) return false;
  const Index* corner = face_indices.data() + face_offsets[begin];
  const std::size_t corners = face_offsets[end] - face_offsets[begin];
  Index largest = 0;
  for (std::size_t c = 0; c < corners; ++c) largest = corner[c] > largest ? corner[c] : largest;
  return corners == 0 || largest < vertex_count;
}

bool ends_hold(std::size_t vertex_count, std::span<const Index> face_offsets, std::span<const Index> face_indices) {
  return !face_offsets.empty() && face_offsets.front() == 0 && face_offsets.back() == face_indices.size() &&
         vertex_count <= std::numeric_limits<Index>::max();
}

}  // namespace

std::string find_structural_error(std::size_t vertex_count, std::span<const Index> face_offsets,
                                  std::span<const Index> face_indices) {
  using std::to_string;
  if (face_offsets.empty()) return "face_offsets is empty (it needs F+1 entries, starting at 0)";
  if (face_offsets.front() != 0) return "face_offsets[0] is " + to_string(face_offsets.front()) + ", not 0";
  if (face_offsets.back() != face_indices.size())
    return "face_offsets ends at " + to_string(face_offsets.back()) + " but there are " +
           to_string(face_indices.size()) + " corners";
  if (vertex_count > std::numeric_limits<Index>::max()) return "more than 2^32-1 vertices";
  const std::size_t faces = face_offsets.size() - 1;
  if (faces_hold(vertex_count, face_offsets, face_indices, 0, faces)) return {};
  for (std::size_t f = 0; f < faces; ++f) {
    const Index begin = face_offsets[f];
    const Index end = face_offsets[f + 1];
    if (end < begin)
      return "face " + to_string(f) + ": offsets decrease (" + to_string(begin) + " > " + to_string(end) + ")";
    if (end > face_indices.size())  // ascending so far, but past the corners (the last offset comes down later)
      return "face " + to_string(f) + ": offset " + to_string(end) + " beyond the corner count " +
             to_string(face_indices.size());
    for (Index c = begin; c < end; ++c) {
      if (face_indices[c] >= vertex_count)
        return "face " + to_string(f) + ", corner " + to_string(c - begin) + ": vertex index " +
               to_string(face_indices[c]) + " >= vertex count " + to_string(vertex_count);
    }
  }
  return {};
}

void check_structure(std::size_t vertex_count, std::span<const Index> face_offsets, std::span<const Index> face_indices,
                     const char* context, int threads) {
  if (ends_hold(vertex_count, face_offsets, face_indices)) {
    bool holds[detail::max_workers];
    std::fill(std::begin(holds), std::end(holds), true);
    // About a nanosecond a face: a worker takes a quarter of a million or more.
    detail::parallel_for(face_offsets.size() - 1, threads, std::size_t{1} << 18,
                         [&](int worker, std::size_t begin, std::size_t end) {
                           holds[worker] = faces_hold(vertex_count, face_offsets, face_indices, begin, end);
                         });
    if (std::all_of(std::begin(holds), std::end(holds), [](bool h) { return h; })) return;
  }
  if (std::string error = find_structural_error(vertex_count, face_offsets, face_indices); !error.empty())
    throw std::invalid_argument(std::string(context) + ": " + error);
}

}  // namespace normals
