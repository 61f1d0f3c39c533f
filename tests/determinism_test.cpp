#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "normals/corner_normals.h"
#include "normals/vertex_corners.h"
#include "normals/vertex_normals.h"
#include "test_support.h"

namespace normals {
namespace {

// An irregular sphere (jittered icosphere) with hard cases mixed in: a degenerate face, a knife edge, a
// vanishing area sum and an isolated vertex, so that every status occurs.
PolygonMesh mixed_mesh(int level = 5) {
  PolygonMesh mesh = testing::make_icosphere(level);
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (Vec3d& p : mesh.positions)
    p = normalized_or_zero(p + 0.03 * Vec3d{jitter(random), jitter(random), jitter(random)});
  const auto add = [&](Vec3d p) {
    mesh.positions.push_back(p);
    return static_cast<Index>(mesh.positions.size() - 1);
  };
  const Vec3d o{5, 5, 5};
  const Index a = add(o), b = add(o + Vec3d{1, 0, 0}), c = add(o + Vec3d{0, 1, 0});
  mesh.add_face({a, b, c});
  mesh.add_face({a, c, b});  // knife edge
  const Index d = add(o + Vec3d{2, 0, 0});
  mesh.add_face({a, b, d});  // collinear
  const Vec3d q{-5, 5, 5};
  const Index q0 = add(q), q1 = add(q + Vec3d{2, 0, 0}), q2 = add(q + Vec3d{0, 2, 0}), q3 = add(q + Vec3d{1, 1, 0}),
              q4 = add(q + Vec3d{1, -1, 0}), q5 = add(q + Vec3d{-1, -1, 0}), q6 = add(q + Vec3d{-1, 1, 0});
  mesh.add_face({q0, q1, q2});
  mesh.add_face({q0, q3, q4});
  mesh.add_face({q0, q5, q6});  // vanishing area sum at q0
  add({9, 9, 9});               // isolated
  mesh.add_face({0, 1, 2, 3});  // a non-planar quad over the sphere's first vertices
  return mesh;
}

using Result = testing::VertexNormalsResult;
using testing::compute_vertex_normals;

TEST(Determinism, BitIdenticalForAnyThreadCount) {
  const PolygonMesh mesh = mixed_mesh();
  ASSERT_GT(mesh.vertex_count(), 10000u);
  for (const Weighting w : all_weightings()) {
    const Result one = compute_vertex_normals(mesh, w, 1);
    for (const int threads : {2, 3, 8}) {
      const Result many = compute_vertex_normals(mesh, w, threads);
      EXPECT_EQ(std::memcmp(one.normals.data(), many.normals.data(), one.normals.size() * sizeof(Vec3d)), 0)
          << to_string(w) << " threads " << threads;
      EXPECT_EQ(one.status, many.status);
    }
  }
}

// Meshes below 2^16 faces a worker run on one thread; these have enough faces for up to five workers in the
// fused face pass and scatter, where a worker adds the terms of its share of the faces to the vertices no
// earlier share holds and hands the others over: in file order (shares mostly apart), shuffled (which keeps one
// worker), and with a tail in the last share that hands over the terms of the first faces again, between
// degenerate faces whose corners are handed over too and add nothing (also shuffled); vertex and corner normals,
// with and without an adjacency.
PolygonMesh with_handed_tail(PolygonMesh mesh) {
  for (Index f = 0; f < 2000; ++f) {  // the icosphere's triangles
    const Index a = mesh.face_indices[3 * f], b = mesh.face_indices[3 * f + 1], c = mesh.face_indices[3 * f + 2];
    mesh.add_face({a, a, b});  // a repeated corner: zero area
    mesh.add_face({a, b, c});
  }
  return mesh;
}

TEST(Determinism, BitIdenticalForAnyThreadCountOnMeshesLargeEnoughToSplit) {
  const PolygonMesh in_order = mixed_mesh(7);
  ASSERT_GT(in_order.face_count(), 5u << 16);
  const PolygonMesh shuffled = testing::shuffle(in_order, 11).mesh;
  const PolygonMesh tail = with_handed_tail(in_order);
  const PolygonMesh shuffled_tail = testing::shuffle(tail, 12).mesh;
  for (const PolygonMesh* mesh : {&in_order, &shuffled, &tail, &shuffled_tail}) {
    const VertexCorners adjacency = build_vertex_corners(view(*mesh));
    // The same adjacency without its long-span vertices: the handed corners found by reading every vertex.
    VertexCorners unlisted = build_vertex_corners(view(*mesh));
    unlisted.long_span = 0;
    unlisted.long_span_vertices = {};
    for (const Weighting w : {Weighting::uniform, Weighting::area, Weighting::angle, Weighting::max}) {
      std::vector<Vec3d> one(mesh->vertex_count()), many(mesh->vertex_count()), many_alone(mesh->vertex_count());
      std::vector<Vec3d> corners_one(mesh->corner_count()), corners_many(mesh->corner_count());
      per_vertex_normals(view(*mesh), adjacency, {w, 1}, std::span(one));
      per_corner_normals(view(*mesh), adjacency, {w, 30, 1}, {}, std::span(corners_one));
      for (const int threads : {2, 3, 8}) {
        per_vertex_normals(view(*mesh), unlisted, {w, threads}, std::span(many));
        EXPECT_EQ(std::memcmp(one.data(), many.data(), one.size() * sizeof(Vec3d)), 0)
            << to_string(w) << " unlisted, threads " << threads;
        per_vertex_normals(view(*mesh), adjacency, {w, threads}, std::span(many));
        per_vertex_normals(view(*mesh), {w, threads}, std::span(many_alone));
        per_corner_normals(view(*mesh), adjacency, {w, 30, threads}, {}, std::span(corners_many));
        EXPECT_EQ(std::memcmp(one.data(), many.data(), one.size() * sizeof(Vec3d)), 0)
            << to_string(w) << " threads " << threads;
        EXPECT_EQ(std::memcmp(one.data(), many_alone.data(), one.size() * sizeof(Vec3d)), 0)
            << to_string(w) << " without an adjacency, threads " << threads;
        EXPECT_EQ(std::memcmp(corners_one.data(), corners_many.data(), corners_one.size() * sizeof(Vec3d)), 0)
            << to_string(w) << " corners, threads " << threads;
      }
    }
  }
}

// A mesh in no spatial order large enough (2^20 faces) that, with an adjacency, every worker gathers its
// vertices' sums from stored terms instead of one worker scattering them: the same bits, degenerate faces,
// repeated corners and polygons (the careful face pass's terms) included.
TEST(Determinism, GatheredSumsAreTheScatteredOnes) {
  PolygonMesh with_polygons = with_handed_tail(testing::make_icosphere(8));
  for (Index f = 0; f < 2000; f += 2) {  // a quad and a pentagon over two neighbouring triangles' corners
    Index t[5];
    std::copy_n(with_polygons.face_indices.begin() + 3 * f, 5, t);  // copied: adding faces moves the array
    with_polygons.add_face({t[0], t[1], t[2], t[3]});
    with_polygons.add_face({t[0], t[1], t[2], t[3], t[4]});
  }
  const PolygonMesh mesh = testing::shuffle(with_polygons, 13).mesh;
  ASSERT_GE(mesh.face_count(), 1u << 20);
  const VertexCorners adjacency = build_vertex_corners(view(mesh));
  for (const Weighting w : {Weighting::uniform, Weighting::area, Weighting::angle, Weighting::max}) {
    std::vector<Vec3d> one(mesh.vertex_count()), many(mesh.vertex_count());
    std::vector<Vec3d> corners_one(mesh.corner_count()), corners_many(mesh.corner_count());
    per_vertex_normals(view(mesh), adjacency, {w, 1}, std::span(one));
    per_corner_normals(view(mesh), adjacency, {w, 30, 1}, {}, std::span(corners_one));
    for (const int threads : {2, 3}) {
      per_vertex_normals(view(mesh), adjacency, {w, threads}, std::span(many));
      per_corner_normals(view(mesh), adjacency, {w, 30, threads}, {}, std::span(corners_many));
      EXPECT_EQ(std::memcmp(one.data(), many.data(), one.size() * sizeof(Vec3d)), 0)
          << to_string(w) << " threads " << threads;
      EXPECT_EQ(std::memcmp(corners_one.data(), corners_many.data(), corners_one.size() * sizeof(Vec3d)), 0)
          << to_string(w) << " corners, threads " << threads;
    }
  }
}

// The adjacency built on several workers (each a share of the faces) is the one-thread adjacency, entry for
// entry, on a mesh with polygons, hard cases and an isolated vertex, in file order and shuffled.
TEST(Determinism, AdjacencyIsTheSameForAnyThreadCount) {
  const PolygonMesh in_order = mixed_mesh(7);
  const PolygonMesh shuffled = testing::shuffle(in_order, 11).mesh;
  for (const PolygonMesh* mesh : {&in_order, &shuffled}) {
    const VertexCorners one = build_vertex_corners(view(*mesh));
    ASSERT_GT(std::count(one.closed_ring.begin(), one.closed_ring.end(), 1), 1000);
    ASSERT_GT(std::count(one.closed_ring.begin(), one.closed_ring.end(), 0), 3);
    for (const int threads : {2, 3, 8, 0}) {
      const VertexCorners many = build_vertex_corners(view(*mesh), threads);
      EXPECT_EQ(many.offsets, one.offsets) << threads;
      EXPECT_EQ(many.corners, one.corners) << threads;
      EXPECT_EQ(many.faces, one.faces) << threads;
      EXPECT_EQ(many.closed_ring, one.closed_ring) << threads;
      EXPECT_EQ(many.long_span, one.long_span) << threads;
      EXPECT_EQ(many.long_span_vertices, one.long_span_vertices) << threads;
    }
  }
}

// The long-span vertices are those whose last face exceeds their first by more than long_span, every one of
// them, in order; a mesh in no order has too many to list.
TEST(Determinism, LongSpanVerticesAreListed) {
  const PolygonMesh in_order = with_handed_tail(mixed_mesh(7));
  const VertexCorners adjacency = build_vertex_corners(view(in_order), 2);
  ASSERT_GT(adjacency.long_span, 0u);
  std::vector<Index> expected;
  for (std::size_t v = 0; v < in_order.vertex_count(); ++v) {
    const Index begin = adjacency.offsets[v], end = adjacency.offsets[v + 1];
    if (begin != end && adjacency.faces[end - 1] - adjacency.faces[begin] > adjacency.long_span)
      expected.push_back(static_cast<Index>(v));
  }
  EXPECT_GT(expected.size(), 1000u);  // the tail's, among others
  EXPECT_EQ(std::vector<Index>(adjacency.long_span_vertices.begin(), adjacency.long_span_vertices.end()), expected);
  const VertexCorners shuffled = build_vertex_corners(view(testing::shuffle(in_order, 5).mesh), 2);
  EXPECT_EQ(shuffled.long_span, 0u);
  EXPECT_TRUE(shuffled.long_span_vertices.empty());
  // A listed vertex beyond the mesh is refused, not read.
  VertexCorners wrong = adjacency;
  wrong.long_span_vertices.push_back(static_cast<Index>(in_order.vertex_count()));
  std::vector<Vec3d> normals(in_order.vertex_count());
  EXPECT_THROW(per_vertex_normals(view(in_order), wrong, {Weighting::area, 2}, std::span(normals)),
               std::invalid_argument);
}

TEST(Determinism, EveryStatusOccursInTheMixedMesh) {
  const Result r = compute_vertex_normals(mixed_mesh(), Weighting::area, 1);
  for (const NormalStatus s :
       {NormalStatus::ok, NormalStatus::fallback, NormalStatus::undefined, NormalStatus::isolated})
    EXPECT_NE(std::find(r.status.begin(), r.status.end(), s), r.status.end()) << static_cast<int>(s);
}

TEST(Determinism, FaceAndVertexOrderChangeOnlyRounding) {
  const PolygonMesh mesh = mixed_mesh();
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const testing::Shuffled shuffled = testing::shuffle(mesh, seed);
    for (const Weighting w : all_weightings()) {
      const testing::ReorderDifference d = testing::compare_reordered(
          compute_vertex_normals(mesh, w, 1), compute_vertex_normals(shuffled.mesh, w, 2), shuffled.new_of_old);
      EXPECT_EQ(d.status_mismatches, 0u) << to_string(w) << " seed " << seed;
      EXPECT_EQ(d.zero_mismatches, 0u) << to_string(w) << " seed " << seed;
      EXPECT_LT(d.worst_angle, 1e-12) << to_string(w) << " seed " << seed;
    }
  }
}

// Four pairs of nearly opposite faces around the origin, each pair tilted by `tilt`, so that the uniform sum at
// the origin is about `tilt` times a fixed vector.
PolygonMesh nearly_cancelling_fan(double tilt) {
  PolygonMesh mesh;
  mesh.positions.push_back({0, 0, 0});
  const auto add = [&](Vec3d p) {
    mesh.positions.push_back(p);
    return static_cast<Index>(mesh.positions.size() - 1);
  };
  for (const double phi : {0.3, 1.1, 2.9, 4.0}) {
    const Vec3d u{std::cos(phi), std::sin(phi), 0};
    const Vec3d w{-std::sin(phi), std::cos(phi), 0};
    const Index a = add(u), b = add(w + Vec3d{0, 0, tilt}), c = add(w - Vec3d{0, 0, 0.5 * tilt});
    mesh.add_face({0, a, b});
    mesh.add_face({0, c, a});
  }
  return mesh;
}

TEST(Determinism, DecisionAtTheThresholdIsOrderIndependent) {
  // Bisect the tilt to where the origin's status flips between undefined and ok: there the sum lies within
  // its rounding error of the vanishing threshold, the case an order-dependent decision would get wrong.
  const auto status_at = [](double tilt) {
    return compute_vertex_normals(nearly_cancelling_fan(tilt), Weighting::uniform, 1).status[0];
  };
  double low = 0, high = 1e-6;
  ASSERT_EQ(status_at(low), NormalStatus::undefined);
  ASSERT_EQ(status_at(high), NormalStatus::ok);
  for (int i = 0; i < 200 && std::nextafter(low, high) < high; ++i) {
    const double mid = 0.5 * (low + high);
    (status_at(mid) == NormalStatus::ok ? high : low) = mid;
  }
  for (const double tilt : {low, high}) {
    const PolygonMesh mesh = nearly_cancelling_fan(tilt);
    const NormalStatus reference = compute_vertex_normals(mesh, Weighting::uniform, 1).status[0];
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      const testing::Shuffled shuffled = testing::shuffle(mesh, seed);
      EXPECT_EQ(reference, compute_vertex_normals(shuffled.mesh, Weighting::uniform, 1).status[shuffled.new_of_old[0]])
          << "seed " << seed;
    }
  }
}

}  // namespace
}  // namespace normals
