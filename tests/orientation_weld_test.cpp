#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "normals/face_normals.h"
#include "normals/orientation.h"
#include "normals/weld.h"
#include "test_support.h"

namespace normals {
namespace {

Vec3d centroid_of_face(const PolygonMesh& mesh, std::size_t f) {
  Vec3d sum;
  for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) sum += mesh.positions[mesh.face_indices[c]];
  return (1.0 / (mesh.face_offsets[f + 1] - mesh.face_offsets[f])) * sum;
}

TEST(Orientation, ClosedMeshesTurnOutwardWhateverTheInput) {
  for (const bool inside_out : {false, true}) {
    PolygonMesh sphere = testing::make_icosphere(2, 1, {3, -2, 1});
    std::vector<std::uint8_t> scramble(sphere.face_count());
    for (std::size_t f = 0; f < scramble.size(); ++f) scramble[f] = inside_out ? (f % 7 != 0) : (f % 3 == 0);
    const PolygonMesh scrambled = with_faces_flipped(sphere, scramble);
    const Orientation o = orient_faces(scrambled);
    EXPECT_EQ(o.components, 1u);
    EXPECT_EQ(o.closed_components, 1u);
    EXPECT_EQ(o.non_orientable_components, 0u);
    EXPECT_EQ(o.flipped, scramble);  // exactly the faces that were scrambled come back
    const PolygonMesh fixed = with_faces_flipped(scrambled, o.flipped);
    std::vector<Vec3d> normals(fixed.face_count());
    per_face_normals(view(fixed), std::span(normals));
    for (std::size_t f = 0; f < fixed.face_count(); ++f)
      EXPECT_GT(dot(normals[f], centroid_of_face(fixed, f) - Vec3d{3, -2, 1}), 0);
  }
}

TEST(Orientation, OpenMeshKeepsTheMajorityAndMoebiusIsReported) {
  PolygonMesh strip;  // 5 quads in a row, the middle one reversed
  for (int i = 0; i <= 5; ++i) {
    strip.positions.push_back({double(i), 0, 0});
    strip.positions.push_back({double(i), 1, 0});
  }
  for (Index i = 0; i < 5; ++i) {
    if (i == 2)
      strip.add_face({2 * i, 2 * i + 1, 2 * i + 3, 2 * i + 2});
    else
      strip.add_face({2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1});
  }
  const Orientation o = orient_faces(strip);
  EXPECT_EQ(o.flipped, (std::vector<std::uint8_t>{0, 0, 1, 0, 0}));
  EXPECT_EQ(o.closed_components, 0u);

  PolygonMesh moebius;  // a strip of 12 quads closed with a half twist
  const int n = 12;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    for (const double s : {-0.3, 0.3}) {
      const double r = 1 + s * std::cos(t / 2);
      moebius.positions.push_back({r * std::cos(t), r * std::sin(t), s * std::sin(t / 2)});
    }
  }
  for (Index i = 0; i < n; ++i) {
    const Index a = 2 * i, b = 2 * i + 1;
    if (i + 1 < n)
      moebius.add_face({a, 2 * (i + 1), 2 * (i + 1) + 1, b});
    else
      moebius.add_face({a, 1, 0, b});  // the twist: the far side joins the near side swapped
  }
  EXPECT_EQ(orient_faces(moebius).non_orientable_components, 1u);
}

TEST(Orientation, FlipKeepsTheFirstCornerAndIsAnInvolution) {
  PolygonMesh mesh;
  mesh.positions.resize(5);
  mesh.add_face({0, 1, 2, 3, 4});
  const PolygonMesh flipped = with_faces_flipped(mesh, {1});
  EXPECT_EQ(flipped.face_indices, (std::vector<Index>{0, 4, 3, 2, 1}));
  EXPECT_EQ(with_faces_flipped(flipped, {1}).face_indices, mesh.face_indices);
  for (Index k = 0; k < 5; ++k) EXPECT_EQ(flipped.face_indices[flipped_corner(k, 5)], mesh.face_indices[k]);
}

// Per-corner values follow their corners; an attribute the mesh lacks (an empty array) stays empty.
TEST(Orientation, CornerValuesFollowTheFlipAndAnEmptyArrayStaysEmpty) {
  const std::vector<Index> offsets{0, 3, 7};
  std::vector<int> values{10, 11, 12, 20, 21, 22, 23};
  flip_corner_values(offsets, {0, 1}, values);
  EXPECT_EQ(values, (std::vector<int>{10, 11, 12, 20, 23, 22, 21}));
  std::vector<int> none;
  flip_corner_values(offsets, {1, 1}, none);
  EXPECT_TRUE(none.empty());
}

TEST(Weld, ExactAndWithinToleranceTransitively) {
  PolygonMesh mesh;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  mesh.positions = {{0, 0, 0},   {1, 0, 0}, {-0.0, 0, 0}, {1, 0, 0},  {nan, 0, 0},
                    {nan, 0, 0}, {2, 0, 0}, {2.4, 0, 0},  {2.8, 0, 0}};
  EXPECT_EQ(weld_vertices(mesh), (std::vector<Index>{0, 1, 0, 1, 4, 5, 6, 7, 8}));
  // Within 0.5: 2, 2.4 and 2.8 chain into one though 2 and 2.8 are 0.8 apart; NaN never welds.
  EXPECT_EQ(weld_vertices(mesh, 0.5), (std::vector<Index>{0, 1, 0, 1, 4, 5, 6, 6, 6}));
  const PolygonMesh welded = welded_connectivity(testing::make_cube(), weld_vertices(testing::make_cube()));
  EXPECT_EQ(welded.face_indices, testing::make_cube().face_indices);
  EXPECT_DOUBLE_EQ(bounding_box_diagonal(testing::make_cube()), std::sqrt(3.0));
  EXPECT_THROW(weld_vertices(mesh, -1), std::invalid_argument);
}

// Against every pair compared and united (the definition), on clusters dense and sparse at several
// tolerances: the same representatives. And a cloud of 20000 points inside one tolerance, which compared
// every pair (200 million) before: one set.
TEST(Weld, WithinToleranceMatchesEveryPairComparedAndStaysLinearOnDenseClusters) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0, 1);
  PolygonMesh mesh;
  for (int cluster = 0; cluster < 12; ++cluster) {
    const Vec3d centre{unit(random), unit(random), unit(random)};
    const double spread = cluster % 3 == 0 ? 1e-3 : 0.05;
    for (int k = 0; k < 50; ++k)
      mesh.positions.push_back(centre + spread * Vec3d{unit(random), unit(random), unit(random)});
  }
  for (const double tolerance : {1e-4, 2e-3, 0.01, 0.03, 0.1, 2.0}) {
    std::vector<Index> expected(mesh.vertex_count());
    for (std::size_t v = 0; v < expected.size(); ++v) expected[v] = static_cast<Index>(v);
    const auto root = [&](Index v) {
      while (expected[v] != v) v = expected[v];
      return v;
    };
    for (Index a = 0; a < expected.size(); ++a)
      for (Index b = a + 1; b < expected.size(); ++b) {
        const Vec3d d = mesh.positions[a] - mesh.positions[b];
        if (dot(d, d) <= tolerance * tolerance) {
          const Index ra = root(a), rb = root(b);
          if (ra != rb) expected[std::max(ra, rb)] = std::min(ra, rb);
        }
      }
    for (Index v = 0; v < expected.size(); ++v) expected[v] = root(v);
    EXPECT_EQ(weld_vertices(mesh, tolerance), expected) << tolerance;
  }
  PolygonMesh cloud;
  for (int k = 0; k < 20000; ++k) cloud.positions.push_back(1e-3 * Vec3d{unit(random), unit(random), unit(random)});
  EXPECT_EQ(weld_vertices(cloud, 0.01), std::vector<Index>(20000, 0));
  // Two groups along parallel lines 1.004 tolerances apart, their boxes within one: each line one set, the
  // two apart, without comparing the 4e8 pairs (the lines x + y = 0.5 and x + y = 1.92, tolerance 1).
  PolygonMesh lines;
  constexpr int n = 20000;
  for (int k = 0; k < n; ++k) lines.positions.push_back({0.5 * (k + 0.5) / n, 0.5 * (1 - (k + 0.5) / n), 0});
  for (int k = 0; k < n; ++k) {
    const double x = 1 + 0.42 * (k + 0.5) / n;
    lines.positions.push_back({x, 1.92 - x, 0});
  }
  std::vector<Index> two(2 * n, 0);
  std::fill(two.begin() + n, two.end(), Index{n});
  EXPECT_EQ(weld_vertices(lines, 1.0), two);
}

}  // namespace
}  // namespace normals
