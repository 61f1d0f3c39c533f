// Analytic surfaces, their tessellations and the angular error statistics.
#include <cmath>
#include <map>
#include <numbers>

#include <gtest/gtest.h>

#include "normals/angular_error.h"
#include "normals/surfaces/tessellate.h"
#include "normals/vertex_normals.h"
#include "test_support.h"

namespace normals {
namespace {

using surfaces::Tessellation;
using testing::angle_between;
using testing::census;
using testing::EdgeCensus;
using testing::signed_volume;

surfaces::TessellatedSurface make(const std::string& name, Tessellation kind, int resolution, std::uint64_t seed = 1) {
  return surfaces::tessellate(*surfaces::make_surface(name), {.kind = kind, .resolution = resolution, .seed = seed});
}

TEST(Surfaces, ExactNormalsAgreeWithFiniteDifferencesOfTheParametrisation) {
  for (const std::string_view name : surfaces::surface_names()) {
    const auto surface = surfaces::make_surface(name);
    for (int patch = 0; patch < static_cast<int>(surface->patches().size()); ++patch) {
      int sign = 0;
      for (int i = 1; i < 10; ++i)
        for (int j = 1; j < 10; ++j) {
          const double u = i / 10.0, v = j / 10.0, h = 1e-6;
          const auto at = [&](double a, double b) { return surface->evaluate(patch, a, b).position; };
          const Vec3d du = (1 / (2 * h)) * (at(u + h, v) - at(u - h, v));
          const Vec3d dv = (1 / (2 * h)) * (at(u, v + h) - at(u, v - h));
          const Vec3d n = surface->evaluate(patch, u, v).normal;
          EXPECT_NEAR(length(n), 1, 1e-15) << name;
          const Vec3d fd = normalized_or_zero(cross(du, dv));
          const int s = dot(fd, n) > 0 ? 1 : -1;
          if (sign == 0) sign = s;
          EXPECT_EQ(s, sign) << name << " patch " << patch << ": the normal flips side within the patch";
          EXPECT_LT(angle_between(static_cast<double>(s) * fd, n), 1e-7)
              << name << " patch " << patch << " " << u << "," << v;
        }
    }
  }
}

TEST(Surfaces, TessellatedVerticesLieOnTheSurface) {
  for (const Tessellation kind : {Tessellation::uv, Tessellation::ico, Tessellation::irregular}) {
    for (const Vec3d& p : make("ellipsoid", kind, 40).mesh.positions)  // a = 1, b = 0.6, c = 0.3
      EXPECT_NEAR(p.x * p.x + p.y * p.y / 0.36 + p.z * p.z / 0.09, 1, 1e-13);
    // Axes 1, 0.8, 0.6 and e1 = e2 = 0.5: (|x|^4 + |y / 0.8|^4)^1 + |z / 0.6|^4 = 1.
    for (const Vec3d& p : make("superellipsoid", kind, 40).mesh.positions)
      EXPECT_NEAR(std::pow(p.x, 4) + std::pow(p.y / 0.8, 4) + std::pow(p.z / 0.6, 4), 1, 1e-12);
  }
  for (const Tessellation kind : {Tessellation::uv, Tessellation::irregular}) {
    for (const Vec3d& p : make("torus", kind, 40).mesh.positions)  // R = 1, r = 0.4
      EXPECT_NEAR(std::hypot(std::hypot(p.x, p.y) - 1, p.z), 0.4, 1e-14);
    for (const Vec3d& p : make("heightfield", kind, 40).mesh.positions) {
      const double expected =
          0.5 * std::exp(-(p.x * p.x + p.y * p.y) / (2 * 0.35 * 0.35)) + 0.2 * (p.x * p.x - p.y * p.y);
      EXPECT_NEAR(p.z, expected, 1e-15);
    }
  }
}

TEST(Surfaces, ClosedSurfacesAreWatertightAndFaceOutward) {
  for (const std::string_view name : surfaces::surface_names()) {
    if (name == "heightfield") continue;
    for (const Tessellation kind : {Tessellation::uv, Tessellation::ico, Tessellation::irregular}) {
      const auto surface = surfaces::make_surface(name);
      if (kind == Tessellation::ico && !surface->maps_from_sphere()) continue;
      const auto t = surfaces::tessellate(*surface, {.kind = kind, .resolution = 24});
      const EdgeCensus e = census(t.mesh);
      EXPECT_EQ(e.boundary, 0u) << name << " " << to_string(kind);
      EXPECT_EQ(e.non_manifold, 0u) << name << " " << to_string(kind);
      EXPECT_EQ(e.inconsistent, 0u) << name << " " << to_string(kind);
      EXPECT_GT(signed_volume(t.mesh), 0) << name << " " << to_string(kind);
    }
  }
  const double pi = std::numbers::pi;
  EXPECT_NEAR(signed_volume(make("sphere", Tessellation::uv, 256).mesh), 4 * pi / 3, 4 * pi / 3 * 1e-3);
  EXPECT_NEAR(signed_volume(make("torus", Tessellation::irregular, 256).mesh), 2 * pi * pi * 0.16,
              2 * pi * pi * 0.16 * 1e-3);
  EXPECT_NEAR(signed_volume(make("cylinder", Tessellation::uv, 256).mesh), pi * 0.25 * 1.5, pi * 0.25 * 1.5 * 1e-3);
}

TEST(Surfaces, CountsOfTheRegularTessellations) {
  // uv sphere at N = 8: 8 columns, 4 rows, the two pole rows collapsed: 8 * 3 + 2 vertices, 8 * 4 * 2 - 2 * 8
  // triangles (each pole cell loses the triangle that collapsed).
  const auto sphere = make("sphere", Tessellation::uv, 8);
  EXPECT_EQ(sphere.mesh.vertex_count(), 26u);
  EXPECT_EQ(sphere.mesh.face_count(), 48u);
  EXPECT_EQ(sphere.undefined_vertices, 0u);
  // The icosphere of frequency round(12 / 6) = 2: 10 f^2 + 2 vertices, 20 f^2 faces.
  const auto ico = make("sphere", Tessellation::ico, 12);
  EXPECT_EQ(ico.mesh.vertex_count(), 42u);
  EXPECT_EQ(ico.mesh.face_count(), 80u);
  // Cylinder: both rims have no exact vertex normal; cone: its rim and its apex.
  EXPECT_EQ(make("cylinder", Tessellation::uv, 12).undefined_vertices, 24u);
  EXPECT_EQ(make("cone", Tessellation::uv, 12).undefined_vertices, 13u);
  EXPECT_EQ(make("cone", Tessellation::irregular, 12).undefined_vertices, 13u);
}

TEST(Surfaces, CreaseCornersCarryTheirOwnFacesExactNormal) {
  const auto t = make("cylinder", Tessellation::uv, 12);
  for (std::size_t c = 0; c < t.mesh.corner_count(); ++c) {
    const Vec3d p = t.mesh.positions[t.mesh.face_indices[c]];
    if (t.vertex_normals[t.mesh.face_indices[c]] != Vec3d{}) continue;  // not on a rim
    const Vec3d n = t.corner_normals[c];
    // Side corners are radial, cap corners axial.
    if (n.z == 0)
      EXPECT_LT(angle_between(n, {p.x, p.y, 0}), 1e-15);
    else
      EXPECT_EQ(n, (Vec3d{0, 0, p.z > 0 ? 1.0 : -1.0}));
  }
}

TEST(Surfaces, IrregularMeshesAreReproducibleAndIrregular) {
  const auto a = make("torus", Tessellation::irregular, 32, 7);
  const auto b = make("torus", Tessellation::irregular, 32, 7);
  const auto c = make("torus", Tessellation::irregular, 32, 8);
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
  EXPECT_EQ(a.mesh.face_indices, b.mesh.face_indices);
  EXPECT_NE(a.mesh.positions, c.mesh.positions);
  const VertexCorners adjacency = build_vertex_corners(view(a.mesh));
  Index lowest = 1000, highest = 0;
  for (std::size_t v = 0; v < a.mesh.vertex_count(); ++v) {
    lowest = std::min(lowest, adjacency.offsets[v + 1] - adjacency.offsets[v]);
    highest = std::max(highest, adjacency.offsets[v + 1] - adjacency.offsets[v]);
  }
  EXPECT_LE(lowest, 4u);
  EXPECT_GE(highest, 8u);
}

TEST(Surfaces, MaxWeightsAreExactOnEverySphereTessellation) {
  // Max 1999: exact whenever a vertex's one-ring lies on a sphere, whatever its shape.
  for (const Tessellation kind : {Tessellation::uv, Tessellation::ico, Tessellation::irregular})
    for (const int resolution : {8, 24, 64}) {
      const auto t = make("sphere", kind, resolution);
      const std::vector<Vec3d> normals = per_vertex_normals(t.mesh, {Weighting::max, 1});
      const double bound = kind == Tessellation::irregular ? 1e-9 : 1e-12;
      for (std::size_t v = 0; v < normals.size(); ++v)
        ASSERT_LT(angle_between(normals[v], t.vertex_normals[v]), bound) << to_string(kind) << " " << resolution;
    }
}

TEST(Surfaces, UnknownNamesAndBadParametersAreClearErrors) {
  EXPECT_EQ(testing::error_message([] { surfaces::make_surface("blob"); }),
            "unknown surface 'blob' (known: sphere, ellipsoid, torus, cylinder, cone, heightfield, superellipsoid)");
  const std::vector<std::pair<std::string, double>> bad_name{{"radius", 2}};
  EXPECT_EQ(testing::error_message([&] { surfaces::make_surface("torus", bad_name); }),
            "torus has no parameter 'radius' (it has R, r)");
  const std::vector<std::pair<std::string, double>> fat{{"r", 1.5}};
  EXPECT_EQ(testing::error_message([&] { surfaces::make_surface("torus", fat); }),
            "torus: r must be below R (a ring torus)");
  EXPECT_EQ(testing::error_message([] { make("torus", Tessellation::ico, 16); }),
            "the ico tessellation needs a surface mapped from the sphere (sphere, ellipsoid, superellipsoid), not "
            "torus");
  const std::vector<std::pair<std::string, double>> wide{{"R", 2}};
  EXPECT_EQ(surfaces::make_surface("torus", wide)->describe(), "torus R=2 r=0.4");
}

TEST(AngularErrors, StatisticsOfAHandMadeSet) {
  const std::vector<Vec3d> estimates{{1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {1, 1, 0}, {5, 5, 5}};
  const std::vector<Vec3d> references{{2, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {0, 0, 0}};
  const AngularErrors e = angular_errors(estimates, references);
  // Measured: 0, 90 and 45 degrees; the zero estimate is missing; the zero reference is not measured.
  EXPECT_EQ(e.count, 3u);
  EXPECT_EQ(e.missing, 1u);
  EXPECT_NEAR(e.mean, 45, 1e-12);
  EXPECT_NEAR(e.rms, std::sqrt((90.0 * 90 + 45.0 * 45) / 3), 1e-12);
  EXPECT_NEAR(e.p95, 90, 1e-12);
  EXPECT_NEAR(e.max, 90, 1e-12);
  EXPECT_EQ(angle_degrees({1, 0, 0}, {-1, 1e-300, 0}), 180);
}

}  // namespace
}  // namespace normals
