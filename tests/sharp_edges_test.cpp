#include "normals/io/sharp_edges.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace normals::io {
namespace {

// Each distinct normal (bit for bit) once, numbered in the order of the first corner using it; -0 and 0 differ.
TEST(DeduplicateNormals, ExactNumberingInFirstUseOrder) {
  const std::vector<Vec3d> corners{{0, 0, 1}, {1, 0, 0}, {0, 0, 1}, {0, -0.0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const NormalsAttribute a = deduplicate_corner_normals(corners);
  EXPECT_EQ(a.values, (std::vector<Vec3d>{{0, 0, 1}, {1, 0, 0}, {0, -0.0, 1}, {0, 1, 0}}));
  EXPECT_TRUE(std::signbit(a.values[2].y));
  EXPECT_EQ(a.corner_values, (std::vector<Index>{0, 1, 0, 2, 1, 3, 0}));
}

// Per vertex normals of a mesh, and corners without a normal (index out of range: an OBJ corner without vn),
// which share the zero normal.
TEST(DeduplicateNormals, PerVertexAndMissingNormals) {
  PolygonMesh mesh;
  mesh.positions.resize(4);
  mesh.add_face({2, 1, 0});
  mesh.add_face({0, 3, 2});
  const NormalsAttribute per_vertex{{{0, 0, 1}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, {}};
  const NormalsAttribute a = deduplicate_normals(mesh, per_vertex);
  EXPECT_EQ(a.values, (std::vector<Vec3d>{{0, 0, 1}, {0, 1, 0}, {1, 0, 0}}));
  EXPECT_EQ(a.corner_values, (std::vector<Index>{0, 1, 0, 0, 2, 0}));
  const NormalsAttribute partly{{{0, 0, 1}, {0, 1, 0}}, {0, 9, 1, 9, 0, 1}};
  const NormalsAttribute b = deduplicate_normals(mesh, partly);
  EXPECT_EQ(b.values, (std::vector<Vec3d>{{0, 0, 1}, {0, 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(b.corner_values, (std::vector<Index>{0, 1, 2, 1, 0, 2}));
}

// Many values, a few repeated far apart (they meet only in the bucketing): the same as a naive search.
TEST(DeduplicateNormals, ManyValuesAgreeWithANaiveSearch) {
  std::mt19937_64 random(5);
  std::uniform_int_distribution<int> pick(0, 2999);
  std::vector<Vec3d> palette(3000);
  double t = 0;
  for (Vec3d& n : palette) n = {std::sin(t), std::cos(3 * t++), 0.5};
  std::vector<Vec3d> corners(20000);
  for (Vec3d& n : corners) n = palette[static_cast<std::size_t>(pick(random))];
  const NormalsAttribute a = deduplicate_corner_normals(corners);
  std::vector<Vec3d> expected;
  for (std::size_t c = 0; c < corners.size(); ++c) {
    std::size_t k = 0;
    while (k < expected.size() && !(expected[k] == corners[c])) ++k;
    if (k == expected.size()) expected.push_back(corners[c]);
    ASSERT_EQ(a.corner_values[c], k) << c;
  }
  EXPECT_EQ(a.values, expected);
}

// A flat region: one normal at a million corners (one equal-hash run), with -0 copies and a second value among
// them; each copy names the first of its bits.
TEST(DeduplicateNormals, OneValueAtAMillionCorners) {
  std::vector<Vec3d> corners(1000000, Vec3d{0, 0, 1});
  for (std::size_t c = 3; c < corners.size(); c += 7) corners[c] = {-0.0, 0, 1};
  corners[500000] = {1, 0, 0};
  const NormalsAttribute a = deduplicate_corner_normals(corners);
  EXPECT_EQ(a.values, (std::vector<Vec3d>{{0, 0, 1}, {-0.0, 0, 1}, {1, 0, 0}}));
  for (std::size_t c = 0; c < corners.size(); ++c) {
    const Index expected = c == 500000 ? 2 : (c % 7 == 3 ? 1 : 0);
    ASSERT_EQ(a.corner_values[c], expected) << c;
  }
}

}  // namespace
}  // namespace normals::io
