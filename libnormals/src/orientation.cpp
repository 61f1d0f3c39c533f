#include "normals/orientation.h"

#include <algorithm>
#include <queue>
#include <stdexcept>

namespace normals {
namespace {

// One face side of an undirected edge: the face, and whether it runs from the lower to the higher vertex.
struct Side {
  std::uint64_t edge;
  Index face;
  bool low_to_high;
};

}  // namespace

Orientation orient_faces(const PolygonMesh& mesh) {
  check_structure(view(mesh), "orient_faces");
  const std::size_t faces = mesh.face_count();
  std::vector<Side> sides;
  sides.reserve(mesh.corner_count());
  for (std::size_t f = 0; f < faces; ++f) {
    const Index first = mesh.face_offsets[f], size = mesh.face_offsets[f + 1] - first;
    for (Index i = 0; i < size; ++i) {
      const Index a = mesh.face_indices[first + i], b = mesh.face_indices[first + (i + 1 == size ? 0 : i + 1)];
      if (a == b) continue;
      sides.push_back({edge_key(a, b), static_cast<Index>(f), a < b});
    }
  }
  std::sort(sides.begin(), sides.end(),
            [](const Side& x, const Side& y) { return x.edge != y.edge ? x.edge < y.edge : x.face < y.face; });

  // Face -> its manifold neighbours (with whether they run the shared edge the same way), and open edges.
  struct Link {
    Index face;
    bool same_direction;
  };
  std::vector<std::vector<Link>> links(faces);
  std::vector<std::uint8_t> touches_open_edge(faces, 0);
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i;
    while (j < sides.size() && sides[j].edge == sides[i].edge) ++j;
    if (j - i == 2) {
      const bool same = sides[i].low_to_high == sides[i + 1].low_to_high;
      links[sides[i].face].push_back({sides[i + 1].face, same});
      links[sides[i + 1].face].push_back({sides[i].face, same});
    } else {
      for (std::size_t k = i; k < j; ++k) touches_open_edge[sides[k].face] = 1;
    }
    i = j;
  }

  Orientation result;
  result.flipped.assign(faces, 0);
  std::vector<std::uint8_t> visited(faces, 0);
  std::vector<Index> component;
  for (std::size_t seed = 0; seed < faces; ++seed) {
    if (visited[seed]) continue;
    ++result.components;
    component.clear();
    bool conflict = false, closed = true;
    std::queue<Index> queue;
    queue.push(static_cast<Index>(seed));
    visited[seed] = 1;
    while (!queue.empty()) {
      const Index f = queue.front();
      queue.pop();
      component.push_back(f);
      closed = closed && !touches_open_edge[f];
      for (const Link& link : links[f]) {
        // Neighbours must run the shared edge in opposite directions once both flips are applied.
        const std::uint8_t wanted = result.flipped[f] ^ static_cast<std::uint8_t>(link.same_direction);
        if (!visited[link.face]) {
          visited[link.face] = 1;
          result.flipped[link.face] = wanted;
          queue.push(link.face);
        } else if (result.flipped[link.face] != wanted) {
          conflict = true;
        }
      }
    }
    result.non_orientable_components += conflict;
    bool invert;
    if (closed && !conflict) {
      ++result.closed_components;
      // Signed volume of the oriented component, about its first vertex for precision far from the origin.
      const Vec3d origin = mesh.positions[mesh.face_indices[mesh.face_offsets[component.front()]]];
      double volume = 0;
      for (const Index f : component) {
        const Index first = mesh.face_offsets[f], size = mesh.face_offsets[f + 1] - first;
        const Vec3d p0 = mesh.positions[mesh.face_indices[first]] - origin;
        for (Index i = 1; i + 1 < size; ++i) {
          const Vec3d a = mesh.positions[mesh.face_indices[first + i]] - origin;
          const Vec3d b = mesh.positions[mesh.face_indices[first + i + 1]] - origin;
          volume += (result.flipped[f] ? -1.0 : 1.0) * dot(p0, cross(a, b));
        }
      }
      invert = volume < 0;
    } else {
      const auto flips = static_cast<std::size_t>(
          std::count_if(component.begin(), component.end(), [&](Index f) { return result.flipped[f] != 0; }));
      invert = 2 * flips > component.size();
    }
    if (invert)
      for (const Index f : component) result.flipped[f] ^= 1;
  }
  result.flipped_faces = static_cast<std::size_t>(std::count(result.flipped.begin(), result.flipped.end(), 1));
  return result;
}

PolygonMesh with_faces_flipped(const PolygonMesh& mesh, const std::vector<std::uint8_t>& flipped) {
  if (flipped.size() != mesh.face_count())
    throw std::invalid_argument("with_faces_flipped: one flag per face expected");
  PolygonMesh result = mesh;
  flip_corner_values(result.face_offsets, flipped, result.face_indices);
  return result;
}

}  // namespace normals
