// The fast path of vertex and corner normals (src/face_terms.h) against the careful one it must agree with,
// and its branch-free corner angle against the standard library.
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "geometry.h"
#include "normals/corner_normals.h"
#include "normals/face_normals.h"
#include "normals/vertex_normals.h"
#include "test_support.h"

namespace normals {
namespace {

TEST(CornerAngle, MatchesAtan2WithinFourUlpsEverywhere) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  double worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    const double s = std::fabs(unit(random)) * std::pow(10.0, 12 * unit(random));
    double c = unit(random) * std::pow(10.0, 12 * unit(random));
    if (i % 5 == 0) c = s * (1 + 1e-9 * unit(random));    // near pi/4 (the steep/flat switch)
    if (i % 7 == 0) c = -s * (1 + 1e-12 * unit(random));  // near 3 pi/4
    const double expected = std::atan2(s, c);
    const double actual = detail::corner_angle(s, c);
    worst = std::max(worst, std::fabs(actual - expected) / expected);
  }
  EXPECT_LT(worst, 4 * 0x1p-52);
  // The ends of the range and the reduction's switch points.
  EXPECT_EQ(detail::corner_angle(0, 1), 0.0);
  EXPECT_EQ(detail::corner_angle(1, 0), std::atan2(1.0, 0.0));
  EXPECT_NEAR(detail::corner_angle(0, -1), std::atan2(0.0, -1.0), 0x1p-51);
  EXPECT_NEAR(detail::corner_angle(1, 1), std::atan2(1.0, 1.0), 0x1p-53);
  EXPECT_NEAR(detail::corner_angle(1e-300, 1), 1e-300, 1e-315);
  EXPECT_NEAR(detail::corner_angle(0.41421356237309504880, 1), std::atan2(0.41421356237309504880, 1.0), 0x1p-54);
}

// Coordinates times 2^300 put every triangle outside the fast formulas' range (the careful path, with its
// exact rescaling and std::atan2), while times 2^-20 they stay inside: the two paths must agree, bit for bit
// where their arithmetic is the same (uniform: the same unit normals summed in the same order), to rounding
// elsewhere.
TEST(FastPath, AgreesWithTheCarefulPath) {
  const PolygonMesh mesh = testing::make_icosphere(3);
  PolygonMesh huge = mesh, small = mesh;
  for (Vec3d& p : huge.positions) p = 0x1p+300 * p;
  for (Vec3d& p : small.positions) p = 0x1p-20 * p;
  for (const Weighting w : all_weightings()) {
    const testing::VertexNormalsResult careful = testing::compute_vertex_normals(huge, w, 1);
    const testing::VertexNormalsResult fast = testing::compute_vertex_normals(small, w, 1);
    EXPECT_EQ(careful.status, fast.status) << to_string(w);
    double worst = 0;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      worst = std::max(worst, testing::angle_between(careful.normals[v], fast.normals[v]));
      if (w == Weighting::uniform) {
        ASSERT_EQ(careful.normals[v], fast.normals[v]) << "vertex " << v;
      }
    }
    EXPECT_LT(worst, 1e-14) << to_string(w);
  }
}

// Triangles among quads, in runs broken by polygons, with a degenerate triangle, a huge-scale triangle and a
// pentagon: every face kind of the face pass in one mesh. The vertex normals must be
// those of a gather that treats each face by itself (corner normals at crease 180 are such a gather), and
// independent of the thread count.
TEST(FastPath, MixedFaceKindsInOneMesh) {
  PolygonMesh mesh = testing::make_icosphere(2);
  PolygonMesh mixed;
  mixed.positions = mesh.positions;
  for (std::size_t f = 0; f + 1 < mesh.face_count(); f += 2) {
    const Index* a = &mesh.face_indices[mesh.face_offsets[f]];
    const Index* b = &mesh.face_indices[mesh.face_offsets[f + 1]];
    if (f % 6 == 0) {
      // Two triangles merged into a (non-planar) quad where they share an edge a1-a2 == b?-b?; else kept.
      const Index shared_free = b[0] != a[1] && b[0] != a[2] ? b[0] : (b[1] != a[1] && b[1] != a[2] ? b[1] : b[2]);
      const bool shares =
          (b[0] == a[2] || b[1] == a[2] || b[2] == a[2]) && (b[0] == a[1] || b[1] == a[1] || b[2] == a[1]);
      if (shares) {
        mixed.add_face({a[0], a[1], shared_free, a[2]});
        continue;
      }
    }
    mixed.add_face({a[0], a[1], a[2]});
    mixed.add_face({b[0], b[1], b[2]});
  }
  const Index p = static_cast<Index>(mixed.positions.size());
  mixed.positions.push_back({5, 0, 0});
  mixed.positions.push_back({6, 0, 0});
  mixed.positions.push_back({7, 0, 0});  // collinear: a degenerate triangle
  mixed.positions.push_back({0x1p+300, 0, 9});
  mixed.positions.push_back({0, 0x1p+300, 9});
  mixed.positions.push_back({0, 0, 9});
  for (int k = 0; k < 5; ++k)
    mixed.positions.push_back({std::cos(k * 1.2566370614359172), std::sin(k * 1.2566370614359172), -9});
  mixed.add_face({p, p + 1, p + 2});
  mixed.add_face({p + 3, p + 4, p + 5});
  mixed.add_face({p + 6, p + 7, p + 8, p + 9, p + 10});

  const VertexCorners adjacency = build_vertex_corners(view(mixed));
  for (const Weighting w : all_weightings()) {
    std::vector<Vec3d> one(mixed.vertex_count()), two(mixed.vertex_count()), corners(mixed.corner_count());
    const NormalsReport report = per_vertex_normals(view(mixed), adjacency, {w, 1}, std::span(one));
    per_vertex_normals(view(mixed), adjacency, {w, 2}, std::span(two));
    per_corner_normals(view(mixed), adjacency, {w, 180, 1}, {}, std::span(corners));
    EXPECT_EQ(report.degenerate_faces, 1u) << to_string(w);
    EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(Vec3d)), 0) << to_string(w);
    for (Index c = 0; c < mixed.corner_count(); ++c) {
      const Index v = mixed.face_indices[c];
      if (v >= p) continue;  // the far-away pieces are open (boundary edges end their fans)
      ASSERT_EQ(corners[c], one[v]) << to_string(w) << " corner " << c;
    }
    EXPECT_EQ(one[p + 3], (Vec3d{0, 0, 1})) << to_string(w);  // the huge triangle alone at its corner

    // Without an adjacency from the caller: the same bits, statuses and report (the degenerate triangle's
    // vertices take the careful path, for which the adjacency is then built).
    for (const int threads : {1, 2}) {
      std::vector<Vec3d> without(mixed.vertex_count());
      std::vector<NormalStatus> status_with(mixed.vertex_count()), status_without(mixed.vertex_count());
      const NormalsReport with_report =
          per_vertex_normals(view(mixed), adjacency, {w, threads}, std::span(one), std::span(status_with));
      const NormalsReport without_report =
          per_vertex_normals(view(mixed), {w, threads}, std::span(without), std::span(status_without));
      EXPECT_EQ(std::memcmp(one.data(), without.data(), one.size() * sizeof(Vec3d)), 0) << to_string(w);
      EXPECT_EQ(status_with, status_without) << to_string(w);
      EXPECT_EQ(with_report.degenerate_faces, without_report.degenerate_faces);
      EXPECT_EQ(with_report.undefined_vertices, without_report.undefined_vertices);
      EXPECT_GT(without_report.undefined_vertices, 0u) << to_string(w);  // the collinear triangle's vertices
    }
  }
}

// A sliver whose short side (2^-59.3) is lost when its far corner's edges are formed: their cross product is
// subnormal and the corner's angle from it underflows to 0, while the face, judged by its two shortest edges,
// has an area. The fast path (a corner fan of one face) and the careful path (a vertex of one face) both weigh
// the corner from that area, so the corner is ok with its face's normal in both; it was a uniform fallback in
// the careful path only (found by fuzz_mesh_normals).
TEST(FastPath, ASliversFarCornerWeighsTheSameInBothPaths) {
  PolygonMesh mesh;
  mesh.positions = {{1, -26, 0x1p-1074}, {-0x1.ap-60, 0x1p-1074, 0x1p-1074}, {0, 0, 0}};
  mesh.add_face({1, 2, 0});
  const VertexCorners adjacency = build_vertex_corners(view(mesh));
  std::vector<Vec3d> face(1);
  per_face_normals(view(mesh), std::span(face));
  for (const Weighting w : {Weighting::angle, Weighting::max}) {
    std::vector<Vec3d> vertex(3), corner(3);
    std::vector<NormalStatus> vertex_status(3), corner_status(3);
    per_vertex_normals(view(mesh), adjacency, {w, 1}, std::span(vertex), std::span(vertex_status));
    per_corner_normals(view(mesh), adjacency, {w, 180, 1}, {}, std::span(corner), nullptr, {corner_status, nullptr});
    for (Index c = 0; c < 3; ++c) {
      const Index v = mesh.face_indices[c];
      EXPECT_EQ(vertex_status[v], NormalStatus::ok) << to_string(w) << " vertex " << v;
      EXPECT_EQ(corner_status[c], NormalStatus::ok) << to_string(w) << " corner " << c;
      EXPECT_EQ(vertex[v], face[0]) << to_string(w) << " vertex " << v;
      EXPECT_EQ(corner[c], face[0]) << to_string(w) << " corner " << c;
    }
  }
}

}  // namespace
}  // namespace normals

namespace normals {
namespace {

// Two cone fans, one of valence 6 (the corner pass's fast vertex) and one of valence 24 (beyond its 16 corners:
// the general path), each closed by a base polygon. At crease 180 every corner is its vertex's normal; at crease
// 0 every corner is its face's normal, bit for bit as per_face_normals gives it, for every weighting.
TEST(FastPath, CornerFansOfLowAndHighValenceAgreeWithVertexAndFaceNormals) {
  PolygonMesh mesh;
  for (const int valence : {6, 24}) {
    const Index apex = static_cast<Index>(mesh.positions.size());
    mesh.positions.push_back({valence == 6 ? 0.0 : 5.0, 0.3, 1.0});
    std::vector<Index> base;
    for (int i = 0; i < valence; ++i) {
      const double angle = 2 * 3.141592653589793 * i / valence;
      base.push_back(static_cast<Index>(mesh.positions.size()));
      mesh.positions.push_back({(valence == 6 ? 0.0 : 5.0) + std::cos(angle), std::sin(angle), 0.1 * (i % 3)});
    }
    for (int i = 0; i < valence; ++i) mesh.add_face({apex, base[i], base[(i + 1) % valence]});
    std::vector<Index> reversed(base.rbegin(), base.rend());
    mesh.add_face(reversed);
  }
  const VertexCorners adjacency = build_vertex_corners(view(mesh));
  std::vector<Vec3d> faces(mesh.face_count());
  per_face_normals(view(mesh), std::span(faces));
  for (const Weighting w : all_weightings()) {
    std::vector<Vec3d> vertices(mesh.vertex_count()), smooth(mesh.corner_count()), sharp(mesh.corner_count());
    per_vertex_normals(view(mesh), adjacency, {w, 1}, std::span(vertices));
    per_corner_normals(view(mesh), adjacency, {w, 180, 1}, {}, std::span(smooth));
    const CornerNormalsReport report = per_corner_normals(view(mesh), adjacency, {w, 0, 1}, {}, std::span(sharp));
    EXPECT_EQ(report.split_vertices, mesh.vertex_count()) << to_string(w);
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
      for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
        ASSERT_EQ(smooth[c], vertices[mesh.face_indices[c]]) << to_string(w) << " corner " << c;
        ASSERT_EQ(sharp[c], faces[f]) << to_string(w) << " corner " << c;
      }
  }
}

}  // namespace
}  // namespace normals
