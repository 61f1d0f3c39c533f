// The pipeline from a loaded file to its normals (normals/io/file_normals.h): welding by default, sharp edges
// from the file's normals across welded splits, vertex or corner normals, mapped back to the file's vertices.
#include "normals/io/file_normals.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "normals/methods.h"
#include "normals/unit_frame.h"
#include "normals/vertex_normals.h"
#include "normals/weld.h"
#include "test_support.h"

namespace normals {
namespace {

constexpr int rings = 12, segments = 24;

// A UV sphere as exporters write it: (rings + 1) x (segments + 1) vertices, the seam column (j = segments)
// and each pole row duplicated, triangles at the poles, quads elsewhere. With `split` false the same faces
// over one vertex per position (what welding should reproduce).
PolygonMesh uv_sphere(bool split) {
  const auto point = [](int i, int j) -> Vec3d {
    if (i == 0) return {0, 0, 1};
    if (i == rings) return {0, 0, -1};
    const double theta = std::numbers::pi * i / rings, phi = 2 * std::numbers::pi * (j % segments) / segments;
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
  };
  PolygonMesh mesh;
  const auto index = [&](int i, int j) -> Index {
    if (split) return static_cast<Index>(i * (segments + 1) + j);
    if (i == 0) return 0;
    if (i == rings) return static_cast<Index>(1 + (rings - 1) * segments);
    return static_cast<Index>(1 + (i - 1) * segments + j % segments);
  };
  if (split) {
    for (int i = 0; i <= rings; ++i)
      for (int j = 0; j <= segments; ++j) mesh.positions.push_back(point(i, j));
  } else {
    mesh.positions.push_back(point(0, 0));
    for (int i = 1; i < rings; ++i)
      for (int j = 0; j < segments; ++j) mesh.positions.push_back(point(i, j));
    mesh.positions.push_back(point(rings, 0));
  }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const Index a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
      if (i == 0)
        mesh.add_face({a, b, c});
      else if (i == rings - 1)
        mesh.add_face({a, b, d});
      else
        mesh.add_face({a, b, c, d});
    }
  return mesh;
}

io::MeshFile ply_file(const PolygonMesh& mesh, std::vector<Vec3d> normals = {}) {
  io::MeshFile file = io::make_mesh_file(mesh, io::FileFormat::ply);
  std::get<io::PlyDocument>(file.document).normals = std::move(normals);
  return file;
}

TEST(FileNormals, SeamSplitSphereGetsTheUnsplitSpheresNormalsOnEveryCopy) {
  const PolygonMesh split = uv_sphere(true), unsplit = uv_sphere(false);
  ASSERT_EQ(split.vertex_count(), std::size_t{(rings + 1) * (segments + 1)});
  // Where each split vertex lies in the unsplit sphere.
  const auto unsplit_vertex = [](std::size_t v) -> std::size_t {
    const int i = static_cast<int>(v) / (segments + 1), j = static_cast<int>(v) % (segments + 1);
    if (i == 0) return 0;
    if (i == rings) return 1 + (rings - 1) * segments;
    return 1 + (i - 1) * segments + j % segments;
  };
  for (const MethodInfo& method : registered_methods()) {
    SCOPED_TRACE(std::string(method.name));
    io::NormalsRequest request;
    request.method = method.weighting;
    const io::FileNormals result = io::compute_file_normals(ply_file(split), request);
    ASSERT_FALSE(result.normals.per_corner());
    EXPECT_EQ(result.report.welded_vertices, std::size_t{2 * segments + (rings - 1)});  // poles and seam
    const std::vector<Vec3d> truth = per_vertex_normals(unsplit, {method.weighting});
    for (std::size_t v = 0; v < split.vertex_count(); ++v)
      ASSERT_LT(testing::angle_between(result.normals.values[v], truth[unsplit_vertex(v)]), 1e-12) << "vertex " << v;

    // Welding off: today's result, the seam's copies apart.
    request.weld.reset();
    const io::FileNormals apart = io::compute_file_normals(ply_file(split), request);
    const std::vector<Vec3d> plain = per_vertex_normals(split, {method.weighting});
    EXPECT_EQ(apart.normals.values, plain);
    const std::size_t seam_copy = 5 * (segments + 1) + segments, seam_first = 5 * (segments + 1);
    EXPECT_GT(testing::angle_between(apart.normals.values[seam_copy], apart.normals.values[seam_first]), 1e-3);
  }
}

// Areas leave the double range for edges beyond about 2^+-500 (they became 0 or infinite, and `area` and `max`
// fell back to `uniform`, 0.3-0.5 degrees off on this sphere), volumes beyond 2^+-340: a mesh that far from unit
// size is computed moved to it, the same normals bit for bit when the move is an exact power of two.
TEST(FileNormals, MeshesFarFromUnitSizeGetTheUnitSizesNormals) {
  const PolygonMesh unit = testing::make_icosphere(3);
  PolygonMesh flipped = unit;
  std::swap(flipped.face_indices[0], flipped.face_indices[1]);
  struct Move {
    int exponent;
    double offset;     // along (1, 1, 1), in units of the scaled radius
    double tolerance;  // radians: 0 where only a power of two moves the positions and they keep every bit
  };
  for (const Move move : {Move{-1050, 0, 1e-5}, Move{-520, 0, 0}, Move{520, 0, 0}, Move{1000, 0, 0},
                          Move{-600, 1024, 1e-10}, Move{700, 1024, 1e-10}}) {
    SCOPED_TRACE("2^" + std::to_string(move.exponent) + ", offset " + std::to_string(move.offset));
    PolygonMesh far = flipped;
    for (Vec3d& p : far.positions) p = times_power_of_two(p + Vec3d{1, 1, 1} * move.offset, move.exponent);
    for (const MethodInfo& method : registered_methods()) {
      SCOPED_TRACE(std::string(method.name));
      io::NormalsRequest request;
      request.method = method.weighting;
      request.orient = true;  // outward by the sign of a volume, which overflowed or underflowed too
      const std::vector<Vec3d> truth = per_vertex_normals(unit, {method.weighting, 1});
      const io::FileNormals result = io::compute_file_normals(ply_file(far), request);
      ASSERT_EQ(result.report.flipped_faces, 1u);
      for (std::size_t v = 0; v < unit.vertex_count(); ++v) {
        if (move.tolerance == 0) {
          ASSERT_EQ(result.normals.values[v], truth[v]) << "vertex " << v;
        } else {
          ASSERT_LT(testing::angle_between(result.normals.values[v], truth[v]), move.tolerance) << "vertex " << v;
        }
      }
    }
  }
}

TEST(UnitFrame, OnlyFarFromUnitSizeAndExactPowersOfTwo) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), top = std::numeric_limits<double>::max();
  EXPECT_FALSE(unit_frame_of(std::vector<Vec3d>{{0, 0, 0}, {0x1p+200, 0, 0}}));        // half-extent 2^199: inside
  EXPECT_FALSE(unit_frame_of(std::vector<Vec3d>{{5, 5, 5}, {5, 5, 5}, {nan, 0, 0}}));  // no extent
  EXPECT_FALSE(unit_frame_of(std::vector<Vec3d>{}));
  const std::optional<UnitFrame> small = unit_frame_of(std::vector<Vec3d>{{0, 0, 0}, {0, 0x1p-300, 0}, {nan, 1, 1}});
  ASSERT_TRUE(small);
  EXPECT_EQ(small->exponent, 300);  // half-extent 2^-301 into [0.5, 1)
  EXPECT_EQ(small->centre, (Vec3d{0, 0x1p-301, 0}));
  // A box across the whole double range: its extent overflows, its half-extent does not.
  std::vector<Vec3d> whole{{-top, 0, 0}, {top, 1, 0}};
  const std::optional<UnitFrame> frame = unit_frame_of(whole);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->exponent, -1024);
  move_to_frame(whole, *frame);
  EXPECT_EQ(whole[0].x, -top * 0x1p-1024);
  EXPECT_EQ(whole[1].x, top * 0x1p-1024);
}

// The details (statuses and edges that are not smooth) in the file's vertex indices, the same whether the
// normals are vertex normals (no crease) or corner normals (a crease nothing exceeds).
TEST(FileNormals, DetailsNameTheFilesVerticesOnBothPaths) {
  PolygonMesh open = uv_sphere(true);  // without the north cap's ring of triangles, and with a vertex of no face
  PolygonMesh mesh;
  mesh.positions = open.positions;
  mesh.positions.push_back({5, 5, 5});
  for (std::size_t f = segments; f < open.face_count(); ++f)
    mesh.add_face(
        std::span(open.face_indices).subspan(open.face_offsets[f], open.face_offsets[f + 1] - open.face_offsets[f]));
  std::vector<ClassifiedEdge> rim;  // row 1, its seam copy (j = segments) welded to j = 0
  for (Index j = 0; j + 1 < segments; ++j) rim.push_back({segments + 1 + j, segments + 2 + j, EdgeKind::boundary});
  rim.insert(rim.begin() + 1, {segments + 1, 2 * segments, EdgeKind::boundary});
  for (const std::optional<double> crease : {std::optional<double>(), std::optional<double>(60.0)}) {
    io::NormalsRequest request;
    request.crease_degrees = crease;
    request.details = true;
    const io::FileNormals result = io::compute_file_normals(ply_file(mesh), request);
    ASSERT_EQ(result.report.per_corner, crease.has_value());
    EXPECT_EQ(result.details.edges, rim);
    ASSERT_EQ(result.details.vertex_status.size(), mesh.vertex_count());
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      // The north pole's copies, the south pole's last copy (the triangles there use j < segments), the extra.
      const bool unused = v <= std::size_t{segments} || v + 2 >= mesh.vertex_count();
      EXPECT_EQ(result.details.vertex_status[v], unused ? NormalStatus::isolated : NormalStatus::ok) << v;
    }
  }
  const io::FileNormals plain = io::compute_file_normals(ply_file(mesh), {});
  EXPECT_TRUE(plain.details.edges.empty() && plain.details.vertex_status.empty());
}

// A glTF-style hard-edged cube: 24 vertices, four per face, each carrying its face's normal.
TEST(FileNormals, HardEdgedCubeKeepsItsSixFaceNormals) {
  PolygonMesh cube;
  std::vector<Vec3d> normals;
  for (int axis = 0; axis < 3; ++axis)
    for (const double side : {-1.0, 1.0}) {
      Vec3d n{};
      n[axis] = side;
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      const Index first = static_cast<Index>(cube.positions.size());
      for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        Vec3d p = n;
        p[u] = a;
        p[w] = b * side;  // counter-clockwise seen from outside
        cube.positions.push_back(p);
        normals.push_back(n);
      }
      cube.add_face({first, first + 1, first + 2, first + 3});
    }
  const io::FileNormals result = io::compute_file_normals(ply_file(cube, normals), {});
  EXPECT_EQ(result.report.welded_vertices, 16u);
  EXPECT_EQ(result.report.normal_split_edges, 12u);
  ASSERT_FALSE(result.normals.per_corner());  // every file vertex has one normal: the file keeps its 24
  EXPECT_EQ(result.normals.values, normals);

  // The same cube without normals of its own is one smooth surface once welded.
  const io::FileNormals smooth = io::compute_file_normals(ply_file(cube), {});
  ASSERT_FALSE(smooth.normals.per_corner());
  const double third = 1 / std::sqrt(3.0);
  for (std::size_t v = 0; v < 24; ++v)
    EXPECT_LT(testing::angle_between(smooth.normals.values[v], cube.positions[v] * third), 1e-15);

  // Split normals that agree (a UV seam) leave the edge smooth; --ignore-normal-splits ignores them all.
  io::NormalsRequest ignore;
  ignore.sharp_from_normals = io::SharpFromNormals::off;
  EXPECT_EQ(io::compute_file_normals(ply_file(cube, normals), ignore).normals.values, smooth.normals.values);
}

TEST(FileNormals, SharpEdgesListedInFileIndicesFollowTheWeld) {
  // Two triangles folded at x = 1 with the fold split; the user marks the fold by the second copy's indices.
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, 0, 0}, {2, 0, 1}, {1, 1, 0}};
  mesh.add_face({0, 1, 2});
  mesh.add_face({3, 4, 5});
  io::NormalsRequest request;
  request.sharp_edges = {{3, 5}};
  const io::FileNormals result = io::compute_file_normals(ply_file(mesh), request);
  // Sharp: each face keeps its own normal, so every file vertex has one, and they are written per vertex.
  ASSERT_FALSE(result.normals.per_corner());
  EXPECT_EQ(result.report.corners.marked_edges, 1u);
  EXPECT_EQ(result.normals.values[1], (Vec3d{0, 0, 1}));
  EXPECT_LT(testing::angle_between(result.normals.values[3], {-1, 0, 1}), 1e-15);
  EXPECT_EQ(result.report.listed_non_edges, 0u);
  // The same fold by the first copy's indices (welded: the same edge) and by mixed copies is an edge; the
  // pairs no face joins (1-based indices: 4 and 6 are 3 and 5 plus one) are counted, the first named.
  request.sharp_edges = {{1, 2}, {2, 3}, {0, 4}, {4, 5}, {5, 5}, {0, 4}};
  const io::FileNormals listed = io::compute_file_normals(ply_file(mesh), request);
  EXPECT_EQ(listed.report.listed_non_edges, 3u);
  EXPECT_EQ(listed.report.first_listed_non_edge, (std::array<Index, 2>{0, 4}));
  request.sharp_edges = {{3, 6}};
  EXPECT_THROW(io::compute_file_normals(ply_file(mesh), request), std::invalid_argument);
}

TEST(FileNormals, ClosedSurfacesAreNotWeldedAtPointsTheyShare) {
  // Two closed tetrahedra touching at one point, each with its own copy of it: no open edge, so no seam to
  // weld, and each keeps its own normal there.
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  for (const Index base : {0u, 4u}) {
    mesh.add_face({base, base + 2, base + 1});
    mesh.add_face({base, base + 1, base + 3});
    mesh.add_face({base, base + 3, base + 2});
    mesh.add_face({base + 1, base + 2, base + 3});
  }
  EXPECT_TRUE(every_edge_paired(mesh));
  const io::FileNormals result = io::compute_file_normals(ply_file(mesh), {});
  EXPECT_EQ(result.report.welded_vertices, 0u);
  EXPECT_EQ(result.normals.values, per_vertex_normals(mesh));
  EXPECT_LT(testing::angle_between(result.normals.values[0], Vec3d{-1, -1, -1}), 1e-15);
  // One face removed leaves open edges: the shared point is welded.
  PolygonMesh open = mesh;
  open.face_offsets.pop_back();
  open.face_indices.resize(open.face_indices.size() - 3);
  EXPECT_FALSE(every_edge_paired(open));
  EXPECT_EQ(io::compute_file_normals(ply_file(open), {}).report.welded_vertices, 1u);
  // A reversed face leaves its edges unpaired too.
  PolygonMesh flipped = mesh;
  std::swap(flipped.face_indices[1], flipped.face_indices[2]);
  EXPECT_FALSE(every_edge_paired(flipped));
}

// Large enough for several workers, whose shares hold the two sides of many edges: the same answer for any count.
TEST(FileNormals, EdgePairingIsTheSameForAnyThreadCount) {
  const PolygonMesh closed = testing::make_icosphere(7);
  PolygonMesh open = closed;
  open.face_offsets.pop_back();
  open.face_indices.resize(open.face_indices.size() - 3);
  for (const int threads : {1, 2, 8}) {
    EXPECT_TRUE(every_edge_paired(closed, threads)) << threads;
    EXPECT_FALSE(every_edge_paired(open, threads)) << threads;
  }
}

// Triangles are summed in runs, other faces corner by corner: a closed square pyramid with its quad base
// between the triangles, then open (a triangle gone), then the quad reversed.
TEST(FileNormals, EdgePairingOverTriangleRunsAndPolygons) {
  PolygonMesh pyramid;
  pyramid.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}};
  pyramid.add_face({0, 1, 4});
  pyramid.add_face({1, 2, 4});
  pyramid.add_face({0, 3, 2, 1});
  pyramid.add_face({2, 3, 4});
  pyramid.add_face({3, 0, 4});
  EXPECT_TRUE(every_edge_paired(pyramid));
  PolygonMesh open;
  open.positions = pyramid.positions;
  open.add_face({0, 1, 4});
  open.add_face({0, 3, 2, 1});
  open.add_face({2, 3, 4});
  open.add_face({3, 0, 4});
  EXPECT_FALSE(every_edge_paired(open));
  PolygonMesh reversed = pyramid;
  std::swap(reversed.face_indices[7], reversed.face_indices[9]);  // the quad 0 1 2 3: its edges one way round
  EXPECT_FALSE(every_edge_paired(reversed));
}

TEST(FileNormals, CornerNormalsGroupedByVertex) {
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {5, 5, 5}};  // vertex 4: no corner
  mesh.add_face({0, 1, 2});
  mesh.add_face({1, 3, 2});
  const Vec3d z{0, 0, 1}, x{1, 0, 0}, y{0, 1, 0};
  // Three values, every vertex's corners on one of them: per vertex.
  const io::NormalsAttribute same = io::group_by_vertex(mesh, {{x, z, y}, {1, 1, 1, 1, 1, 1}});
  EXPECT_FALSE(same.per_corner());
  EXPECT_EQ(same.values, (std::vector<Vec3d>{z, z, z, z, {}}));
  // Vertex 1's second corner (corner 3) and vertex 2's (corner 5) use other values: one more each after the
  // vertices, in corner order.
  const io::NormalsAttribute split = io::group_by_vertex(mesh, {{z, x, y}, {0, 0, 1, 1, 0, 2}});
  EXPECT_EQ(split.values, (std::vector<Vec3d>{z, z, x, z, {}, x, y}));
  EXPECT_EQ(split.corner_values, (std::vector<Index>{0, 1, 2, 5, 3, 6}));
  // By index, not by value: two equal values at one vertex stay two.
  EXPECT_EQ(io::group_by_vertex(mesh, {{z, z}, {0, 0, 0, 1, 0, 0}}).values.size(), 6u);
  EXPECT_THROW(io::group_by_vertex(mesh, {{z}, {0, 0, 0}}), std::invalid_argument);
  EXPECT_THROW(io::group_by_vertex(mesh, {{z}, {0, 0, 0, 0, 0, 1}}), std::invalid_argument);
}

TEST(Methods, RegistryNamesEveryWeightingOnce) {
  EXPECT_EQ(method_names(), "uniform, area, angle, max, quadric, jet, auto");
  for (const MethodInfo& m : registered_methods()) {
    EXPECT_EQ(find_method(m.name), &m);
    EXPECT_EQ(to_string(m.weighting), m.name);
    EXPECT_FALSE(m.summary.empty());
  }
  EXPECT_EQ(registered_methods().size(), all_weightings().size());
  EXPECT_EQ(find_method("cubic"), nullptr);
  EXPECT_THROW(parse_method("cubic"), std::invalid_argument);
  EXPECT_EQ(unknown_method_message("cubic"),
            "unknown method 'cubic' (known: uniform, area, angle, max, quadric, jet, auto)");
}

}  // namespace
}  // namespace normals
