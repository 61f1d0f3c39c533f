// The per-vertex error estimate: against analytic truth on tiny meshes, its fallbacks and degenerate cases,
// its determinism.
#include "normals/normal_errors.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include "normals/angular_error.h"
#include "normals/corner_normals.h"
#include "normals/surfaces/tessellate.h"
#include "normals/vertex_normals.h"
#include "test_support.h"

namespace normals {
namespace {

// A (2k+1) x (2k+1) grid of spacing h over [-kh, kh]^2, jittered (a fixed pattern), lifted onto z = f(x, y),
// triangulated with alternating diagonals; the centre vertex is 2k(k+1).
template <class Height>
PolygonMesh height_field(int k, double h, Height f) {
  PolygonMesh mesh;
  const int n = 2 * k + 1;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const bool centre = i == k && j == k;
      const double x = (i - k) * h + (centre ? 0 : 0.2 * h * std::sin(3.1 * i + 1.7 * j));
      const double y = (j - k) * h + (centre ? 0 : 0.2 * h * std::cos(2.3 * i - 1.1 * j));
      mesh.positions.push_back({x, y, f(x, y)});
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const Index a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      if ((i + j) % 2 == 0) {
        mesh.add_face({a, b, d});
        mesh.add_face({a, d, c});
      } else {
        mesh.add_face({a, b, c});
        mesh.add_face({b, d, c});
      }
    }
  return mesh;
}

std::vector<float> estimates(const PolygonMesh& mesh, Weighting method, int threads = 1,
                             NormalErrorReport* report = nullptr) {
  std::vector<float> degrees(mesh.vertex_count());
  const NormalErrorReport r = per_vertex_normal_errors(view(mesh), build_vertex_corners(view(mesh)),
                                                       {.method = method, .threads = threads}, std::span(degrees));
  if (report) *report = r;
  return degrees;
}

TEST(NormalErrors, OnAQuarticHeightFieldTheEstimateIsTwiceTheTrueError) {
  // The model is a quartic in the frame of the Max normal, in which the graph of a quartic is one only nearly
  // (here 2e-5 relative): each method's error on it is its true error, and the estimate twice that.
  const auto f = [](double x, double y) { return 0.4 * x * x - 0.3 * x * y + 0.2 * y * y + 0.3 * x * x * y; };
  const PolygonMesh mesh = height_field(4, 0.1, f);
  const Index centre = 2 * 4 * 5;
  const Vec3d truth = normalized_or_zero(Vec3d{0, 0, 1});  // f has no linear terms: level at the centre
  for (const Weighting w :
       {Weighting::uniform, Weighting::area, Weighting::angle, Weighting::max, Weighting::quadric}) {
    const Vec3d normal = per_vertex_normals(mesh, {w, 1})[centre];
    const double error = angle_degrees(normal, truth);
    ASSERT_GT(error, 1e-3) << to_string(w);
    EXPECT_NEAR(estimates(mesh, w)[centre], 2 * error, 2 * error * 1e-4) << to_string(w);
  }
  // The jet is not exact on a quartic term: on a cubic it is, and its estimate is as small as the cubic is
  // nearly one in the tilted frame, where the angle's is 0.2 degrees.
  const auto cubic = [](double x, double y) { return 0.4 * x * x - 0.3 * x * y + 0.3 * x * x * y - 0.2 * y * y * y; };
  const PolygonMesh cubic_mesh = height_field(4, 0.1, cubic);
  EXPECT_LT(estimates(cubic_mesh, Weighting::jet)[centre], 1e-4);
  EXPECT_GT(estimates(cubic_mesh, Weighting::angle)[centre], 0.1);
}

TEST(NormalErrors, MaxIsEstimatedExactOnASphere) {
  // Max's weights are exact for a one-ring on a sphere; the model of an icosphere's three-ring is nearly one.
  const PolygonMesh sphere = testing::make_icosphere(3);
  const std::vector<float> max = estimates(sphere, Weighting::max);
  const std::vector<float> angle = estimates(sphere, Weighting::angle);
  double max_sum = 0, angle_sum = 0;
  for (std::size_t v = 0; v < sphere.vertex_count(); ++v) {
    max_sum += max[v];
    angle_sum += angle[v];
  }
  EXPECT_GT(angle_sum, 0);
  EXPECT_LT(max_sum, 1e-2 * angle_sum);
}

TEST(NormalErrors, ACubeCornerGetsTheConeOfItsFaces) {
  // No model across a crease: the widest angle between the corner's normal (1, 1, 1) / sqrt 3 and its faces'.
  NormalErrorReport report;
  const std::vector<float> degrees = estimates(testing::make_cube(), Weighting::angle, 1, &report);
  EXPECT_EQ(report.coned, 8u);
  EXPECT_EQ(report.modelled, 0u);
  const double expected = std::acos(1 / std::sqrt(3.0)) * 180 / std::numbers::pi;  // 54.7356...
  for (const float d : degrees) EXPECT_NEAR(d, expected, 1e-4);
}

TEST(NormalErrors, DegenerateInputIsFiniteByThePolicy) {
  // An isolated vertex and a knife edge (every face degenerate): no direction, 180. A sliver among good faces:
  // finite, within [0, 180].
  PolygonMesh mesh = testing::make_icosphere(2);
  mesh.positions.push_back({5, 5, 5});       // isolated
  const Index a = mesh.add_face({0, 0, 1});  // repeats a vertex: degenerate
  (void)a;
  mesh.positions[7] = mesh.positions[8];  // a zero-length edge or two
  NormalErrorReport report;
  const std::vector<float> degrees = estimates(mesh, Weighting::jet, 1, &report);
  for (const float d : degrees) {
    EXPECT_TRUE(std::isfinite(d));
    EXPECT_GE(d, 0);
    EXPECT_LE(d, 180);
  }
  EXPECT_EQ(degrees.back(), 180);
  EXPECT_EQ(report.undefined, 1u);
  EXPECT_EQ(report.modelled + report.coned + report.undefined, mesh.vertex_count());
  PolygonMesh knife{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {0, 3}, {0, 1, 2}};
  for (const float d : estimates(knife, Weighting::angle)) EXPECT_EQ(d, 180);
}

TEST(NormalErrors, SubnormalAndNonFinitePositionsStayFinite) {
  // An icosphere scaled into the subnormal range: the fits' power-of-two scale to the ring's extent overflowed
  // to infinity there, the points became NaN and the canonical order wrote before its array (found by scaling
  // a generated sphere by 2^-1074). Then a NaN and an infinite vertex inside rings large enough to fit. (How
  // near the unit sphere's its normals come: FileNormals.MeshesFarFromUnitSizeGetTheUnitSizesNormals.)
  const PolygonMesh sphere = testing::make_icosphere(3);
  PolygonMesh tiny = sphere, garbage = sphere;
  for (Vec3d& p : tiny.positions) p = times_power_of_two(p, -1050);
  garbage.positions[5] = {std::numeric_limits<double>::quiet_NaN(), 0, 0};
  garbage.positions[9] = {0, std::numeric_limits<double>::infinity(), 0};
  for (const PolygonMesh* mesh : {&tiny, &garbage}) {
    for (const Weighting w : all_weightings()) {
      for (const Vec3d& n : per_vertex_normals(*mesh, {w, 1})) EXPECT_TRUE(is_finite(n)) << to_string(w);
      for (const float d : estimates(*mesh, w)) {
        EXPECT_TRUE(d >= 0 && d <= 180) << to_string(w) << ": " << d;
      }
    }
  }
}

TEST(NormalErrors, TheSameBitsForAnyThreadCountAndForFloatPositions) {
  PolygonMesh bumpy = testing::make_icosphere(4);
  for (std::size_t v = 0; v < bumpy.vertex_count(); v += 3) bumpy.positions[v] = 1.03 * bumpy.positions[v];
  const std::vector<float> one = estimates(bumpy, Weighting::jet, 1);
  const std::vector<float> two = estimates(bumpy, Weighting::jet, 2);
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(float)), 0);
  // Float positions: the same estimates but for the positions' rounding.
  std::vector<Vec3f> positions;
  for (const Vec3d& p : bumpy.positions)
    positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
  const MeshView<float> mesh_f{positions, bumpy.face_offsets, bumpy.face_indices};
  std::vector<float> from_float(bumpy.vertex_count());
  per_vertex_normal_errors(mesh_f, build_vertex_corners(mesh_f), {.method = Weighting::jet, .threads = 2},
                           std::span(from_float));
  double worst = 0;
  for (std::size_t v = 0; v < one.size(); ++v) worst = std::fmax(worst, std::fabs(from_float[v] - one[v]));
  EXPECT_LT(worst, 1e-2);
}

TEST(NormalErrors, PreconditionsAreChecked) {
  const PolygonMesh cube = testing::make_cube();
  const VertexCorners adjacency = build_vertex_corners(view(cube));
  std::vector<float> short_output(3);
  EXPECT_THROW(per_vertex_normal_errors(view(cube), adjacency, {}, std::span(short_output)), std::invalid_argument);
  std::vector<float> output(cube.vertex_count());
  EXPECT_THROW(per_vertex_normal_errors(view(cube), adjacency, {.safety = 0}, std::span(output)),
               std::invalid_argument);
  EXPECT_THROW(per_vertex_normal_errors(view(cube), VertexCorners{}, {}, std::span(output)), std::invalid_argument);
}

TEST(NormalErrors, AutomaticsChoicesFromTheEstimateGiveItsNormalsBitForBit) {
  const PolygonMesh torus = surfaces::tessellate(*surfaces::make_surface("torus"),
                                                 {.kind = surfaces::Tessellation::irregular, .resolution = 32})
                                .mesh;
  const MeshView<double> mesh = view(torus);
  const VertexCorners adjacency = build_vertex_corners(mesh);
  std::vector<float> degrees(torus.vertex_count());
  std::vector<Weighting> choices(torus.vertex_count());
  per_vertex_normal_errors(mesh, adjacency, {.method = Weighting::automatic, .threads = 2}, std::span(degrees),
                           std::span(choices));
  EXPECT_EQ(degrees, estimates(torus, Weighting::automatic, 1));  // the same estimates as without the choices
  EXPECT_GE(std::set<Weighting>(choices.begin(), choices.end()).size(), 2u);  // several candidates win somewhere

  std::vector<Vec3d> chosen_here(torus.vertex_count()), given(torus.vertex_count());
  per_vertex_normals(mesh, adjacency, {Weighting::automatic, 2}, std::span(chosen_here));
  per_vertex_normals(mesh, adjacency, {Weighting::automatic, 2, choices}, std::span(given));
  EXPECT_EQ(chosen_here, given);
  std::vector<Vec3d> corners_here(torus.corner_count()), corners_given(torus.corner_count());
  per_corner_normals(mesh, adjacency, {Weighting::automatic, 30, 2}, {}, std::span(corners_here));
  per_corner_normals(mesh, adjacency, {Weighting::automatic, 30, 2, choices}, {}, std::span(corners_given));
  EXPECT_EQ(corners_here, corners_given);

  // Choices of the wrong size, for another weighting, or naming automatic itself are refused.
  const std::vector<Weighting> few(3, Weighting::jet);
  EXPECT_THROW(per_vertex_normals(mesh, adjacency, {Weighting::automatic, 1, few}, std::span(given)),
               std::invalid_argument);
  EXPECT_THROW(per_vertex_normals(mesh, {Weighting::jet, 1, choices}, std::span(given)), std::invalid_argument);
  EXPECT_THROW(per_vertex_normals(mesh, {Weighting::angle, 1, choices}, std::span(given)), std::invalid_argument);
  std::vector<Weighting> circular = choices;
  circular[7] = Weighting::automatic;
  EXPECT_THROW(
      per_corner_normals(mesh, adjacency, {Weighting::automatic, 30, 1, circular}, {}, std::span(corners_given)),
      std::invalid_argument);
  EXPECT_THROW(
      per_vertex_normal_errors(mesh, adjacency, {.method = Weighting::jet}, std::span(degrees), std::span(choices)),
      std::invalid_argument);
}

}  // namespace
}  // namespace normals
