// The fits behind the quadric and jet methods: exactness on their model, their fallbacks, their invariance.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "neighbour_rings.h"
#include "normals/corner_normals.h"
#include "normals/normal_errors.h"
#include "normals/surfaces/tessellate.h"
#include "normals/vertex_corners.h"
#include "normals/vertex_normals.h"
#include "quadric_fit.h"
#include "test_support.h"

namespace normals {
namespace {

// Irregular points around p on the graph of `height` over the plane through p normal to n (unit), with the
// tangent basis u, v of that plane.
template <class Height>
std::vector<Vec3d> graph_points(Vec3d p, Vec3d n, Vec3d u, Vec3d v, int count, double radius, Height height) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<Vec3d> points;
  while (static_cast<int>(points.size()) < count) {
    const double x = radius * unit(random), y = radius * unit(random);
    if (x * x + y * y > radius * radius || x * x + y * y < 0.01 * radius * radius) continue;
    points.push_back(p + x * u + y * v + height(x, y) * n);
  }
  return points;
}

struct Frame {
  Vec3d n, u, v;
};
Frame tilted_frame() {
  const Vec3d n = normalized_or_zero(Vec3d{0.3, -0.2, 1});
  const Vec3d u = normalized_or_zero(cross(n, Vec3d{0, 1, 0}));
  return {n, u, cross(n, u)};
}

TEST(JetFit, ExactOnACubicHeightFunctionOverItsTangentPlane) {
  // z = 0.05 x - 0.025 y + a quadratic and a cubic part over the plane of the estimate n: the jet recovers
  // the slopes to rounding, so the normal n - 0.05 u + 0.025 v; the quadric cannot (its error is the cubic's).
  const auto [n, u, v] = tilted_frame();
  const Vec3d p{0.5, -1.25, 2};
  const auto cubic = [](double x, double y) {
    return 0.05 * x - 0.025 * y + 0.05 * x * x - 0.075 * x * y + 0.025 * y * y + 0.04 * x * x * x - 0.03 * x * x * y +
           0.05 * x * y * y - 0.015 * y * y * y;
  };
  const Vec3d truth = normalized_or_zero(n - 0.05 * u + 0.025 * v);
  for (const double radius : {0.3, 1e-3, 1e3}) {
    std::vector<Vec3d> points = graph_points(p, n, u, v, 18, radius, [&](double x, double y) {
      return radius * cubic(x / radius, y / radius);  // the same shape at every scale
    });
    std::vector<Vec3d> copy = points;
    const std::optional<Vec3d> jet = detail::jet_fit_normal(p, n, points);
    ASSERT_TRUE(jet.has_value()) << radius;
    EXPECT_LT(testing::angle_between(*jet, truth), 1e-11) << radius;
    const std::optional<Vec3d> quadric = detail::quadric_fit_normal(p, n, copy);
    ASSERT_TRUE(quadric.has_value());
    EXPECT_GT(testing::angle_between(*quadric, truth), 1e-4) << radius;
  }
}

TEST(QuarticModel, ReproducesAQuarticHeightFunctionAndItsNormal) {
  // On the graph of a quartic over the plane of n: the model's normal is the graph's at p, and a point of the
  // graph lifted onto the model stays where it is (to rounding); a point off it moves along n onto it.
  const auto [n, u, v] = tilted_frame();
  const Vec3d p{0.5, -1.25, 2};
  const auto quartic = [](double x, double y) {
    return 0.05 * x - 0.025 * y + 0.05 * x * x - 0.075 * x * y + 0.025 * y * y + 0.04 * x * x * x - 0.015 * y * y * y +
           0.03 * x * x * x * x - 0.02 * x * x * y * y + 0.01 * x * y * y * y;
  };
  const Vec3d truth = normalized_or_zero(n - 0.05 * u + 0.025 * v);
  for (const double radius : {0.3, 1e3}) {
    const auto height = [&](double x, double y) { return radius * quartic(x / radius, y / radius); };
    std::vector<Vec3d> points = graph_points(p, n, u, v, 30, radius, height);
    const std::vector<Vec3d> copy = points;
    const std::optional<detail::QuarticModel> model = detail::fit_quartic_model(p, n, points);
    ASSERT_TRUE(model.has_value()) << radius;
    EXPECT_LT(testing::angle_between(model->normal(), truth), 1e-10) << radius;
    // The points lie on the model: lifting leaves them (to rounding); a point off it comes down onto it.
    std::vector<Vec3d> moved = copy;
    moved.push_back(copy[0] + 0.1 * radius * n);
    model->lift(moved);
    for (std::size_t k = 0; k < copy.size(); ++k) EXPECT_LT(length(moved[k] - copy[k]), 1e-12 * radius) << radius;
    EXPECT_LT(length(moved.back() - copy[0]), 1e-12 * radius) << radius;
    // Each point's bits are its own, whatever its place among the others (lanes of eight).
    for (std::size_t k = 0; k < moved.size(); ++k) {
      Vec3d alone = k + 1 < moved.size() ? copy[k] : copy[0] + 0.1 * radius * n;
      model->lift(std::span(&alone, 1));
      EXPECT_EQ(alone, moved[k]) << radius << " " << k;
    }
  }
  // Fewer than 16 points: no model.
  std::vector<Vec3d> few = graph_points(p, n, u, v, 15, 0.3, quartic);
  EXPECT_FALSE(detail::fit_quartic_model(p, n, few).has_value());
}

TEST(JetFit, FewPointsFallBackToTheQuadricAndASharpFeatureToNothing) {
  const auto [n, u, v] = tilted_frame();
  const Vec3d p{0, 0, 0};
  const auto quadratic = [](double x, double y) { return 0.1 * x + 0.4 * x * x - 0.2 * x * y + 0.3 * y * y; };
  std::vector<Vec3d> few = graph_points(p, n, u, v, 11, 0.2, quadratic);
  std::vector<Vec3d> same = few;
  const std::optional<Vec3d> jet = detail::jet_fit_normal(p, n, few);
  const std::optional<Vec3d> quadric = detail::quadric_fit_normal(p, n, same);
  ASSERT_TRUE(jet.has_value() && quadric.has_value());
  EXPECT_EQ(*jet, *quadric);  // 11 points: below the jet's 12, the quadric fit bit for bit
  EXPECT_LT(testing::angle_between(*jet, normalized_or_zero(n - 0.1 * u)), 1e-12);
  std::vector<Vec3d> sharp = graph_points(p, n, u, v, 18, 0.2, quadratic);
  sharp[5] = p + 0.1 * u + 0.1 * n;  // 45 degrees off the tangent plane: a crease, not a surface
  EXPECT_FALSE(detail::jet_fit_normal(p, n, sharp).has_value());
  std::vector<Vec3d> two{p + u, p + v};
  EXPECT_FALSE(detail::jet_fit_normal(p, n, two).has_value());
}

// Points at equal distances from p (a grid in the plane z = 0 with a height that depends on the distance
// alone): the canonical order puts tied points by their coordinates, so the frame (towards the nearest point)
// and the sums are the same bits in any input order.
// The jet and quadric fits about the origin (normal +z) give the same bits for `points` in any order.
void expect_the_same_bits_in_any_order(std::vector<Vec3d> points, int shuffles, unsigned seed) {
  const Vec3d p{0, 0, 0}, n{0, 0, 1};
  std::vector<Vec3d> first = points, second = points;  // the fits overwrite their points
  const std::optional<Vec3d> expected = detail::jet_fit_normal(p, n, first);
  const std::optional<Vec3d> expected_quadric = detail::quadric_fit_normal(p, n, second);
  ASSERT_TRUE(expected.has_value() && expected_quadric.has_value());
  std::mt19937 random(seed);
  for (int shuffle = 0; shuffle < shuffles; ++shuffle) {
    std::shuffle(points.begin(), points.end(), random);
    std::vector<Vec3d> copy = points, again = points;
    const std::optional<Vec3d> jet = detail::jet_fit_normal(p, n, copy);
    const std::optional<Vec3d> quadric = detail::quadric_fit_normal(p, n, again);
    ASSERT_TRUE(jet.has_value() && quadric.has_value());
    EXPECT_EQ(std::memcmp(&*jet, &*expected, sizeof(Vec3d)), 0) << shuffle;
    EXPECT_EQ(std::memcmp(&*quadric, &*expected_quadric, sizeof(Vec3d)), 0) << shuffle;
  }
}

TEST(JetFit, PointsAtEqualDistancesGiveTheSameBitsInAnyOrder) {
  std::vector<Vec3d> points;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
      if (i != 0 || j != 0) points.push_back({0.25 * i, 0.25 * j, 0.01 * (i * i + j * j) + 0.001 * i * j * j});
  expect_the_same_bits_in_any_order(points, 20, 11);
}

// Beyond 256 points (a ring through a vertex of a huge fan) the canonical order comes from a sort instead of
// counted ranks: the same bits in any order there too, ties of distance included.
TEST(JetFit, ManyPointsGiveTheSameBitsInAnyOrder) {
  std::vector<Vec3d> points;
  for (int i = -10; i <= 10; ++i)
    for (int j = -10; j <= 10; ++j)
      if (i != 0 || j != 0) points.push_back({0.05 * i, 0.05 * j, 0.0005 * (i * i + j * j) + 0.0001 * i * j * j});
  ASSERT_GT(points.size(), 256u);
  expect_the_same_bits_in_any_order(points, 5, 5);
}

// A nearly flat fan of triangles around one apex: a rim vertex's rings widen through the apex while it has at
// most 1024 corners (every rim vertex joins them: moving a far one moves its normal) and not beyond (a hub,
// whose ring at each of its neighbours made the fits quadratic in its size): then a far vertex leaves it as it
// was, bit for bit.
TEST(JetFit, RingsDoNotWidenThroughAHub) {
  const auto fan = [](int rim) {
    PolygonMesh mesh;
    mesh.positions.push_back({0, 0, 0.01});
    for (int i = 0; i < rim; ++i) {
      const double a = 2 * std::numbers::pi * i / rim;
      mesh.positions.push_back({std::cos(a), std::sin(a), 0.02 * std::sin(3 * a)});
    }
    for (int i = 0; i < rim; ++i) mesh.add_face({0, static_cast<Index>(1 + i), static_cast<Index>(1 + (i + 1) % rim)});
    return mesh;
  };
  for (const int rim : {1000, 1100}) {
    PolygonMesh mesh = fan(rim);
    for (const Weighting weighting : {Weighting::quadric, Weighting::jet}) {
      const Vec3d before = testing::compute_vertex_normals(mesh, weighting, 1).normals[1];
      PolygonMesh moved = mesh;
      moved.positions[1 + rim / 2].z += 0.05;  // across the fan from vertex 1
      const Vec3d after = testing::compute_vertex_normals(moved, weighting, 1).normals[1];
      ASSERT_NEAR(length(before), 1, 1e-15);
      if (rim <= 1024)
        EXPECT_NE(before, after) << rim << " " << to_string(weighting);
      else
        EXPECT_EQ(before, after) << rim << " " << to_string(weighting);
    }
  }
}

// The hub rule counts neighbours too: 100 pentadecagons around a vertex bring 1400 neighbours, which a ring
// widens through; 200 bring 2800, more than 1024 triangles would, and it does not (the jet of a rim vertex
// sees the far side of the fan, or not). 1000 of them took `auto --confidence` 17 s on 13000 vertices.
TEST(JetFit, RingsDoNotWidenThroughAHubOfPolygons) {
  const auto petals = [](int count) {
    PolygonMesh mesh;
    mesh.positions.push_back({0, 0, 0.01});
    for (int i = 0; i < count; ++i) {
      const double a = 2 * std::numbers::pi * i / count;
      mesh.positions.push_back({std::cos(a), std::sin(a), 0.02 * std::sin(3 * a)});
    }
    for (int i = 0; i < count; ++i) {
      std::vector<Index> face{0, static_cast<Index>(1 + i)};
      for (int k = 1; k <= 12; ++k) {
        const double t = k / 13.0, a = 2 * std::numbers::pi * (i + t) / count,
                     r = 1.5 + 0.3 * std::sin(std::numbers::pi * t);
        face.push_back(static_cast<Index>(mesh.positions.size()));
        mesh.positions.push_back({r * std::cos(a), r * std::sin(a), 0.02 * std::sin(3 * a)});
      }
      face.push_back(static_cast<Index>(1 + (i + 1) % count));
      mesh.add_face(face);
    }
    return mesh;
  };
  for (const int count : {100, 200}) {
    const PolygonMesh mesh = petals(count);
    const Vec3d before = testing::compute_vertex_normals(mesh, Weighting::jet, 1).normals[1];
    PolygonMesh moved = mesh;
    moved.positions[1 + count + 12 * (count / 2) + 6].z += 0.05;  // a petal across the fan from vertex 1
    const Vec3d after = testing::compute_vertex_normals(moved, Weighting::jet, 1).normals[1];
    ASSERT_NEAR(length(before), 1, 1e-15);
    if (count == 100)
      EXPECT_NE(before, after);
    else
      EXPECT_EQ(before, after);
  }
}

// A polygon of k corners joins the rings of its vertices by their two neighbours along it, from
// large_face_corners on; a smaller face by all its vertices.
TEST(JetFit, ALargePolygonJoinsARingByTheVertexsTwoNeighboursAlongIt) {
  for (const Index k : {detail::large_face_corners - 1, detail::large_face_corners, Index{40}}) {
    PolygonMesh mesh;
    std::vector<Index> face;
    for (Index i = 0; i < k; ++i) {
      const double a = 2 * std::numbers::pi * i / k;
      mesh.positions.push_back({std::cos(a), std::sin(a), 0});
      face.push_back(i);
    }
    mesh.add_face(face);
    const MeshView<double> v = view(mesh);
    const VertexCorners adjacency = build_vertex_corners(v);
    detail::NeighbourRings<double> rings(v, adjacency);
    rings.start(3);
    rings.add_one_ring(3);
    std::vector<Index> ring(rings.vertices().begin(), rings.vertices().end());
    if (k < detail::large_face_corners) {
      std::vector<Index> others;
      for (Index i = 0; i < k; ++i)
        if (i != 3) others.push_back(i);
      EXPECT_EQ(ring, others) << k;
    } else {
      EXPECT_EQ(ring, (std::vector<Index>{4, 2})) << k;
      rings.widen(0);
      EXPECT_EQ(std::vector<Index>(rings.vertices().begin(), rings.vertices().end()), (std::vector<Index>{4, 2, 5, 1}))
          << k;
    }
  }
}

// A cylinder whose caps are k-gons: every vertex lies on a cap's rim, where the fits keep their start (the
// Max normal) rather than fit the side alone over rings that see of the cap only the rim (2000-gon caps took
// 19 s for the jet when the rings held whole caps, a cubic cost). The estimates stay finite and the same on
// any number of threads.
TEST(JetFit, VerticesOfALargePolygonKeepTheirStart) {
  const Index k = 2000;
  PolygonMesh mesh;
  for (const double z : {0.0, 1.0})
    for (Index i = 0; i < k; ++i) {
      const double a = 2 * std::numbers::pi * i / k;
      mesh.positions.push_back({std::cos(a), std::sin(a), z});
    }
  std::vector<Index> bottom, top;
  for (Index i = 0; i < k; ++i) {
    bottom.push_back(k - 1 - i);
    top.push_back(k + i);
  }
  mesh.add_face(bottom);
  mesh.add_face(top);
  for (Index i = 0; i < k; ++i) mesh.add_face({i, (i + 1) % k, k + (i + 1) % k, k + i});
  const std::vector<Vec3d> max = testing::compute_vertex_normals(mesh, Weighting::max, 2).normals;
  for (const Weighting weighting : {Weighting::quadric, Weighting::jet, Weighting::automatic}) {
    const std::vector<Vec3d> fitted = testing::compute_vertex_normals(mesh, weighting, 2).normals;
    ASSERT_EQ(fitted.size(), max.size());
    for (std::size_t i = 0; i < max.size(); ++i) ASSERT_EQ(fitted[i], max[i]) << to_string(weighting) << " " << i;
  }
  // Between the side and the cap, the side about twice the cap's weight (its edges shorter by 2 pi / k).
  EXPECT_NEAR(max[0].x, 2 / std::sqrt(5.0), 1e-11);
  EXPECT_NEAR(max[0].z, -1 / std::sqrt(5.0), 1e-11);
  const MeshView<double> v = view(mesh);
  const VertexCorners adjacency = build_vertex_corners(v);
  std::vector<float> one(mesh.vertex_count()), two(mesh.vertex_count());
  per_vertex_normal_errors(v, adjacency, {.method = Weighting::jet, .threads = 1}, std::span(one));
  per_vertex_normal_errors(v, adjacency, {.method = Weighting::jet, .threads = 2}, std::span(two));
  EXPECT_EQ(one, two);
  for (const float e : one) ASSERT_TRUE(std::isfinite(e) && e >= 0 && e <= 180) << e;
}

// A face of two corners beside a quad: three corners per face on average, but not a mesh of triangles, for
// which alone the jet widens its rings from one-ring lists (found by the mesh fuzzer: a list overran).
TEST(JetFit, FacesOfTwoAndFourCornersAreNotTakenForTriangles) {
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  mesh.add_face({0, 2});
  mesh.add_face({0, 1, 2, 3});
  for (const Weighting weighting : {Weighting::jet, Weighting::automatic}) {
    const testing::VertexNormalsResult result = testing::compute_vertex_normals(mesh, weighting, 1);
    ASSERT_EQ(result.normals.size(), 4u);
    for (const Vec3d& n : result.normals) EXPECT_EQ(n, (Vec3d{0, 0, 1})) << to_string(weighting);
  }
}

// A diamond of three rings of four vertices on the axes around a centre, on the graph of z = 0.2 x + 0.1 y +
// 0.1 x^2 + 0.05 y^2: the centre's rings widen to its three-ring, 12 points on two lines through it, on which
// the cubic's x y terms vanish (as the full quadric's does): its equations are singular, so the batched solve
// refuses the cubic and the vertex is fitted again alone, which fits the isotropic quadric. The vertex normals
// (batched) are the corner normals at crease 180 (one at a time) bit for bit there too.
TEST(JetFit, AnIllConditionedCubicInABatchFallsBackAsAlone) {
  const auto height = [](double x, double y) { return 0.2 * x + 0.1 * y + 0.1 * x * x + 0.05 * y * y; };
  PolygonMesh mesh;
  mesh.positions.push_back({0, 0, 0});
  const std::array<std::array<double, 2>, 4> axes{{{1, 0}, {0, 1}, {-1, 0}, {0, -1}}};  // counter-clockwise
  for (int ring = 1; ring <= 3; ++ring)
    for (const auto& [x, y] : axes)
      mesh.positions.push_back({0.1 * ring * x, 0.1 * ring * y, height(0.1 * ring * x, 0.1 * ring * y)});
  const auto at = [](int ring, int axis) { return static_cast<Index>(1 + 4 * (ring - 1) + axis % 4); };
  for (int a = 0; a < 4; ++a) mesh.add_face({0, at(1, a), at(1, a + 1)});
  for (int ring = 1; ring < 3; ++ring)
    for (int a = 0; a < 4; ++a) {
      mesh.add_face({at(ring, a), at(ring + 1, a), at(ring + 1, a + 1)});
      mesh.add_face({at(ring, a), at(ring + 1, a + 1), at(ring, a + 1)});
    }
  // The cubic over the centre's 12 neighbours is refused.
  std::vector<Vec3d> ring(mesh.positions.begin() + 1, mesh.positions.end());
  const std::vector<Vec3d> start = per_vertex_normals(mesh, {Weighting::max, 1});
  detail::JetSystem system;
  std::optional<Vec3d> immediate;
  ASSERT_TRUE(detail::prepare_jet_system(mesh.positions[0], start[0], ring, system, immediate));
  const std::array<detail::JetSystem*, 1> one{&system};
  detail::solve_jet_systems(one);
  EXPECT_FALSE(system.solved);
  // In a batch (the vertex normals) as alone (the corner normals at crease 180).
  const std::vector<Vec3d> jet = per_vertex_normals(mesh, {Weighting::jet, 1});
  std::vector<Vec3d> corners(mesh.corner_count());
  per_corner_normals(view(mesh), build_vertex_corners(view(mesh)), {Weighting::jet, 180, 1}, {}, std::span(corners));
  for (std::size_t c = 0; c < mesh.corner_count(); ++c)
    ASSERT_EQ(corners[c], jet[mesh.face_indices[c]]) << "corner " << c;
  // Refined from its start (by the isotropic quadric, whose slopes along the two lines are about the odd parts
  // of the heights there, 0.2 and 0.1), and near the truth.
  const Vec3d truth = normalized_or_zero(Vec3d{-0.2, -0.1, 1});
  EXPECT_GT(testing::angle_between(jet[0], start[0]), 1e-5);
  EXPECT_LT(testing::angle_between(jet[0], truth), 1e-3);
}

TEST(JetFit, VertexNormalsAreTheSameForAnyThreadCountAndVertexOrder) {
  const PolygonMesh mesh = surfaces::tessellate(*surfaces::make_surface("ellipsoid"),
                                                {.kind = surfaces::Tessellation::irregular, .resolution = 48})
                               .mesh;
  const testing::VertexNormalsResult one = testing::compute_vertex_normals(mesh, Weighting::jet, 1);
  const testing::VertexNormalsResult two = testing::compute_vertex_normals(mesh, Weighting::jet, 2);
  ASSERT_EQ(one.normals.size(), mesh.vertex_count());
  EXPECT_EQ(std::memcmp(one.normals.data(), two.normals.data(), one.normals.size() * sizeof(Vec3d)), 0);
  // Reordered vertices and faces: the canonical orders leave only the rounding of the coordinates' roles.
  const testing::Shuffled shuffled = testing::shuffle(mesh, 3);
  const testing::VertexNormalsResult moved = testing::compute_vertex_normals(shuffled.mesh, Weighting::jet, 2);
  const testing::ReorderDifference d = testing::compare_reordered(one, moved, shuffled.new_of_old);
  EXPECT_EQ(d.status_mismatches, 0u);
  EXPECT_LT(d.worst_angle, 1e-12);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) ASSERT_NEAR(length(one.normals[v]), 1, 1e-15);
}

}  // namespace
}  // namespace normals
