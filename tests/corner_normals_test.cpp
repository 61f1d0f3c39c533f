#include "normals/corner_normals.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

#include <gtest/gtest.h>

#include "normals/face_normals.h"
#include "normals/surfaces/tessellate.h"
#include "test_support.h"

namespace normals {
namespace {

struct Corners {
  std::vector<Vec3d> normals;
  CornerNormalsReport report;
};

Corners corners(const PolygonMesh& mesh, double crease, const SharpEdgeMarks& marks = {},
                Weighting weighting = Weighting::angle, int threads = 1) {
  Corners r{std::vector<Vec3d>(mesh.corner_count()), {}};
  r.report = per_corner_normals(view(mesh), build_vertex_corners(view(mesh)), {weighting, crease, threads}, marks,
                                std::span(r.normals));
  return r;
}

std::vector<Vec3d> face_normals_of(const PolygonMesh& mesh) {
  std::vector<Vec3d> n(mesh.face_count());
  per_face_normals(view(mesh), std::span(n));
  return n;
}

std::size_t distinct(const std::vector<Vec3d>& normals) {
  std::set<std::tuple<double, double, double>> s;
  for (const Vec3d& n : normals) s.insert({n.x, n.y, n.z});
  return s.size();
}

TEST(CornerNormals, CubeKeepsItsFaces) {
  const PolygonMesh cube = testing::make_cube();
  const auto faces = face_normals_of(cube);
  for (const double crease : {0.0, 30.0, 89.0}) {
    const Corners r = corners(cube, crease);
    for (std::size_t f = 0; f < cube.face_count(); ++f)
      for (Index c = cube.face_offsets[f]; c < cube.face_offsets[f + 1]; ++c)
        EXPECT_EQ(r.normals[c], faces[f]) << crease;
    EXPECT_EQ(distinct(r.normals), 6u);  // 24 corners, each equal to one of the 6 face normals
    EXPECT_EQ(r.report.fans, 24u);
    EXPECT_EQ(r.report.split_vertices, 8u);
    EXPECT_EQ(r.report.sharp_edges, 12u);
    EXPECT_EQ(r.report.crease_edges, 12u);
  }
  // Above 90 degrees the cube is smooth: one fan per vertex, the diagonal.
  const Corners smooth = corners(cube, 91);
  EXPECT_EQ(smooth.report.fans, 8u);
  EXPECT_EQ(smooth.report.sharp_edges, 0u);
  const double s = 1 / std::sqrt(3.0);
  EXPECT_NEAR(smooth.normals[0].x, -s, 1e-15);
  EXPECT_NEAR(smooth.normals[0].y, -s, 1e-15);
  EXPECT_NEAR(smooth.normals[0].z, -s, 1e-15);
}

TEST(CornerNormals, Crease180IsTheVertexNormalBitForBit) {
  const PolygonMesh sphere = testing::make_uv_sphere(9, 14, false);
  for (const Weighting w : all_weightings()) {
    const Corners r = corners(sphere, 180, {}, w);
    const std::vector<Vec3d> vertex = per_vertex_normals(sphere, {w, 1});
    for (std::size_t c = 0; c < sphere.corner_count(); ++c)
      ASSERT_EQ(r.normals[c], vertex[sphere.face_indices[c]]) << to_string(w) << " corner " << c;
    EXPECT_EQ(r.report.fans, sphere.vertex_count());
    EXPECT_EQ(r.report.sharp_edges, 0u);
  }
}

TEST(CornerNormals, Crease180IsTheVertexNormalForTheFitAtLowValenceToo) {
  // Valence 3 and 4 (random diagonals): the quadric fit widens a whole vertex to its two-ring, the jet to its
  // three-ring; a fan holding all of the vertex's corners must do the same (found by fuzz_mesh_normals).
  const PolygonMesh mesh = surfaces::tessellate(*surfaces::make_surface("torus"),
                                                {.kind = surfaces::Tessellation::irregular, .resolution = 24})
                               .mesh;
  for (const Weighting fit : {Weighting::quadric, Weighting::jet}) {
    const Corners r = corners(mesh, 180, {}, fit);
    const std::vector<Vec3d> vertex = per_vertex_normals(mesh, {fit, 1});
    for (std::size_t c = 0; c < mesh.corner_count(); ++c)
      ASSERT_EQ(r.normals[c], vertex[mesh.face_indices[c]]) << to_string(fit) << " corner " << c;
  }
}

TEST(CornerNormals, FacesFoldedBackAreSmoothAt180AndSharpBelow) {
  // Two triangles on one edge, the second folded exactly back onto the first: their normals are opposite.
  PolygonMesh fold;
  fold.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, 2, 0}};
  fold.add_face({0, 1, 2});
  fold.add_face({1, 0, 3});
  EXPECT_EQ(corners(fold, 180).report.sharp_edges, 0u);
  EXPECT_EQ(corners(fold, 179.9).report.crease_edges, 1u);
}

TEST(CornerNormals, Crease0IsTheFaceNormal) {
  const PolygonMesh sphere = testing::make_icosphere(2);
  const auto faces = face_normals_of(sphere);
  const Corners r = corners(sphere, 0);
  for (std::size_t f = 0; f < sphere.face_count(); ++f)
    for (Index c = sphere.face_offsets[f]; c < sphere.face_offsets[f + 1]; ++c) ASSERT_EQ(r.normals[c], faces[f]);
}

TEST(CornerNormals, CylinderRimIsSharpSideIsSmooth) {
  const int segments = 16;  // side faces meet at 22.5 degrees, caps at 90
  const PolygonMesh cylinder = testing::make_capped_cylinder(segments, 2);
  const Corners r = corners(cylinder, 30);
  EXPECT_EQ(r.report.crease_edges, 2u * segments);
  EXPECT_EQ(r.report.split_vertices, 2u * segments);
  for (std::size_t f = 0; f < cylinder.face_count(); ++f) {
    for (Index c = cylinder.face_offsets[f]; c < cylinder.face_offsets[f + 1]; ++c) {
      const Vec3d p = cylinder.positions[cylinder.face_indices[c]];
      const Vec3d n = r.normals[c];
      if (f == static_cast<std::size_t>(segments)) {
        EXPECT_EQ(n, (Vec3d{0, 0, -1}));  // bottom cap, an n-gon
      } else if (f == static_cast<std::size_t>(segments) + 1) {
        EXPECT_EQ(n, (Vec3d{0, 0, 1}));
      } else {
        // Side corners: radial, by the symmetry of the two side quads at each rim vertex.
        EXPECT_LT(testing::angle_between(n, {p.x, p.y, 0}), 1e-15);
      }
    }
  }
}

TEST(CornerNormals, ConeApexIsOneFanByTransitivity) {
  // Adjacent faces at the apex meet at under 30 degrees, opposite ones at far more: a per-face comparison
  // would split the apex; the fan walk keeps it whole, with the axis as its normal.
  const PolygonMesh cone = testing::make_cone(24, 1);
  const Corners r = corners(cone, 30);
  EXPECT_EQ(r.report.sharp_edges, 0u);
  for (std::size_t f = 0; f < cone.face_count(); ++f) {
    const Vec3d n = r.normals[cone.face_offsets[f]];  // corner 0 of every face is the apex
    EXPECT_NEAR(n.x, 0, 1e-15);
    EXPECT_NEAR(n.y, 0, 1e-15);
    EXPECT_NEAR(n.z, 1, 1e-15);
  }
  // A steep cone (adjacent faces beyond the crease): every apex corner is its own fan, its face's normal.
  const PolygonMesh steep = testing::make_cone(6, 5);
  const Corners sharp = corners(steep, 30);
  const auto faces = face_normals_of(steep);
  for (std::size_t f = 0; f < steep.face_count(); ++f) EXPECT_EQ(sharp.normals[steep.face_offsets[f]], faces[f]);
}

TEST(CornerNormals, CreaseEndingInsideASmoothRegion) {
  // A flat hexagonal fan around vertex 0: one marked edge ends at 0 without cutting the fan; two split it.
  PolygonMesh mesh;
  mesh.positions.push_back({0, 0, 0});
  for (int j = 0; j < 6; ++j)
    mesh.positions.push_back({std::cos(j * std::numbers::pi / 3), std::sin(j * std::numbers::pi / 3), 0.1 * (j % 2)});
  for (Index j = 0; j < 6; ++j) mesh.add_face({0, 1 + j, 1 + (j + 1) % 6});
  const std::array<Index, 2> one[] = {{0, 1}};
  const std::array<Index, 2> two[] = {{0, 1}, {4, 0}};
  const Corners open = corners(mesh, 180, {{}, one});
  const Corners cut = corners(mesh, 180, {{}, two});
  EXPECT_EQ(open.report.marked_edges, 1u);
  EXPECT_EQ(cut.report.marked_edges, 2u);
  std::set<std::tuple<double, double, double>> at_center_open, at_center_cut;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const Vec3d a = open.normals[mesh.face_offsets[f]], b = cut.normals[mesh.face_offsets[f]];
    at_center_open.insert({a.x, a.y, a.z});
    at_center_cut.insert({b.x, b.y, b.z});
  }
  EXPECT_EQ(at_center_open.size(), 1u);
  EXPECT_EQ(at_center_cut.size(), 2u);
  // The open crease leaves the centre with its plain vertex normal.
  EXPECT_EQ(open.normals[0], per_vertex_normals(mesh, {Weighting::angle, 1})[0]);
}

TEST(CornerNormals, NonManifoldAndInconsistentEdgesAreSharp) {
  PolygonMesh fin;  // three triangles on edge 0-1, nearly coplanar pairs so only the topology makes them sharp
  fin.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0.01}, {0.5, -1, -0.01}};
  fin.add_face({0, 1, 2});
  fin.add_face({1, 0, 3});
  fin.add_face({1, 0, 4});
  const Corners r = corners(fin, 180);
  EXPECT_EQ(r.report.non_manifold_edges, 1u);
  EXPECT_EQ(r.report.boundary_edges, 6u);
  const auto faces = face_normals_of(fin);
  for (std::size_t c = 0; c < fin.corner_count(); ++c) EXPECT_EQ(r.normals[c], faces[c / 3]);

  PolygonMesh flipped;  // two triangles sharing edge 0-1 in the same direction
  flipped.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}};
  flipped.add_face({0, 1, 2});
  flipped.add_face({0, 1, 3});
  const Corners f = corners(flipped, 180);
  EXPECT_EQ(f.report.inconsistent_edges, 1u);
  EXPECT_EQ(f.normals[0], (Vec3d{0, 0, 1}));
  EXPECT_EQ(f.normals[3], (Vec3d{0, 0, -1}));
}

// Thousands of triangles on one edge: every corner at its ends is a fan of its own (the edge is non-manifold),
// each the normal of its face; the fans are found in one pass over the corners (a pass per fan over every
// corner took 22 s for 100000 such triangles).
TEST(CornerNormals, AnEdgeOfThousandsOfFacesGivesEachItsOwnFan) {
  constexpr int count = 5000;
  PolygonMesh fin;
  fin.positions = {{0, 0, 0}, {1, 0, 0}};
  for (int i = 0; i < count; ++i) {
    const double a = 2 * std::acos(-1.0) * i / count;
    fin.positions.push_back({0.5, std::cos(a), std::sin(a)});
    fin.add_face({0, 1, static_cast<Index>(2 + i)});
  }
  const Corners r = corners(fin, 30);
  EXPECT_EQ(r.report.non_manifold_edges, 1u);
  EXPECT_EQ(r.report.fans, std::size_t{3 * count});  // two ends of the edge and the tip: one fan per corner
  const auto faces = face_normals_of(fin);
  for (std::size_t c = 0; c < fin.corner_count(); ++c) ASSERT_EQ(r.normals[c], faces[c / 3]) << c;
}

// The details: every edge that is not smooth with its reason, sorted, and each corner's fan status.
TEST(CornerNormals, DetailsListTheEdgesAndStatuses) {
  PolygonMesh fin;  // the fin above plus a zero-area triangle whose fan is undefined: (5, 6, 7) collinear
  fin.positions = {{0, 0, 0},        {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0.01},
                   {0.5, -1, -0.01}, {3, 0, 0}, {4, 0, 0},   {5, 0, 0}};
  fin.add_face({0, 1, 2});
  fin.add_face({1, 0, 3});
  fin.add_face({1, 0, 4});
  fin.add_face({5, 6, 7});
  for (const int threads : {1, 2}) {
    std::vector<Vec3d> normals(fin.corner_count());
    std::vector<NormalStatus> status(fin.corner_count(), NormalStatus::isolated);
    std::vector<ClassifiedEdge> edges;
    per_corner_normals(view(fin), build_vertex_corners(view(fin)), {Weighting::angle, 180, threads}, {},
                       std::span(normals), nullptr, {std::span(status), &edges});
    const std::vector<ClassifiedEdge> expected = {{0, 1, EdgeKind::non_manifold}, {0, 2, EdgeKind::boundary},
                                                  {0, 3, EdgeKind::boundary},     {0, 4, EdgeKind::boundary},
                                                  {1, 2, EdgeKind::boundary},     {1, 3, EdgeKind::boundary},
                                                  {1, 4, EdgeKind::boundary},     {5, 6, EdgeKind::boundary},
                                                  {5, 7, EdgeKind::boundary},     {6, 7, EdgeKind::boundary}};
    EXPECT_EQ(edges, expected);
    for (std::size_t c = 0; c < 9; ++c) EXPECT_EQ(status[c], NormalStatus::ok) << c;
    for (std::size_t c = 9; c < 12; ++c) EXPECT_EQ(status[c], NormalStatus::undefined) << c;
  }
  // A crease and a mark, named as such; smooth edges are not listed.
  const PolygonMesh cube = testing::make_cube();
  const std::array<Index, 2> marked[] = {{0, 1}};
  std::vector<Vec3d> normals(cube.corner_count());
  std::vector<ClassifiedEdge> edges;
  per_corner_normals(view(cube), build_vertex_corners(view(cube)), {Weighting::angle, 30, 1}, {{}, marked},
                     std::span(normals), nullptr, {{}, &edges});
  ASSERT_EQ(edges.size(), 12u);
  std::size_t creases = 0;
  for (const ClassifiedEdge& e : edges) {
    EXPECT_LT(e.a, e.b);
    creases += e.kind == EdgeKind::crease;
  }
  EXPECT_EQ(creases, 11u);
  const bool one_marked = std::count(edges.begin(), edges.end(), ClassifiedEdge{0, 1, EdgeKind::marked}) == 1;
  EXPECT_TRUE(one_marked) << "edge 0-1 of the cube is listed as marked";
}

TEST(CornerNormals, SmoothingGroups) {
  // A strip of three quads folded slightly: groups {1, 1, 2} make only the second fold sharp; group 0 makes
  // its face flat.
  PolygonMesh strip;
  strip.positions = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0.1}, {1, 1, 0.1}, {2, 0, 0}, {2, 1, 0}, {3, 0, 0.1}, {3, 1, 0.1}};
  strip.add_face({0, 2, 3, 1});
  strip.add_face({2, 4, 5, 3});
  strip.add_face({4, 6, 7, 5});
  const std::uint32_t groups[] = {1, 1, 2};
  const Corners r = corners(strip, 180, {groups, {}});
  EXPECT_EQ(r.report.smoothing_group_edges, 1u);
  EXPECT_EQ(r.normals[1], r.normals[4]);  // corners at vertex 2 in faces 0 and 1: one fan
  const auto faces = face_normals_of(strip);
  EXPECT_EQ(r.normals[8], faces[2]);  // face 2 alone: its own normal
  const std::uint32_t off[] = {1, 0, 1};
  const Corners flat = corners(strip, 180, {off, {}});
  EXPECT_EQ(flat.report.smoothing_group_edges, 2u);
  for (Index c = 4; c < 8; ++c) EXPECT_EQ(flat.normals[c], faces[1]);
}

TEST(CornerNormals, OrderAndThreadsChangeNoDecision) {
  PolygonMesh mesh = testing::make_icosphere(4);
  for (std::size_t v = 0; v < mesh.vertex_count(); v += 7) mesh.positions[v] = 1.05 * mesh.positions[v];  // bumps
  const Index* f0 = mesh.face_indices.data();
  const Index* f9 = mesh.face_indices.data() + mesh.face_offsets[9];
  const std::array<Index, 2> marked[] = {{f0[0], f0[1]}, {f9[2], f9[1]}};
  const Corners one = corners(mesh, 8, {{}, marked}, Weighting::max, 1);
  const Corners two = corners(mesh, 8, {{}, marked}, Weighting::max, 2);
  EXPECT_EQ(std::memcmp(one.normals.data(), two.normals.data(), one.normals.size() * sizeof(Vec3d)), 0);
  ASSERT_EQ(one.report.marked_edges, 2u);
  ASSERT_GT(one.report.crease_edges, 100u);
  ASSERT_GT(one.report.split_vertices, 100u);
  for (const std::uint64_t seed : {5u, 6u}) {
    const testing::Shuffled shuffled = testing::shuffle(mesh, seed);
    const std::array<Index, 2> renamed[] = {{shuffled.new_of_old[f0[1]], shuffled.new_of_old[f0[0]]},
                                            {shuffled.new_of_old[f9[2]], shuffled.new_of_old[f9[1]]}};
    const Corners moved = corners(shuffled.mesh, 8, {{}, renamed}, Weighting::max, 2);
    EXPECT_EQ(moved.report.crease_edges, one.report.crease_edges);
    EXPECT_EQ(moved.report.fans, one.report.fans);
    EXPECT_EQ(moved.report.marked_edges, 2u);
    double worst = 0;
    for (std::size_t c = 0; c < mesh.corner_count(); ++c)
      worst = std::max(worst, testing::angle_between(one.normals[c], moved.normals[shuffled.new_corner_of_old[c]]));
    EXPECT_LT(worst, 1e-12);
  }
}

TEST(VertexCorners, ClosedRingMarksTheInteriorVerticesOfAManifold) {
  // The cube's quads: every vertex closed. One quad split in two: every vertex on the boundary.
  const PolygonMesh cube = testing::make_cube();
  EXPECT_EQ(build_vertex_corners(view(cube)).closed_ring, UninitializedVector<std::uint8_t>(8, 1));
  const PolygonMesh sheet{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {0, 3, 6}, {0, 1, 2, 0, 2, 3}};
  EXPECT_EQ(build_vertex_corners(view(sheet)).closed_ring, UninitializedVector<std::uint8_t>(4, 0));
  // Two tetrahedra sharing vertex 0: two closed rings touching there, not one.
  const PolygonMesh bowtie{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}},
                           {0, 3, 6, 9, 12, 15, 18, 21, 24},
                           {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3, 0, 5, 4, 0, 4, 6, 0, 6, 5, 4, 5, 6}};
  EXPECT_EQ(build_vertex_corners(view(bowtie)).closed_ring, (UninitializedVector<std::uint8_t>{0, 1, 1, 1, 1, 1, 1}));
  // A tetrahedron with one face turned: its three vertices see inconsistent edges, the fourth does not.
  const PolygonMesh turned{
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 3, 6, 9, 12}, {0, 1, 2, 0, 1, 3, 0, 3, 2, 1, 2, 3}};
  EXPECT_EQ(build_vertex_corners(view(turned)).closed_ring, (UninitializedVector<std::uint8_t>{0, 0, 0, 1}));
}

// Smooth closed rings are answered from the vertex sum, without looking at their edges: the same normals (bit
// for bit), report, statuses and edges as the full analysis, which an adjacency without closed_ring gets.
TEST(CornerNormals, TheSmoothRingShortcutChangesNothing) {
  PolygonMesh bumpy = testing::make_icosphere(4);
  for (std::size_t v = 0; v < bumpy.vertex_count(); v += 7) bumpy.positions[v] = 1.05 * bumpy.positions[v];
  PolygonMesh with_sliver = testing::make_uv_sphere(12, 24, true);
  with_sliver.positions[5] = with_sliver.positions[6];  // a zero-area triangle or two
  // Two faces at vertex 0 whose area terms (~1e-400) square to zero but point 135 degrees from the third's:
  // creases, not degenerate faces (found by the mesh fuzzer).
  PolygonMesh tiny_faces{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1e-200, 1e-200, 1e-200}},
                         {0, 3, 6, 9, 12},
                         {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}};
  for (const PolygonMesh* mesh : {&bumpy, &with_sliver, &tiny_faces}) {
    const VertexCorners adjacency = build_vertex_corners(view(*mesh));
    VertexCorners analysed = adjacency;
    analysed.closed_ring.clear();
    for (const Weighting w : {Weighting::uniform, Weighting::area, Weighting::angle, Weighting::max})
      for (const double crease : {0.5, 3.0, 8.0, 30.0, 120.0, 180.0})
        for (const int threads : {1, 2}) {
          const std::size_t n = mesh->corner_count();
          std::vector<Vec3d> fast(n), full(n);
          std::vector<NormalStatus> fast_status(n), full_status(n);
          std::vector<ClassifiedEdge> fast_edges, full_edges;
          const CornerNormalsReport a = per_corner_normals(view(*mesh), adjacency, {w, crease, threads}, {},
                                                           std::span(fast), nullptr, {fast_status, &fast_edges});
          const CornerNormalsReport b = per_corner_normals(view(*mesh), analysed, {w, crease, threads}, {},
                                                           std::span(full), nullptr, {full_status, &full_edges});
          const std::string what = std::string(to_string(w)) + " crease " + std::to_string(crease);
          EXPECT_EQ(std::memcmp(fast.data(), full.data(), n * sizeof(Vec3d)), 0) << what;
          EXPECT_EQ(fast_status, full_status) << what;
          EXPECT_EQ(fast_edges, full_edges) << what;
          EXPECT_EQ(a.fans, b.fans) << what;
          EXPECT_EQ(a.split_vertices, b.split_vertices) << what;
          EXPECT_EQ(a.crease_edges, b.crease_edges) << what;
          EXPECT_EQ(a.boundary_edges, b.boundary_edges) << what;
          EXPECT_EQ(a.fallback_fans, b.fallback_fans) << what;
          EXPECT_EQ(a.degenerate_faces, b.degenerate_faces) << what;
        }
  }
}

TEST(CornerNormals, IndexedOutputIsThePerCornerOneStoredOnce) {
  PolygonMesh bumpy = testing::make_icosphere(3);
  for (std::size_t v = 0; v < bumpy.vertex_count(); v += 5) bumpy.positions[v] = 1.1 * bumpy.positions[v];
  PolygonMesh cube = testing::make_cube();
  cube.positions.push_back({9, 9, 9});  // isolated: zero, its own index
  for (const PolygonMesh* mesh : {&bumpy, &cube})
    for (const double crease : {0.0, 10.0, 30.0, 180.0}) {
      const VertexCorners adjacency = build_vertex_corners(view(*mesh));
      std::vector<Vec3d> per_corner(mesh->corner_count());
      const CornerNormalsReport expected =
          per_corner_normals(view(*mesh), adjacency, {Weighting::angle, crease, 1}, {}, std::span(per_corner));
      IndexedCornerNormals<double> one, two;
      const CornerNormalsReport r1 = per_corner_normals(view(*mesh), adjacency, {Weighting::angle, crease, 1}, {}, one);
      per_corner_normals(view(*mesh), adjacency, {Weighting::angle, crease, 2}, {}, two);
      EXPECT_EQ(r1.fans, expected.fans);
      const std::size_t used = mesh->vertex_count() - expected.isolated_vertices;
      ASSERT_EQ(one.fan_normals.size(), mesh->vertex_count() + expected.fans - used) << crease;
      ASSERT_EQ(one.corner_fan.size(), mesh->corner_count());
      std::vector<bool> seen(mesh->vertex_count());
      for (std::size_t c = 0; c < mesh->corner_count(); ++c) {
        const Index v = mesh->face_indices[c];
        ASSERT_LT(one.corner_fan[c], one.fan_normals.size());
        EXPECT_EQ(std::memcmp(&one.fan_normals[one.corner_fan[c]], &per_corner[c], sizeof(Vec3d)), 0) << c;
        if (!seen[v]) {
          EXPECT_EQ(one.corner_fan[c], v) << "a vertex's first corner holds its first fan";
        }
        if (one.corner_fan[c] < mesh->vertex_count()) {
          EXPECT_EQ(one.corner_fan[c], v);
        }
        seen[v] = true;
      }
      if (mesh == &cube) {
        EXPECT_EQ(one.fan_normals.back() == Vec3d{}, crease > 90);  // isolated last when no split
      }
      EXPECT_EQ(one.corner_fan, two.corner_fan);
      EXPECT_EQ(std::memcmp(one.fan_normals.data(), two.fan_normals.data(), one.fan_normals.size() * sizeof(Vec3d)), 0);
    }
}

TEST(CornerNormals, PreconditionsAreChecked) {
  const PolygonMesh cube = testing::make_cube();
  const auto adjacency = build_vertex_corners(view(cube));
  std::vector<Vec3d> out(cube.corner_count());
  EXPECT_THROW(per_corner_normals(view(cube), adjacency, {Weighting::angle, 181, 1}, {}, std::span(out)),
               std::invalid_argument);
  const std::array<Index, 2> bad[] = {{0, 8}};
  EXPECT_THROW(per_corner_normals(view(cube), adjacency, {}, {{}, bad}, std::span(out)), std::invalid_argument);
  const std::uint32_t too_few[] = {1, 1};
  EXPECT_THROW(per_corner_normals(view(cube), adjacency, {}, {too_few, {}}, std::span(out)), std::invalid_argument);
}

// Found by the mesh fuzzer: a needle whose corner at its far tip has two edges equal to rounding, so that their
// own cross product cancels to zero. The corner still has an angle (the face has an area): the vertex normal
// is the face's, with status ok, exactly the single-corner fan's normal at crease 180.
TEST(CornerNormals, ASliverTipCountsItsAngleOnBothPaths) {
  PolygonMesh mesh;
  mesh.positions = {{1e-300, 0, 1.0408340855860843e-17},
                    {0, 0, 5.4210108624275222e-20},
                    {-6.9388939039072284e-18, -5.6843418860808015e-14, 1}};
  mesh.add_face({1, 2, 0});
  const VertexCorners adjacency = build_vertex_corners(view(mesh));
  std::vector<Vec3d> vertex(3), corner(3), face(1);
  std::vector<NormalStatus> status(3);
  per_vertex_normals(view(mesh), adjacency, {Weighting::angle, 1}, std::span(vertex), std::span(status));
  per_corner_normals(view(mesh), adjacency, {Weighting::angle, 180, 1}, {}, std::span(corner));
  per_face_normals(view(mesh), std::span(face));
  EXPECT_EQ(status[2], NormalStatus::ok);  // before: fallback, its normal an ulp away from the face's
  EXPECT_EQ(vertex[2], face[0]);
  EXPECT_EQ(corner[1], vertex[2]);
}

}  // namespace
}  // namespace normals
