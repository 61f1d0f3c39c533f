#include "normals/io/obj.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "normals/io/io_error.h"
#include "normals/io/mesh_file.h"
#include "test_support.h"

namespace normals::io {
namespace {

std::string error_of(const std::string& text) {
  return testing::error_message([&] { read_obj(text, "in.obj"); });
}

TEST(ObjReader, EveryFaceReferenceForm) {
  const ObjDocument d = read_obj(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
      "vt 0 0\nvt 1 0\nvt 1 1\n"
      "vn 0 0 1\n"
      "f 1 2 3\n"
      "f 1/1 2/2 3/3\n"
      "f 1//1 2//1 3//1\n"
      "f 1/1/1 3/3/1 4/2/1\n"
      "f -4 -3 -2 -1\n",
      "in.obj");
  ASSERT_EQ(d.mesh.face_count(), 5u);
  EXPECT_EQ(d.mesh.positions[2], (Vec3d{1, 1, 0}));
  EXPECT_EQ(d.mesh.face_indices, (std::vector<Index>{0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 2, 3, 0, 1, 2, 3}));
  EXPECT_EQ(d.corner_texcoords[3], 0u);
  EXPECT_EQ(d.corner_texcoords[10], 2u);
  EXPECT_EQ(d.corner_texcoords[6], no_index);
  EXPECT_EQ(d.corner_normals[6], 0u);
  EXPECT_EQ(d.corner_normals[0], no_index);
  EXPECT_EQ(d.texcoord_count, 3u);
  EXPECT_EQ(d.normals, (std::vector<Vec3d>{{0, 0, 1}}));
}

TEST(ObjReader, ContinuationsCrlfCommentsAndBlanks) {
  const ObjDocument d =
      read_obj("# a comment\r\nv 0 0 0  \r\nv 1 0 0\r\nv 0 \\\r\n 1 0\r\n\r\nf 1 2 \\\n3 # end\r\n", "in.obj");
  ASSERT_EQ(d.mesh.positions.size(), 3u);
  EXPECT_EQ(d.mesh.positions[2], (Vec3d{0, 1, 0}));
  EXPECT_EQ(d.mesh.face_indices, (std::vector<Index>{0, 1, 2}));
  // The face statement starts on line 7 (after a continued vertex and a blank line) and spans two lines.
  EXPECT_EQ(d.statements.back().line, 7u);
}

TEST(ObjReader, StrayCarriageReturnsDoNotChangeMeaningOnRewrite) {
  // Found by fuzz_obj_reader: "v\ \r\r" is a continuation whether or not its stray CR survives a rewrite.
  const ObjDocument d = read_obj(" 900\r\nv\\ \r\r\n 1 2 3\n", "in.obj");
  std::string out;
  write_obj(d, {}, out);
  const ObjDocument again = read_obj(out, "out.obj");
  EXPECT_EQ(again.mesh.positions, d.mesh.positions);
  EXPECT_EQ(d.mesh.positions, (std::vector<Vec3d>{{1, 2, 3}}));
}

TEST(ObjReader, SmoothingGroupsPerFace) {
  const ObjDocument d =
      read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\ns 1\nf 1 2 3\ns off\nf 1 2 3\ns 4\nf 1 2 3\n", "in.obj");
  EXPECT_EQ(d.face_smoothing_groups, (std::vector<std::uint32_t>{0, 1, 0, 4}));
}

TEST(ObjReader, VertexColoursAndUnknownStatementsAreKept) {
  const ObjDocument d = read_obj("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nfrobnicate 3\nf 1 2 3\n", "in.obj");
  EXPECT_EQ(d.mesh.positions[1], (Vec3d{1, 0, 0}));
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_EQ(d.warnings[0], "4: unknown statement 'frobnicate' (kept)");
}

TEST(ObjReader, FaceRepeatingAVertexIsAWarning) {
  const ObjDocument d = read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 2\n", "in.obj");
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_EQ(d.warnings[0], "4: face repeats a vertex (kept)");
  EXPECT_EQ(d.mesh.corner_count(), 4u);
}

TEST(ObjReader, BadInputNamesFileLineAndProblem) {
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
            "in.obj:4: face: vertex index 4 out of range (3 vertices)");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n"),
            "in.obj:4: face: vertex index 0 (OBJ indices start at 1)");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nf 1 2\n"), "in.obj:3: face with 2 vertices (a face needs at least 3)");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nf 1 2 -5\n"),
            "in.obj:3: face: relative vertex index -5 points before the first one");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 nan 0\n"), "in.obj:2: v: coordinate is not finite");
  EXPECT_EQ(error_of("v 0 0 inf\n"), "in.obj:1: v: coordinate is not finite");
  EXPECT_EQ(error_of("v 0 0 zero\n"), "in.obj:1: v: non-numeric token 'zero'");
  EXPECT_EQ(error_of("\n\nv 0 0\n"), "in.obj:3: v: expected 3 coordinates, got 2");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"), "in.obj:4: face: non-numeric token 'x'");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/5 2/1 3/1\n"),
            "in.obj:4: face: texture coordinate index 5 out of range (0 defined)");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//2 2//1 3//1\nvn 0 0 1\n"),
            "in.obj:4: face: normal index 2 out of range (1 defined)");
  EXPECT_EQ(error_of("s maybe\n"), "in.obj:1: s: expected a smoothing group number or 'off', got 'maybe'");
}

TEST(ObjWriter, RoundTripKeepsStatementsAndAddsNormals) {
  const std::string input =
      "# header comment\nmtllib a.mtl\no thing\nv 0.1 0 0\nv 1 0 0\nv 0 1 0.30000000000000004\nv 1 1 0\nvt 0 0\nvt 1 "
      "1\n"
      "vn 0 0 -1\ng side\nusemtl red\ns 1\nf 1/1 2/2 3/1\nf 2/2/1 4/1/1 3/2/1\nl 1 2\np 3\n";
  const ObjDocument d = read_obj(input, "in.obj");
  NormalsAttribute normals{{{0, 0, 1}, {0, 0.6, 0.8}, {1, 0, 0}, {0, 1, 0}}, {}};
  std::string out;
  write_obj(d, normals, out);
  EXPECT_EQ(out,
            "# header comment\nmtllib a.mtl\no thing\nv 0.1 0 0\nv 1 0 0\nv 0 1 0.30000000000000004\nv 1 1 0\nvt 0 "
            "0\nvt 1 1\n"
            "vn 0 0 1\nvn 0 0.6 0.8\nvn 1 0 0\nvn 0 1 0\n"
            "g side\nusemtl red\ns 1\nf 1/1/1 2/2/2 3/1/3\nf 2/2/2 4/1/4 3/2/3\nl 1 2\np 3\n");
  const ObjDocument again = read_obj(out, "out.obj");
  EXPECT_EQ(again.mesh.positions, d.mesh.positions);
  EXPECT_EQ(again.mesh.face_indices, d.mesh.face_indices);
  EXPECT_EQ(again.normals, normals.values);
  EXPECT_EQ(again.corner_texcoords, d.corner_texcoords);
  EXPECT_EQ(again.face_smoothing_groups, d.face_smoothing_groups);
}

TEST(ObjWriter, PerCornerNormalsAndVnBeforeFirstFace) {
  const ObjDocument d = read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n", "in.obj");
  NormalsAttribute normals{{{0, 0, 1}, {1, 0, 0}}, {0, 0, 0, 1, 1, 1}};
  std::string out;
  write_obj(d, normals, out);
  EXPECT_EQ(out, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nvn 1 0 0\nf 1//1 2//1 3//1\nf 2//2 4//2 3//2\n");
}

TEST(ObjWriter, MeshFromAnotherFormatUsesShortestRoundTripNumbers) {
  PolygonMesh mesh;
  mesh.positions = {{0.1, 1e-300, -2.5}, {1.0 / 3, 0, 0}, {0, 1, 0}};
  mesh.add_face({0, 1, 2});
  std::string out;
  write_obj(make_obj_document(mesh), {{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}}, {}}, out);
  EXPECT_EQ(out,
            "v 0.1 1e-300 -2.5\nv 0.3333333333333333 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\nf 1//1 2//2 3//3\n");
  EXPECT_EQ(read_obj(out, "x.obj").mesh.positions, mesh.positions);
}

}  // namespace
}  // namespace normals::io

namespace normals::io {
namespace {

// Written into another folder, the material libraries still name the same files: the bundled cube's
// `mtllib cube.mtl`, and an exporter's library whose name holds a space.
TEST(ObjWriter, MaterialLibrariesStayReachableFromAnotherFolder) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("normals_mtl_" + std::to_string(::getpid()));
  fs::create_directories(root / "in");
  fs::create_directories(root / "out" / "deeper");
  std::ofstream(root / "in" / "two materials.mtl") << "newmtl red\nKd 1 0 0\n";
  const std::string text = "mtllib two materials.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n";
  std::ofstream(root / "in" / "tri.obj") << text;
  const struct {
    fs::path input, library;
  } cases[] = {{fs::path(NORMALS_DATA_DIR) / "meshes/cube.obj", fs::path(NORMALS_DATA_DIR) / "meshes/cube.mtl"},
               {root / "in" / "tri.obj", root / "in" / "two materials.mtl"}};
  for (const auto& c : cases)
    for (const fs::path& output : {root / "out" / "a.obj", root / "out" / "deeper" / "b.obj", root / "in" / "c.obj"}) {
      SCOPED_TRACE(c.input.string() + " -> " + output.string());
      const MeshFile file = read_mesh_file(c.input.string());
      write_mesh_file(output.string(), file, FileFormat::obj, {std::vector<Vec3d>(file.mesh().vertex_count()), {}});
      const ObjDocument written = read_obj(read_file(output.string()), output.string());
      std::string name;
      for (const ObjStatement& s : written.statements) {
        const std::string_view line = written.text.substr(s.begin, s.end - s.begin);
        if (line.starts_with("mtllib ")) name = std::string(line.substr(7));
      }
      ASSERT_FALSE(name.empty());
      EXPECT_TRUE(fs::equivalent(output.parent_path() / name, c.library)) << name;
      if (output.parent_path() == c.input.parent_path()) {
        EXPECT_EQ(output.parent_path() / name, c.library);  // unchanged
      }
    }
  fs::remove_all(root);
}

TEST(ObjReader, ReportsProgressMonotonicallyToTheEnd) {
  std::string text;
  for (int i = 0; i < 200000; ++i) text += "v " + std::to_string(i) + " 0 0\n";
  text += "f 1 2 3\n";
  std::vector<std::pair<std::size_t, std::size_t>> calls;
  read_obj(text, "big.obj", [&](std::size_t done, std::size_t total) { calls.push_back({done, total}); });
  ASSERT_GE(calls.size(), 4u);  // every 65536 statements, and once at the end
  for (std::size_t i = 1; i < calls.size(); ++i) EXPECT_GE(calls[i].first, calls[i - 1].first);
  EXPECT_EQ(calls.back(), std::make_pair(text.size(), text.size()));
}

}  // namespace
}  // namespace normals::io
