#include "normals/face_normals.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.h"

namespace normals {
namespace {

FaceNormal normal_of(const std::vector<Vec3d>& points) {
  std::vector<Index> corners(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) corners[i] = static_cast<Index>(i);
  return face_normal(std::span<const Vec3d>(points), std::span<const Index>(corners));
}

TEST(FaceNormals, RightTriangle) {
  const FaceNormal f = normal_of({{0, 0, 0}, {2, 0, 0}, {0, 3, 0}});
  EXPECT_EQ(f.normal, (Vec3d{0, 0, 1}));
  EXPECT_EQ(f.area, 3.0);
}

TEST(FaceNormals, OrientationFollowsCornerOrder) {
  const FaceNormal f = normal_of({{0, 0, 0}, {0, 3, 0}, {2, 0, 0}});
  EXPECT_EQ(f.normal, (Vec3d{0, 0, -1}));
}

TEST(FaceNormals, TiltedTriangle) {
  // (1,0,0), (0,1,0), (0,0,1): normal (1,1,1)/sqrt(3), area sqrt(3)/2.
  const FaceNormal f = normal_of({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  const double s = 1 / std::sqrt(3.0);
  EXPECT_NEAR(f.normal.x, s, 1e-16);
  EXPECT_NEAR(f.normal.y, s, 1e-16);
  EXPECT_NEAR(f.normal.z, s, 1e-16);
  EXPECT_NEAR(f.area, std::sqrt(3.0) / 2, 1e-15);
}

TEST(FaceNormals, UnitSquareQuad) {
  const FaceNormal f = normal_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  EXPECT_EQ(f.normal, (Vec3d{0, 0, 1}));
  EXPECT_EQ(f.area, 1.0);
}

TEST(FaceNormals, ConcaveLShapeKeepsItsNormal) {
  // Starting at the reflex corner, a normal from the first three points would point down.
  const FaceNormal f = normal_of({{1, 1, 0}, {1, 2, 0}, {0, 2, 0}, {0, 0, 0}, {2, 0, 0}, {2, 1, 0}});
  EXPECT_EQ(f.normal, (Vec3d{0, 0, 1}));
  EXPECT_EQ(f.area, 3.0);
}

TEST(FaceNormals, NonPlanarQuadIsNewell) {
  // Fan about p0: (1,0,0)x(1,1,1) + (1,1,1)x(0,1,0) = (0,-1,1) + (-1,0,1) = (-1,-1,2).
  const FaceNormal f = normal_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 1}, {0, 1, 0}});
  const double s = 1 / std::sqrt(6.0);
  EXPECT_NEAR(f.normal.x, -s, 1e-16);
  EXPECT_NEAR(f.normal.y, -s, 1e-16);
  EXPECT_NEAR(f.normal.z, 2 * s, 1e-16);
  EXPECT_NEAR(f.area, std::sqrt(6.0) / 2, 1e-15);
}

TEST(FaceNormals, DegenerateFacesAreZero) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::vector<Vec3d>> cases = {
      {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}},             // collinear
      {{1, 2, 3}, {1, 2, 3}, {1, 2, 3}},             // coincident
      {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}},             // two coincident corners
      {{0, 0, 0}, {1, 0, 0}},                        // two corners
      {},                                            // no corners
      {{0, 0, 0}, {1, 0, 0}, {nan, 0, 0}},           // not finite
      {{0, 0, 0}, {inf, 0, 0}, {0, 1, 0}},           // not finite
      {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}},  // collinear polygon
      {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {0, 0, 0}},  // polygon folded onto a segment
  };
  for (const auto& points : cases) {
    const FaceNormal f = normal_of(points);
    EXPECT_EQ(f.normal, Vec3d{}) << points.size() << " corners";
    EXPECT_EQ(f.area, 0.0);
  }
}

TEST(FaceNormals, ExtremeScalesNeitherOverflowNorUnderflow) {
  for (const double scale : {1e-150, 1e-300, 1e150, 1e300}) {
    const FaceNormal f = normal_of({{0, 0, 0}, {2 * scale, 0, 0}, {0, 3 * scale, 0}});
    EXPECT_EQ(f.normal, (Vec3d{0, 0, 1})) << scale;
    const FaceNormal q = normal_of({{0, 0, 0}, {scale, 0, 0}, {scale, scale, 0}, {0, scale, 0}});
    EXPECT_EQ(q.normal, (Vec3d{0, 0, 1})) << scale;
  }
  EXPECT_DOUBLE_EQ(normal_of({{0, 0, 0}, {2e150, 0, 0}, {0, 3e150, 0}}).area, 3e300);
}

TEST(FaceNormals, HugeAndSmallExtentsTogetherStayUnit) {
  // Found by fuzz_off_reader: one extent of 1.5e157 beside extents of order 1. After rescaling the edges the
  // area vector is ~1e-156, whose squared length would be subnormal.
  const FaceNormal f = normal_of({{0, 4, 25}, {1.5555555555555557e157, 0, 2}, {0.5, 0.5, 1}, {0.5, 0.5, 1}});
  EXPECT_NEAR(length(f.normal), 1.0, 1e-15);
  const FaceNormal t = normal_of({{0, 4, 25}, {1.5555555555555557e157, 0, 2}, {0.5, 0.5, 1}});
  EXPECT_NEAR(length(t.normal), 1.0, 1e-15);
  EXPECT_LT(testing::angle_between(f.normal, t.normal), 1e-15);
}

TEST(FaceNormals, FarFromTheOriginKeepsTheEdgesDigits) {
  const Vec3d offset{1e8, -1e8, 1e8};
  const FaceNormal f = normal_of({offset + Vec3d{0, 0, 0}, offset + Vec3d{1e-3, 0, 0}, offset + Vec3d{0, 0, 1e-3}});
  EXPECT_NEAR(f.normal.x, 0, 1e-6);
  EXPECT_NEAR(f.normal.y, -1, 1e-9);
  EXPECT_NEAR(f.normal.z, 0, 1e-6);
}

TEST(FaceNormals, PerFaceNormalsCountsDegenerateFaces) {
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  mesh.add_face({0, 1, 2});
  mesh.add_face({0, 1, 3});  // collinear
  mesh.add_face({0, 1, 2, 2});
  std::vector<Vec3d> normals(3);
  std::vector<double> areas(3);
  EXPECT_EQ(per_face_normals(view(mesh), std::span(normals), std::span(areas)), 1u);
  EXPECT_EQ(normals[0], (Vec3d{0, 0, 1}));
  EXPECT_EQ(normals[1], Vec3d{});
  EXPECT_EQ(normals[2], (Vec3d{0, 0, 1}));
  EXPECT_EQ(areas[0], 0.5);
  EXPECT_EQ(areas[1], 0.0);
  EXPECT_EQ(areas[2], 0.5);
}

TEST(FaceNormals, RejectsBrokenStructure) {
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.add_face({0, 1, 3});
  std::vector<Vec3d> normals(1);
  try {
    per_face_normals(view(mesh), std::span(normals));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "face normals: face 0, corner 2: vertex index 3 >= vertex count 3");
  }
  std::vector<Vec3d> wrong_size(2);
  EXPECT_THROW(per_face_normals(view(mesh), std::span(wrong_size)), std::invalid_argument);
}

// On a mesh large enough for several workers, each judges its share of the faces; whatever share holds the
// fault, the message is the serial walk's, and nothing reads past the indices: offsets raised by 1e9 from
// face 400000 on ascend until the last, so only a bound on each offset keeps the reads inside (the walk read
// past the indices there, reporting "vertex index 2400258" from beyond them).
TEST(FaceNormals, BrokenStructureIsFoundInAnyWorkersShare) {
  constexpr Index faces = 600000;
  std::vector<Index> offsets(faces + 1), indices(3 * std::size_t{faces});
  for (Index f = 0; f <= faces; ++f) offsets[f] = 3 * f;
  for (std::size_t c = 0; c < indices.size(); ++c) indices[c] = static_cast<Index>(c % 3);
  const auto message = [&](int threads) {
    try {
      check_structure(3, offsets, indices, "check", threads);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(2), "no error");
  indices[1500000] = 7;
  EXPECT_EQ(message(2), "check: face 500000, corner 0: vertex index 7 >= vertex count 3");
  EXPECT_EQ(message(1), message(2));
  indices[1500000] = 0;
  for (Index f = 400000; f < faces; ++f) offsets[f] += 1000000000;
  EXPECT_EQ(message(2), "check: face 399999: offset 1001200000 beyond the corner count 1800000");
  EXPECT_EQ(message(1), message(2));
}

}  // namespace
}  // namespace normals
