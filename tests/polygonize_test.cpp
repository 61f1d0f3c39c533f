// CGAL Mesh_3 polygonization of implicit surfaces: on the surface, closed, outward, every component.
#include "normals/implicit/polygonize.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "normals/implicit/gradient.h"
#include "test_support.h"

namespace normals::implicit {
namespace {

double diagonal(const ImplicitShape& shape) {
  return length(shape.bounds().high - shape.bounds().low);
}

// Closed, manifold, consistently oriented.
bool closed_and_consistent(const PolygonMesh& mesh) {
  const testing::EdgeCensus e = testing::census(mesh);
  return e.boundary == 0 && e.non_manifold == 0 && e.inconsistent == 0;
}

using testing::signed_volume;

TEST(Polygonize, VerticesLieOnTheSurfaceAndTheMeshIsClosedAndOutward) {
  for (const std::string name : {"sphere", "torus", "csg_union", "blobby"}) {
    const ImplicitShape shape = make_implicit_shape(name);
    const PolygonMesh mesh = polygonize(shape);
    ASSERT_GT(mesh.vertex_count(), 100u) << name;
    double worst = 0;
    for (const Vec3d& p : mesh.positions) worst = std::max(worst, std::fabs(shape.evaluate(p)));
    // Within the relative error bound (1e-6 of the bounding box's diagonal); f is a distance but for blobby.
    EXPECT_LT(worst, 1e-6 * diagonal(shape)) << name;
    EXPECT_TRUE(closed_and_consistent(mesh)) << name;
    EXPECT_GT(signed_volume(mesh), 0) << name;
  }
  const PolygonMesh sphere = polygonize(make_implicit_shape("sphere"));
  EXPECT_NEAR(signed_volume(sphere), 4 * std::numbers::pi / 3, 0.05 * 4 * std::numbers::pi / 3);
}

// Mesh_3 meshes the shape scaled to unit size: a sphere of radius 1e-17 was refined until the time budget
// ran out and one of 1e-30 gave no facet (an empty mesh). The same mesh at every power-of-two scale, scaled.
TEST(Polygonize, AnyScaleGivesTheUnitMeshScaled) {
  const auto sphere = [](double radius) { return ImplicitShape(ImplicitNode{NodeKind::sphere, {radius}, {}}); };
  const PolygonMesh unit = polygonize(sphere(1));
  ASSERT_GT(unit.face_count(), 100u);
  for (const int exponent : {-330, -100, -57, -1, 1, 57, 330}) {
    const double scale = std::ldexp(1.0, exponent);
    const PolygonMesh mesh = polygonize(sphere(scale));
    ASSERT_EQ(mesh.face_indices, unit.face_indices) << exponent;
    ASSERT_EQ(mesh.vertex_count(), unit.vertex_count()) << exponent;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      ASSERT_EQ(mesh.positions[v].x, scale * unit.positions[v].x) << exponent;
      ASSERT_EQ(mesh.positions[v].y, scale * unit.positions[v].y) << exponent;
      ASSERT_EQ(mesh.positions[v].z, scale * unit.positions[v].z) << exponent;
    }
  }
  for (const double radius : {1e-90, 1e-30, 1e-17, 1e17, 1e90}) {
    const PolygonMesh mesh = polygonize(sphere(radius));
    EXPECT_GT(mesh.face_count(), 400u) << radius;
    for (const Vec3d& p : mesh.positions) ASSERT_NEAR(length(p) / radius, 1, 1e-5) << radius;
    EXPECT_TRUE(closed_and_consistent(mesh)) << radius;
  }
}

TEST(Polygonize, EveryComponentIsMeshed) {
  // Two unit spheres 4 apart: CGAL 5.5 alone seeds one; the seed grid finds both.
  const ImplicitShape pair(ImplicitNode{
      NodeKind::unite,
      {},
      {{NodeKind::transform, {-2, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1}, {{NodeKind::sphere, {1}, {}}}},
       {NodeKind::transform, {2, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.5, 0.5, 0.5}, {{NodeKind::sphere, {1}, {}}}}}});
  const PolygonMesh mesh = polygonize(pair);
  std::size_t left = 0, right = 0;
  for (const Vec3d& p : mesh.positions) (p.x < 0 ? left : right)++;
  EXPECT_GT(left, 50u);
  EXPECT_GT(right, 50u);
  EXPECT_TRUE(closed_and_consistent(mesh));
  EXPECT_NEAR(signed_volume(mesh), 4 * std::numbers::pi / 3 * (1 + 0.125), 0.3);
  // Three blobs never reach a threshold of 5: no surface, a clear error.
  const std::vector<std::pair<std::string, double>> high{{"threshold", 5}};
  EXPECT_THROW(polygonize(make_implicit_shape("blobby", high)), std::runtime_error);
}

}  // namespace
}  // namespace normals::implicit
