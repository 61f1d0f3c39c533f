#include "normals/vertex_normals.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "test_support.h"

namespace normals {
namespace {

using testing::angle_between;

Vec3d unit(Vec3d v) {
  return normalized_or_zero(v);
}

void expect_vec_near(Vec3d actual, Vec3d expected, double tolerance, const std::string& what = "") {
  EXPECT_NEAR(actual.x, expected.x, tolerance) << what;
  EXPECT_NEAR(actual.y, expected.y, tolerance) << what;
  EXPECT_NEAR(actual.z, expected.z, tolerance) << what;
}

using Result = testing::VertexNormalsResult;
Result compute(const PolygonMesh& mesh, Weighting weighting) {
  return testing::compute_vertex_normals(mesh, weighting, 1);
}

// Three faces meeting at the origin, in three coordinate planes, with known angles, areas and edge lengths:
//   T1 (O, (2,0,0), (0,1,0)): normal +z, area 1,   angle pi/2, Max |e1 x e2|/(|e1|^2|e2|^2) = 2/(4*1) = 1/2
//   T2 (O, (0,1,0), (0,0,3)): normal +x, area 3/2, angle pi/2, Max 3/(1*9) = 1/3
//   T3 (O, (0,0,1), (1,0,1)): normal +y, area 1/2, angle pi/4, Max 1/(1*2) = 1/2
PolygonMesh three_plane_fan() {
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 0, 3}, {0, 0, 1}, {1, 0, 1}};
  mesh.add_face({0, 1, 2});
  mesh.add_face({0, 2, 3});
  mesh.add_face({0, 4, 5});
  return mesh;
}

TEST(VertexNormals, FanOfKnownAnglesAndAreas) {
  const PolygonMesh mesh = three_plane_fan();
  const std::pair<Weighting, Vec3d> expected[] = {
      {Weighting::uniform, unit({1, 1, 1})},
      {Weighting::area, unit({1.5, 0.5, 1})},
      {Weighting::angle, unit({2, 1, 2})},  // (pi/2, pi/4, pi/2) on (x, y, z)
      {Weighting::max, unit({2, 3, 3})},    // (1/3, 1/2, 1/2)
  };
  for (const auto& [weighting, normal] : expected) {
    const Result r = compute(mesh, weighting);
    expect_vec_near(r.normals[0], normal, 1e-15, std::string(to_string(weighting)));
    EXPECT_EQ(r.status[0], NormalStatus::ok);
    // A vertex of one face takes that face's normal under every weighting.
    expect_vec_near(r.normals[1], {0, 0, 1}, 0, std::string(to_string(weighting)));
    expect_vec_near(r.normals[5], {0, 1, 0}, 0, std::string(to_string(weighting)));
  }
}

// An L-shaped hexagon whose corner at (1,1,0) is reflex (3 pi / 2), sharing that vertex with a triangle of
// normal -y and angle pi/2 there.
PolygonMesh concave_polygon_and_triangle() {
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}, {1, 1, 1}};
  mesh.add_face({0, 1, 2, 3, 4, 5});
  mesh.add_face({3, 2, 6});
  return mesh;
}

TEST(VertexNormals, ReflexCornerWeighsMoreThanPi) {
  const PolygonMesh mesh = concave_polygon_and_triangle();
  const double pi = std::numbers::pi;
  const std::pair<Weighting, Vec3d> expected[] = {
      {Weighting::uniform, unit({0, -1, 1})},
      {Weighting::area, unit({0, -0.5, 3})},               // L area 3, triangle 1/2
      {Weighting::angle, unit({0, -pi / 2, 3 * pi / 2})},  // = (0,-1,3)/sqrt(10)
      {Weighting::max, unit({0, -1, 1})},                  // |sin(3pi/2)|/(1*1) and 1/(1*1)
  };
  for (const auto& [weighting, normal] : expected) {
    const Result r = compute(mesh, weighting);
    expect_vec_near(r.normals[3], normal, 1e-15, std::string(to_string(weighting)));
    expect_vec_near(r.normals[0], {0, 0, 1}, 0, std::string(to_string(weighting)));
  }
}

TEST(VertexNormals, QuadAndNonPlanarPolygon) {
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 1, 1}};
  mesh.add_face({0, 1, 2, 3});
  mesh.add_face({0, 1, 4, 3});  // non-planar: Newell normal (-1,-1,2)/sqrt(6), area sqrt(6)/2
  for (const Weighting w : all_weightings()) {
    const Result r = compute(mesh, w);
    expect_vec_near(r.normals[2], {0, 0, 1}, 0, std::string(to_string(w)));
    expect_vec_near(r.normals[4], unit({-1, -1, 2}), 1e-15, std::string(to_string(w)));
  }
  // Vertex 0 under area weighting: (0,0,1)*1 + (-1,-1,2)/2.
  expect_vec_near(compute(mesh, Weighting::area).normals[0], unit({-0.5, -0.5, 2}), 1e-15);
}

TEST(VertexNormals, DegenerateFaceContributesNothing) {
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {-2, 0, 0}};
  mesh.add_face({0, 1, 2});
  mesh.add_face({0, 3, 4});  // collinear, angle pi at vertex 3... and 0 at 0
  mesh.add_face({4, 3, 0});  // the same, reversed: a zero-angle corner must not flip anything either
  for (const Weighting w : all_weightings()) {
    const Result r = compute(mesh, w);
    EXPECT_EQ(r.report.degenerate_faces, 2u);
    EXPECT_EQ(r.normals[0], (Vec3d{0, 0, 1})) << to_string(w);
    EXPECT_EQ(r.status[0], NormalStatus::ok);
    // Vertices only in degenerate faces have no direction.
    EXPECT_EQ(r.normals[3], Vec3d{});
    EXPECT_EQ(r.status[3], NormalStatus::undefined);
  }
}

TEST(VertexNormals, IsolatedVertexIsZeroAndFlagged) {
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}};
  mesh.add_face({0, 1, 2});
  const Result r = compute(mesh, Weighting::angle);
  EXPECT_EQ(r.normals[3], Vec3d{});
  EXPECT_EQ(r.status[3], NormalStatus::isolated);
  EXPECT_EQ(r.report.isolated_vertices, 1u);
  EXPECT_EQ(r.report.undefined_vertices, 0u);
}

TEST(VertexNormals, KnifeEdgeCancelsToZero) {
  // The same triangle twice, opposite orientations: every weighted sum cancels exactly.
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.add_face({0, 1, 2});
  mesh.add_face({0, 2, 1});
  for (const Weighting w : all_weightings()) {
    const Result r = compute(mesh, w);
    for (int v = 0; v < 3; ++v) {
      EXPECT_EQ(r.normals[v], Vec3d{}) << to_string(w);
      EXPECT_EQ(r.status[v], NormalStatus::undefined) << to_string(w);
    }
    EXPECT_EQ(r.report.undefined_vertices, 3u);
  }
}

TEST(VertexNormals, VanishingAreaSumFallsBackToUniform) {
  // At the origin: +z with area 2, and two -z faces of area 1: areas cancel, unit normals do not.
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {-1, 1, 0}};
  mesh.add_face({0, 1, 2});
  mesh.add_face({0, 3, 4});
  mesh.add_face({0, 5, 6});
  const Result area = compute(mesh, Weighting::area);
  EXPECT_EQ(area.normals[0], (Vec3d{0, 0, -1}));
  EXPECT_EQ(area.status[0], NormalStatus::fallback);
  EXPECT_EQ(area.report.fallback_vertices, 1u);
  // Angle weights (pi/2 each) do not cancel: -z without fallback.
  const Result angle = compute(mesh, Weighting::angle);
  EXPECT_EQ(angle.normals[0], (Vec3d{0, 0, -1}));
  EXPECT_EQ(angle.status[0], NormalStatus::ok);
}

TEST(VertexNormals, NeverNanOnGarbage) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {nan, 0, 0}, {1e308, 1e308, 0}, {-1e308, 1e308, 1e308}};
  mesh.add_face({0, 1, 2});
  mesh.add_face({0, 1, 3});
  mesh.add_face({0, 4, 5});
  mesh.add_face({0, 0, 0});
  for (const Weighting w : all_weightings()) {
    for (const Vec3d& n : compute(mesh, w).normals) EXPECT_TRUE(is_finite(n)) << to_string(w);
  }
}

TEST(VertexNormals, SubnormalWeightsGiveNoNan) {
  // Found by fuzz_off_reader: a vertex at 8.9e102 beside vertices of order 1 gives Max weights near 1e-309
  // (subnormal); 1 / weight overflows, so every rescaling must be by exact powers of two.
  PolygonMesh mesh;
  mesh.positions = {{1, 0, 0}, {8.888888888888888e102, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.6, 5, 1}};
  mesh.add_face({4, 1, 2, 3});
  mesh.add_face({0, 1, 4});
  for (const Weighting w : all_weightings()) {
    for (const Vec3d& n : compute(mesh, w).normals) {
      EXPECT_TRUE(is_finite(n)) << to_string(w);
      if (n != Vec3d{}) {
        EXPECT_NEAR(length(n), 1.0, 1e-15) << to_string(w);
      }
    }
  }
  EXPECT_NEAR(length(Vec3d{3e-310, 4e-310, 0}), 5e-310, 1e-323);
  EXPECT_EQ(normalized_or_zero(Vec3d{0, 4e-320, 0}), (Vec3d{0, 1, 0}));
}

TEST(VertexNormals, MaxIsExactOnSpheres) {
  // Every one-ring of these meshes lies on the sphere: Max's weights recover the radial direction. (Positions
  // are rounded: a sphere of radius 1e-3 centred at |c| ~ 3 would be off by 1e-16 * 3 / 1e-4 ~ 1e-12 rad from
  // its input rounding alone, so the small sphere sits at the origin and the off-centre one has radius 1.)
  const Vec3d off_centre{0.5, -2, 3};
  const std::vector<std::pair<std::string, PolygonMesh>> spheres = {
      {"icosphere 3", testing::make_icosphere(3)},
      {"icosphere 4, r=1e-3", testing::make_icosphere(4, 1e-3)},
      {"icosphere 4, off-centre", testing::make_icosphere(4, 1, off_centre)},
      {"uv triangles", testing::make_uv_sphere(17, 31, true, 2.5)},
      {"uv quads", testing::make_uv_sphere(12, 20, false)},
  };
  for (const auto& [name, mesh] : spheres) {
    const Result r = compute(mesh, Weighting::max);
    const Vec3d center = name.find("off-centre") != std::string::npos ? off_centre : Vec3d{};
    double worst = 0;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
      worst = std::max(worst, angle_between(r.normals[v], mesh.positions[v] - center));
    EXPECT_LT(worst, 1e-12) << name;
  }
}

TEST(VertexNormals, AngleWeightingIsCloseButNotExactOnSpheres) {
  // A sanity bound that also shows the test above is not trivially satisfied.
  const PolygonMesh mesh = testing::make_uv_sphere(10, 16, true);
  const Result r = compute(mesh, Weighting::angle);
  double worst = 0;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    worst = std::max(worst, angle_between(r.normals[v], mesh.positions[v]));
  EXPECT_GT(worst, 1e-4);
  EXPECT_LT(worst, 0.05);
}

TEST(VertexNormals, FloatPathAgreesWithDouble) {
  const PolygonMesh mesh = testing::make_icosphere(3);
  std::vector<Vec3f> positions;
  for (const Vec3d& p : mesh.positions)
    positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
  const MeshView<float> float_view{positions, mesh.face_offsets, mesh.face_indices};
  std::vector<Vec3f> normals(mesh.vertex_count());
  const auto adjacency = build_vertex_corners(float_view);
  per_vertex_normals(float_view, adjacency, {Weighting::max, 1}, std::span(normals));
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3d n{normals[v].x, normals[v].y, normals[v].z};
    EXPECT_LT(angle_between(n, mesh.positions[v]), 1e-6);
    EXPECT_NEAR(length(n), 1.0, 1e-7);
  }
}

TEST(VertexNormals, PreconditionsAreChecked) {
  const PolygonMesh mesh = three_plane_fan();
  const auto adjacency = build_vertex_corners(view(mesh));
  std::vector<Vec3d> too_few(2);
  EXPECT_THROW(per_vertex_normals(view(mesh), adjacency, {}, std::span(too_few)), std::invalid_argument);
  PolygonMesh other = mesh;
  other.add_face({1, 2, 3});
  std::vector<Vec3d> normals(other.vertex_count());
  EXPECT_THROW(per_vertex_normals(view(other), adjacency, {}, std::span(normals)), std::invalid_argument);
}

TEST(Weighting, NamesRoundTrip) {
  for (const Weighting w : all_weightings()) EXPECT_EQ(parse_weighting(to_string(w)), w);
  EXPECT_FALSE(parse_weighting("Angle").has_value());
  EXPECT_EQ(all_weightings().size(), 7u);
}

}  // namespace
}  // namespace normals
