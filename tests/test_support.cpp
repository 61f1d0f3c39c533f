#include "test_support.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <random>

namespace normals::testing {

PolygonMesh make_icosphere(int levels, double radius, Vec3d center) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3d> unit = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                             {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3d& p : unit) p = normalized_or_zero(p);
  std::vector<std::array<Index, 3>> faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                             {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                             {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                             {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<Index, Index>, Index> midpoints;
    auto midpoint = [&](Index a, Index b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = midpoints.try_emplace(key, static_cast<Index>(unit.size()));
      if (inserted) unit.push_back(normalized_or_zero(unit[a] + unit[b]));
      return it->second;
    };
    std::vector<std::array<Index, 3>> finer;
    for (const auto& [a, b, c] : faces) {
      const Index ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      finer.push_back({a, ab, ca});
      finer.push_back({b, bc, ab});
      finer.push_back({c, ca, bc});
      finer.push_back({ab, bc, ca});
    }
    faces = std::move(finer);
  }
  PolygonMesh mesh;
  for (const Vec3d& p : unit) mesh.positions.push_back(center + radius * p);
  for (const auto& f : faces) mesh.add_face({f[0], f[1], f[2]});
  return mesh;
}

PolygonMesh make_uv_sphere(int rings, int segments, bool triangulate, double radius, Vec3d center) {
  PolygonMesh mesh;
  mesh.positions.push_back(center + Vec3d{0, 0, radius});
  for (int i = 1; i < rings; ++i) {
    const double theta = std::numbers::pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * std::numbers::pi * j / segments;
      mesh.positions.push_back(
          center + radius * Vec3d{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
    }
  }
  mesh.positions.push_back(center + Vec3d{0, 0, -radius});
  const auto ring_vertex = [&](int ring, int j) {
    return static_cast<Index>(1 + (ring - 1) * segments + (j % segments));
  };
  const Index south = static_cast<Index>(mesh.positions.size() - 1);
  for (int j = 0; j < segments; ++j) mesh.add_face({0, ring_vertex(1, j), ring_vertex(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      const Index a = ring_vertex(i, j), b = ring_vertex(i + 1, j), c = ring_vertex(i + 1, j + 1),
                  d = ring_vertex(i, j + 1);
      if (triangulate) {
        mesh.add_face({a, b, c});
        mesh.add_face({a, c, d});
      } else {
        mesh.add_face({a, b, c, d});
      }
    }
  }
  for (int j = 0; j < segments; ++j) mesh.add_face({south, ring_vertex(rings - 1, j + 1), ring_vertex(rings - 1, j)});
  return mesh;
}

PolygonMesh make_capped_cylinder(int segments, double height) {
  PolygonMesh mesh;
  for (const double z : {0.0, height})
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * std::numbers::pi * j / segments;
      mesh.positions.push_back({std::cos(phi), std::sin(phi), z});
    }
  const auto n = static_cast<Index>(segments);
  for (Index j = 0; j < n; ++j) mesh.add_face({j, (j + 1) % n, n + (j + 1) % n, n + j});
  std::vector<Index> bottom, top;
  for (Index j = 0; j < n; ++j) {
    bottom.push_back(n - 1 - j);
    top.push_back(n + j);
  }
  mesh.add_face(bottom);
  mesh.add_face(top);
  return mesh;
}

PolygonMesh make_cone(int segments, double height) {
  PolygonMesh mesh;
  mesh.positions.push_back({0, 0, height});
  for (int j = 0; j < segments; ++j) {
    const double phi = 2 * std::numbers::pi * j / segments;
    mesh.positions.push_back({std::cos(phi), std::sin(phi), 0});
  }
  const auto n = static_cast<Index>(segments);
  for (Index j = 0; j < n; ++j) mesh.add_face({0, 1 + j, 1 + (j + 1) % n});
  return mesh;
}

PolygonMesh make_cube() {
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  mesh.add_face({0, 3, 2, 1});
  mesh.add_face({4, 5, 6, 7});
  mesh.add_face({0, 1, 5, 4});
  mesh.add_face({1, 2, 6, 5});
  mesh.add_face({2, 3, 7, 6});
  mesh.add_face({3, 0, 4, 7});
  return mesh;
}

Shuffled shuffle(const PolygonMesh& mesh, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::vector<Index> face_order(mesh.face_count());
  std::iota(face_order.begin(), face_order.end(), 0);
  std::shuffle(face_order.begin(), face_order.end(), random);
  Shuffled result;
  result.new_of_old.resize(mesh.vertex_count());
  std::iota(result.new_of_old.begin(), result.new_of_old.end(), 0);
  std::shuffle(result.new_of_old.begin(), result.new_of_old.end(), random);
  result.mesh.positions.resize(mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) result.mesh.positions[result.new_of_old[v]] = mesh.positions[v];
  std::vector<Index> face;
  result.new_corner_of_old.resize(mesh.corner_count());
  result.new_face_of_old.resize(mesh.face_count());
  for (const Index f : face_order) {
    face.clear();
    result.new_face_of_old[f] = static_cast<Index>(result.mesh.face_count());
    for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
      result.new_corner_of_old[c] = static_cast<Index>(result.mesh.corner_count() + face.size());
      face.push_back(result.new_of_old[mesh.face_indices[c]]);
    }
    result.mesh.add_face(face);
  }
  return result;
}

VertexNormalsResult compute_vertex_normals(const PolygonMesh& mesh, Weighting weighting, int threads) {
  VertexNormalsResult r{std::vector<Vec3d>(mesh.vertex_count()), std::vector<NormalStatus>(mesh.vertex_count()), {}};
  r.report = per_vertex_normals(view(mesh), build_vertex_corners(view(mesh)), {weighting, threads},
                                std::span(r.normals), std::span(r.status));
  return r;
}

ReorderDifference compare_reordered(const VertexNormalsResult& original, const VertexNormalsResult& shuffled,
                                    const std::vector<Index>& new_of_old) {
  ReorderDifference d;
  for (std::size_t v = 0; v < original.normals.size(); ++v) {
    const Index nv = new_of_old[v];
    d.status_mismatches += original.status[v] != shuffled.status[nv];
    const bool zero = original.normals[v] == Vec3d{};
    d.zero_mismatches += zero != (shuffled.normals[nv] == Vec3d{});
    if (!zero) d.worst_angle = std::max(d.worst_angle, angle_between(original.normals[v], shuffled.normals[nv]));
  }
  return d;
}

double angle_between(Vec3d a, Vec3d b) {
  if (a == Vec3d{} || b == Vec3d{}) return std::numbers::pi / 2;
  return std::atan2(length(cross(a, b)), dot(a, b));
}

EdgeCensus census(const PolygonMesh& mesh) {
  std::map<std::pair<Index, Index>, int> directed;
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
      const Index next = c + 1 == mesh.face_offsets[f + 1] ? mesh.face_offsets[f] : c + 1;
      ++directed[{mesh.face_indices[c], mesh.face_indices[next]}];
    }
  EdgeCensus e;
  for (const auto& [edge, count] : directed) {
    if (count > 1) ++e.inconsistent;
    const auto reverse = directed.find({edge.second, edge.first});
    const int opposite = reverse == directed.end() ? 0 : reverse->second;
    if (opposite == 0) ++e.boundary;
    if (count + opposite > 2) ++e.non_manifold;
  }
  return e;
}

double signed_volume(const PolygonMesh& mesh) {
  double volume = 0;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const Index* c = mesh.face_indices.data() + mesh.face_offsets[f];
    volume += dot(mesh.positions[c[0]], cross(mesh.positions[c[1]], mesh.positions[c[2]])) / 6;
  }
  return volume;
}

}  // namespace normals::testing
