#include "normals/io/obj.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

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

// What the document need not hold is not held: corner references that repeat each corner's vertex (f v//v)
// and the groups of a file with no `s`; the file's normals read back the same either way.
TEST(ObjReader, NormalsByVertexAndNoSmoothingGroupsAreNotHeldPerCorner) {
  const std::string positions = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\nvn 0 0 1\nvn 0 0 -1\nvn 1 0 0\nvn 0 1 0\n";
  const ObjDocument by_vertex = read_obj(positions + "f 1//1 2//2 3//3\nf 2//2 4//4 3//3\n", "in.obj");
  EXPECT_TRUE(by_vertex.normals_by_vertex);
  EXPECT_TRUE(by_vertex.corner_normals.empty());
  EXPECT_TRUE(by_vertex.face_smoothing_groups.empty());
  io::MeshFile file;
  file.format = io::FileFormat::obj;
  file.document = by_vertex;
  const std::optional<NormalsAttribute> own = io::file_normals(file);
  ASSERT_TRUE(own.has_value());
  EXPECT_EQ(own->values, by_vertex.normals);
  EXPECT_EQ(own->corner_values, by_vertex.mesh.face_indices);  // per corner, as the file writes them
  // Kept where asked (--keep-existing): every corner its vertex's own normal.
  const NormalsAttribute computed{std::vector<Vec3d>(4, Vec3d{1, 0, 0}), {}};
  const io::KeptNormals kept = io::keep_existing_normals(file, computed);
  EXPECT_EQ(kept.kept, 6u);
  EXPECT_EQ(per_corner_values(by_vertex.mesh, kept.normals),
            (std::vector<Vec3d>{{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, 0, -1}, {0, 1, 0}, {1, 0, 0}}));
  // Any corner referring to another vn, or none, keeps the references; an `s` keeps the groups.
  const ObjDocument other = read_obj(positions + "f 1//1 2//2 3//3\nf 2//2 4//4 3//1\n", "in.obj");
  EXPECT_FALSE(other.normals_by_vertex);
  EXPECT_EQ(other.corner_normals, (std::vector<Index>{0, 1, 2, 1, 3, 0}));
  const ObjDocument partly = read_obj(positions + "s 1\nf 1//1 2//2 3//3\nf 2 4 3\n", "in.obj");
  EXPECT_FALSE(partly.normals_by_vertex);
  EXPECT_EQ(partly.face_smoothing_groups, (std::vector<std::uint32_t>{1, 1}));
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

// A non-finite normal (exporters write them for degenerate faces; MSVC's as -nan(ind)) refused the whole file,
// the file a user most needs new normals for: it is one the file lacks, as in a PLY, named once. A position
// is still refused.
TEST(ObjReader, NonFiniteNormalsAreMissingNotAnError) {
  const std::string text =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn nan nan nan\nvn 0 0 1\nvn -nan(ind) 0 inf\nvn 0 0 0\n"
      "f 1//1 2//2 3//1\nf 2//3 4//4 3//2\n";
  const ObjDocument d = read_obj(text, "in.obj");
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_EQ(d.warnings[0], "5: vn: not finite (taken as missing: computed where used)");
  ASSERT_EQ(d.normals.size(), 4u);
  EXPECT_TRUE(std::isnan(d.normals[2].x));
  EXPECT_EQ(d.normals[2].z, std::numeric_limits<double>::infinity());

  // Kept, only the usable ones stay: corners 1, 5 and 6 keep vn 2 (the only usable value, now the first);
  // the others (NaN, infinite, zero) get the computed normal, (0, 0, 1) for this flat mesh.
  MeshFile file;
  file.format = FileFormat::obj;
  file.document = d;
  const NormalsAttribute computed{{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}}, {}};
  const KeptNormals kept = keep_existing_normals(file, computed);
  EXPECT_EQ(kept.kept, 2u);
  EXPECT_EQ(kept.computed, 4u);
  ASSERT_EQ(kept.normals.corner_values.size(), 6u);
  EXPECT_EQ(kept.normals.corner_values[1], 0u);
  EXPECT_EQ(kept.normals.corner_values[5], 0u);
  for (const Vec3d& n : kept.normals.values) EXPECT_EQ(n, (Vec3d{0, 0, 1}));
  EXPECT_EQ(error_of("v 0 0 0\nv nan 0 0\n"), "in.obj:2: v: coordinate is not finite");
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

// Consecutive v, vt, vn and f statements are one entry each (a run); others, and a blank line, break a run.
TEST(ObjReader, ConsecutiveStatementsOfAKindAreOneRun) {
  const std::string text = "v 0 0 0\nv 1 0 \\\n 0\nv 0 1 0\nvt 0.5 \\\n 0.25\nvn 0 0 1\nf 1 2 3\nf 3 2 1\n\nf 1 3 2\n";
  const ObjDocument d = read_obj(text, "in.obj");
  ASSERT_EQ(d.statements.size(), 6u);
  const auto expect = [&](std::size_t k, ObjStatementKind kind, std::uint32_t line, std::uint32_t count,
                          std::string_view raw) {
    const ObjStatement& s = d.statements[k];
    EXPECT_EQ(s.kind, kind) << k;
    EXPECT_EQ(s.line, line) << k;
    EXPECT_EQ(s.count, count) << k;
    EXPECT_EQ(d.text.substr(s.begin, s.end - s.begin), raw) << k;
  };
  expect(0, ObjStatementKind::vertex, 1, 3, "v 0 0 0\nv 1 0 \\\n 0\nv 0 1 0");
  expect(1, ObjStatementKind::texcoord, 5, 1, "vt 0.5 \\\n 0.25");
  expect(2, ObjStatementKind::normal, 7, 1, "vn 0 0 1");
  expect(3, ObjStatementKind::face, 8, 2, "f 1 2 3\nf 3 2 1");
  expect(4, ObjStatementKind::other, 10, 1, "");
  expect(5, ObjStatementKind::face, 11, 1, "f 1 3 2");
  std::vector<std::tuple<std::string, std::string, std::uint32_t>> lines;
  for_each_statement(d, d.statements[0], [&](const ObjLine& line) {
    lines.emplace_back(std::string(line.raw), std::string(line.content), line.line);
  });
  EXPECT_EQ(lines, (std::vector<std::tuple<std::string, std::string, std::uint32_t>>{
                       {"v 0 0 0", "v 0 0 0", 1}, {"v 1 0 \\\n 0", "v 1 0   0", 2}, {"v 0 1 0", "v 0 1 0", 4}}));
}

// A range error in the middle of a run of faces names that face's own line.
TEST(ObjReader, RangeErrorInARunOfFacesNamesItsLine) {
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 \\\n 2 3\nf 3 2 1\nf 1 2 7\nf 1 2 3\n"),
            "in.obj:8: face: vertex index 7 out of range (3 vertices)");
}

// Runs are written back statement by statement: continuations kept, CRLF line ends made LF.
TEST(ObjWriter, RunsAreWrittenLineByLineWithCrlfMadeLf) {
  const ObjDocument lf = read_obj("v 0 0 0\nv 1 0 \\\n 0\nv 0 1 0\nvt 1 1\nf 1 2 3", "in.obj");
  const ObjDocument crlf = read_obj("v 0 0 0\r\nv 1 0 \\\r\n 0\r\nv 0 1 0  \r\nvt 1 1\r\nf 1 2 3\r\n", "in.obj");
  std::string a, b;
  write_obj(lf, {}, a);
  write_obj(crlf, {}, b);
  EXPECT_EQ(a, "v 0 0 0\nv 1 0 \\\n 0\nv 0 1 0\nvt 1 1\nf 1 2 3\n");
  EXPECT_EQ(b, "v 0 0 0\nv 1 0 \\\r\n 0\nv 0 1 0  \nvt 1 1\nf 1 2 3\n");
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

// About `bytes` of text with every statement kind: relative indices of all three attributes, smoothing groups,
// comments, unknown statements, CRLF, faces repeating a vertex (by absolute and by relative indices) and
// continuation lines all through, so that the cuts between parts meet each of them.
std::string varied_obj_text(std::size_t bytes) {
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n";
  for (int i = 0; text.size() < bytes; ++i) {
    text += "v " + std::to_string(i) + " 0.5 \\\n -1.25\r\n";
    text += "vt 0.5 0.25\nvn 0 1 0 # a normal\n";
    if (i % 7 == 0) text += "s " + std::to_string(i % 5) + "\n";
    if (i % 23 == 0) text += "s off\n";
    text += "f -1/-1/-1 -2/-2/-2 \\\n -3/-1/-2\n";
    text += "f 1//1 2//1 3//1\n";
    if (i % 11 == 0) text += "frobnicate\n";
    if (i % 13 == 0) text += "f 1 2 3 1\n";
    if (i % 17 == 0) text += "f -1 -2 -1\n";
  }
  return text;
}

void expect_same_document(const ObjDocument& a, const ObjDocument& b) {
  ASSERT_EQ(a.statements.size(), b.statements.size());
  for (std::size_t k = 0; k < a.statements.size(); ++k) {
    const ObjStatement &s = a.statements[k], &t = b.statements[k];
    ASSERT_TRUE(s.kind == t.kind && s.line == t.line && s.count == t.count && s.begin == t.begin && s.end == t.end)
        << "statement " << k;
  }
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
  EXPECT_EQ(a.mesh.face_offsets, b.mesh.face_offsets);
  EXPECT_EQ(a.mesh.face_indices, b.mesh.face_indices);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.texcoord_count, b.texcoord_count);
  EXPECT_EQ(a.corner_texcoords, b.corner_texcoords);
  EXPECT_EQ(a.corner_normals, b.corner_normals);
  EXPECT_EQ(a.face_smoothing_groups, b.face_smoothing_groups);
  EXPECT_EQ(a.warnings, b.warnings);
}

// Parts of 4 MiB or more: 17 MiB splits into up to 4, each parsed on its own and joined. The document is the
// one a single pass makes, field by field.
TEST(ObjReader, ReadInPartsTheDocumentIsTheSameForAnyThreadCount) {
  const std::string text = varied_obj_text(17u << 20);
  const ObjDocument one = read_obj(text, "big.obj", {}, 1);
  ASSERT_GT(one.warnings.size(), 1000u);
  EXPECT_EQ(one.warnings[0], "15: unknown statement 'frobnicate' (kept)");
  EXPECT_EQ(one.face_smoothing_groups[0], 0u);
  for (const int threads : {2, 3, 4, 0}) {
    SCOPED_TRACE(threads);
    expect_same_document(one, read_obj(text, "big.obj", {}, threads));
  }
}

// An exporter's layout: all vertex data, then all faces (with relative indices, groups and smoothing). Read in
// two parts the cut falls where the faces start, and the parts are joined by taking the second part's face
// arrays as they are: the document is still the one a single pass makes.
TEST(ObjReader, ReadInTwoPartsAnExportersLayoutIsTheSameDocument) {
  std::string text = "# exported\nmtllib a.mtl\no thing\n";
  const int n = 150000;
  for (int i = 0; i < n; ++i) text += "v " + std::to_string(i) + " 0.25 -1.5\nvt 0.5 0.125\n";
  for (int i = 0; i < n; ++i) text += i % 7 == 0 ? "# normals\nvn 0 0.6 0.8\n" : "vn 0 0.6 0.8\n";
  text += "usemtl skin\ns 1\n";
  for (int i = 2; text.size() < (14u << 20); i = i % (n - 2) + 1) {
    text += "f " + std::to_string(i) + "/" + std::to_string(i) + "/1 " + std::to_string(i + 1) + "/1/2 -1/-1/-1\n";
    if (i % 5 == 0) text += "g part\ns off\n";  // often enough that the search for the cut meets them
  }
  const ObjDocument one = read_obj(text, "big.obj", {}, 1);
  ASSERT_GT(one.mesh.face_count(), 100000u);
  ASSERT_EQ(one.mesh.positions.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(one.mesh.face_indices[2], static_cast<Index>(n - 1));  // -1: the last vertex
  expect_same_document(one, read_obj(text, "big.obj", {}, 2));
}

// Read from a mapped file (whose pages the reader releases behind it, and the writer maps again to copy the
// runs), the document and its rewrite are those of the same text held in memory, on one thread and on several.
TEST(ObjReader, AMappedFileReadsAndWritesBackAsTheTextDoes) {
  const std::string text = varied_obj_text(11u << 20);
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "normals_mapped_obj_test.obj";
  std::ofstream(path, std::ios::binary) << text;
  const ObjDocument held = read_obj(text, "big.obj", {}, 1);
  std::string expected;
  write_obj(held, {}, expected);
  for (const int threads : {1, 2, 3}) {
    SCOPED_TRACE(threads);
    const ObjDocument mapped = read_obj(FileContents::open(path.string()), "big.obj", {}, threads);
    EXPECT_EQ(mapped.mesh.positions, held.mesh.positions);
    EXPECT_EQ(mapped.mesh.face_indices, held.mesh.face_indices);
    EXPECT_EQ(mapped.statements.size(), held.statements.size());
    std::string written;
    write_obj(mapped, {}, written);
    EXPECT_TRUE(written == expected);
  }
  std::filesystem::remove(path);
}

// Texture references are stored only once some face has one: none at all, an empty array; from a later face on,
// the corners before it hold no_index. Read in parts, the same whichever part holds the first reference.
TEST(ObjReader, TextureReferencesAreStoredOnlyWhenAFaceHasOne) {
  const std::string plain = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 3 2 1\n";
  EXPECT_TRUE(read_obj(plain, "in.obj").corner_texcoords.empty());
  const ObjDocument later = read_obj(plain + "vt 0 0\nf 1/1 2 3/1\n", "in.obj");
  EXPECT_EQ(later.corner_texcoords,
            (std::vector<Index>{no_index, no_index, no_index, no_index, no_index, no_index, 0, no_index, 0}));
  std::string out;
  write_obj(later, {}, out);
  EXPECT_EQ(out, plain + "vt 0 0\nf 1/1 2 3/1\n");
  std::string big = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n";
  while (big.size() < (9u << 20)) big += "f 1 2 3\n";
  const std::string first_half_plain = big + "f 1/1 2/1 3/1\nf 1 2 3\n";
  const std::string second_half_plain = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n" + big.substr(31);
  for (const std::string* text : {&first_half_plain, &second_half_plain}) {
    const ObjDocument one = read_obj(*text, "big.obj", {}, 1);
    ASSERT_EQ(one.corner_texcoords.size(), one.mesh.corner_count());
    for (const int threads : {2, 3}) {
      const ObjDocument parts = read_obj(*text, "big.obj", {}, threads);
      EXPECT_EQ(parts.corner_texcoords, one.corner_texcoords) << threads;
      EXPECT_EQ(parts.mesh.face_indices, one.mesh.face_indices) << threads;
    }
  }
  EXPECT_TRUE(read_obj(big, "big.obj", {}, 2).corner_texcoords.empty());
}

// An error anywhere is the one a single pass reports: the first in the file, its line counted from the start,
// whether it is a later part's parse error, a relative index pointing before the file, or a range error.
TEST(ObjReader, ReadInPartsTheFirstErrorInTheFileIsReported) {
  const std::string text = varied_obj_text(13u << 20);
  const auto at = [&](double fraction) {
    return text.find('\n', static_cast<std::size_t>(fraction * static_cast<double>(text.size()))) + 1;
  };
  const auto with = [&](std::vector<std::pair<double, std::string>> insertions) {
    std::string t = text;
    std::sort(insertions.begin(), insertions.end());
    for (auto it = insertions.rbegin(); it != insertions.rend(); ++it) t.insert(at(it->first), it->second);
    return t;
  };
  const std::vector<std::string> bad = {
      with({{0.9, "v 0 0 zero\n"}}),
      with({{0.5, "v 0 0 zero\n"}, {0.9, "f 1 2\n"}}),
      with({{0.8, "f 1 2 -100000000\n"}}),
      with({{0.7, "f 1 2 -100000000 x\n"}, {0.95, "v 0 0 zero\n"}}),
      with({{0.6, "f 1/-100000000 2/1 3/1\n"}}),
      with({{0.85, "f 1 2 900000000\n"}, {0.9, "f 1//900000000 2 3\n"}}),
  };
  for (const std::string& t : bad) {
    const std::string expected = testing::error_message([&] { read_obj(t, "big.obj", {}, 1); });
    ASSERT_FALSE(expected.empty());
    for (const int threads : {2, 3})
      EXPECT_EQ(testing::error_message([&] { read_obj(t, "big.obj", {}, threads); }), expected) << threads;
  }
}

}  // namespace
}  // namespace normals::io
