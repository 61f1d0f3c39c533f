// Invariants of every weighting over real meshes from Debian's CGAL data (extracted at build time).
#include <cstring>
#include <sstream>

#include <gtest/gtest.h>

#include "normals/io/mesh_file.h"
#include "normals/vertex_normals.h"
#include "test_support.h"

namespace normals {
namespace {

std::vector<std::string> mesh_names() {
  std::vector<std::string> names;
  std::stringstream list(NORMALS_CGAL_MESHES);
  for (std::string name; std::getline(list, name, ',');) names.push_back(name);
  return names;
}

using Result = testing::VertexNormalsResult;
using testing::compute_vertex_normals;

class RealMesh : public ::testing::TestWithParam<std::string> {
 protected:
  PolygonMesh load() const { return io::read_mesh_file(std::string(NORMALS_CGAL_MESH_DIR) + "/" + GetParam()).mesh(); }
};

TEST_P(RealMesh, UnitOrFlaggedZero) {
  const PolygonMesh mesh = load();
  for (const Weighting w : all_weightings()) {
    const Result r = compute_vertex_normals(mesh, w, 2);
    std::size_t zero = 0;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      ASSERT_TRUE(is_finite(r.normals[v]));
      if (r.normals[v] == Vec3d{}) {
        ++zero;
        EXPECT_TRUE(r.status[v] == NormalStatus::undefined || r.status[v] == NormalStatus::isolated);
      } else {
        EXPECT_NEAR(length(r.normals[v]), 1.0, 1e-15);  // 5 ulp: normalization and this length's own rounding
      }
    }
    EXPECT_EQ(zero, r.report.undefined_vertices + r.report.isolated_vertices);
  }
}

TEST_P(RealMesh, ThreadCountChangesNothing) {
  const PolygonMesh mesh = load();
  for (const Weighting w : all_weightings()) {
    const Result one = compute_vertex_normals(mesh, w, 1);
    const Result two = compute_vertex_normals(mesh, w, 2);
    EXPECT_EQ(std::memcmp(one.normals.data(), two.normals.data(), one.normals.size() * sizeof(Vec3d)), 0)
        << to_string(w);
    EXPECT_EQ(one.status, two.status);
  }
}

TEST_P(RealMesh, ReorderingChangesOnlyRoundingAndNoDecision) {
  const PolygonMesh mesh = load();
  const testing::Shuffled shuffled = testing::shuffle(mesh, 42);
  for (const Weighting w : all_weightings()) {
    const testing::ReorderDifference d = testing::compare_reordered(
        compute_vertex_normals(mesh, w, 2), compute_vertex_normals(shuffled.mesh, w, 2), shuffled.new_of_old);
    EXPECT_EQ(d.status_mismatches, 0u) << to_string(w);
    EXPECT_EQ(d.zero_mismatches, 0u) << to_string(w);
    EXPECT_LT(d.worst_angle, 1e-12) << to_string(w);
  }
}

TEST_P(RealMesh, PowerOfTwoScaleAndQuarterTurnAreExact) {
  // Scaling by 2^k and rotating by 90 degrees about z are exact on the inputs, and every step of the
  // computation is covariant with them, so the normals must come out bit for bit as scaled or rotated.
  const PolygonMesh mesh = load();
  PolygonMesh scaled = mesh, turned = mesh;
  for (Vec3d& p : scaled.positions) p = 0x1p-40 * p;
  for (Vec3d& p : turned.positions) p = {-p.y, p.x, p.z};
  for (const Weighting w : all_weightings()) {
    const Result original = compute_vertex_normals(mesh, w, 2);
    const Result small = compute_vertex_normals(scaled, w, 2);
    const Result rotated = compute_vertex_normals(turned, w, 2);
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      const Vec3d n = original.normals[v];
      ASSERT_EQ(small.normals[v], n) << to_string(w) << " vertex " << v;
      ASSERT_EQ(rotated.normals[v], (Vec3d{-n.y, n.x, n.z})) << to_string(w) << " vertex " << v;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(CgalData, RealMesh, ::testing::ValuesIn(mesh_names()), [](const auto& test_info) {
  std::string name = test_info.param.substr(0, test_info.param.rfind('.'));
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
});

}  // namespace
}  // namespace normals
