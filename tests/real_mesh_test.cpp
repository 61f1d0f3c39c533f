// Invariants of every weighting over real meshes from Debian's CGAL data (extracted at build time).
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "normals/corner_normals.h"
#include "normals/face_normals.h"
#include "normals/io/mesh_file.h"
#include "normals/methods.h"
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
  // Except the fits' under rotation: their canonical orders sort by coordinates, which a rotation permutes,
  // so their sums round differently; the difference stays within the fits' conditioning (1e-10 rad). auto's
  // choices are near-tie proof (normal_errors.cpp), so it differs as its chosen fits do.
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
      const Vec3d turned_n{-n.y, n.x, n.z};
      if (is_fit(w) && rotated.normals[v] != turned_n)
        ASSERT_LT(testing::angle_between(rotated.normals[v], turned_n), 1e-10) << "vertex " << v;
      else
        ASSERT_EQ(rotated.normals[v], turned_n) << to_string(w) << " vertex " << v;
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

namespace normals {
namespace {

struct CornerResult {
  std::vector<Vec3d> normals;
  CornerNormalsReport report;
};

CornerResult corner_normals_of(const PolygonMesh& mesh, double crease, int threads = 2) {
  CornerResult r{std::vector<Vec3d>(mesh.corner_count()), {}};
  r.report = per_corner_normals(view(mesh), build_vertex_corners(view(mesh)), {Weighting::angle, crease, threads}, {},
                                std::span(r.normals));
  return r;
}

// Counted independently of the library's fan code: interior edges with exactly two consistently oriented
// faces whose normals differ by more than `crease`.
std::size_t edges_beyond(const PolygonMesh& mesh, double crease_degrees) {
  std::vector<Vec3d> faces(mesh.face_count());
  per_face_normals(view(mesh), std::span(faces));
  std::map<std::pair<Index, Index>, std::vector<std::pair<Index, bool>>> edges;  // -> (face, runs low to high)
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const Index first = mesh.face_offsets[f], size = mesh.face_offsets[f + 1] - first;
    for (Index i = 0; i < size; ++i) {
      const Index a = mesh.face_indices[first + i], b = mesh.face_indices[first + (i + 1) % size];
      if (a != b) edges[std::minmax(a, b)].push_back({static_cast<Index>(f), a < b});
    }
  }
  std::size_t count = 0;
  for (const auto& [edge, sides] : edges) {
    if (sides.size() != 2 || sides[0].second == sides[1].second) continue;
    const Vec3d na = faces[sides[0].first], nb = faces[sides[1].first];
    if (na == Vec3d{} || nb == Vec3d{}) continue;
    count += std::atan2(length(cross(na, nb)), dot(na, nb)) > crease_degrees * std::numbers::pi / 180;
  }
  return count;
}

TEST_P(RealMesh, CornerNormalsFindTheEdgesBeyondTheCrease) {
  const PolygonMesh mesh = load();
  for (const double crease : {10.0, 30.0, 60.0}) {
    const CornerResult r = corner_normals_of(mesh, crease);
    EXPECT_EQ(r.report.crease_edges, edges_beyond(mesh, crease)) << crease;
    for (const Vec3d& n : r.normals) ASSERT_TRUE(is_finite(n));
  }
}

TEST_P(RealMesh, CornerNormalsAt180AreVertexNormalsWhereNothingSplits) {
  const PolygonMesh mesh = load();
  const CornerResult r = corner_normals_of(mesh, 180);
  const std::vector<Vec3d> vertex = per_vertex_normals(mesh, {Weighting::angle, 2});
  std::size_t differing = 0;
  for (std::size_t c = 0; c < mesh.corner_count(); ++c) differing += r.normals[c] != vertex[mesh.face_indices[c]];
  if (r.report.split_vertices == 0) {
    EXPECT_EQ(differing, 0u);
    EXPECT_EQ(r.report.fans, mesh.vertex_count() - r.report.isolated_vertices);
  }
}

TEST_P(RealMesh, CornerNormalsIgnoreOrderAndThreads) {
  const PolygonMesh mesh = load();
  const CornerResult one = corner_normals_of(mesh, 30, 1);
  const CornerResult two = corner_normals_of(mesh, 30, 2);
  EXPECT_EQ(std::memcmp(one.normals.data(), two.normals.data(), one.normals.size() * sizeof(Vec3d)), 0);
  const testing::Shuffled shuffled = testing::shuffle(mesh, 9);
  const CornerResult moved = corner_normals_of(shuffled.mesh, 30);
  EXPECT_EQ(moved.report.fans, one.report.fans);
  EXPECT_EQ(moved.report.sharp_edges, one.report.sharp_edges);
  double worst = 0;
  for (std::size_t c = 0; c < mesh.corner_count(); ++c)
    if (one.normals[c] != Vec3d{})
      worst = std::max(worst, testing::angle_between(one.normals[c], moved.normals[shuffled.new_corner_of_old[c]]));
  EXPECT_LT(worst, 1e-12);
}

}  // namespace
}  // namespace normals
