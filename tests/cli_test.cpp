// End-to-end tests of the `normals` program: exit codes, messages, and what is (not) left on disk.
#include <unistd.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "normals/io/mesh_file.h"
#include "normals/methods.h"
#include "normals/normal_errors.h"
#include "normals/shading/image.h"
#include "normals/shading/scene.h"
#include "normals/surfaces/tessellate.h"
#include "normals/vertex_normals.h"
#include "test_support.h"

namespace normals {
namespace {

namespace fs = std::filesystem;

struct ProgramRun {
  int exit_code;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = fs::temp_directory_path() / ("normals_cli_" + std::to_string(::getpid()) + "_" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }

  fs::path file(const std::string& name) const { return directory_ / name; }

  fs::path write(const std::string& name, const std::string& content) const {
    std::ofstream(file(name), std::ios::binary) << content;
    return file(name);
  }

  ProgramRun run(const std::string& arguments, const std::string& stdin_file = "") const {
    const std::string command = std::string(NORMALS_BINARY) + " " + arguments +
                                (stdin_file.empty() ? "" : " < " + stdin_file) + " > " + file("stdout").string() +
                                " 2> " + file("stderr").string();
    const int status = std::system(command.c_str());
    ProgramRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(file("stdout")), slurp(file("stderr"))};
    fs::remove(file("stdout"));
    fs::remove(file("stderr"));
    return r;
  }

  // Names of the files in the test directory, to prove that nothing (not even a temporary) was left behind.
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(directory_)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path directory_;
};

const std::string triangle_pair = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\nf 1 2 3\nf 2 4 3\n";

TEST_F(Cli, ComputeWritesTheLibrarysNormals) {
  const fs::path in = write("in.obj", triangle_pair);
  // The method by any of its three names.
  const std::array<const char*, 4> flags{"--weighting", "--method", "-w", "--method"};
  for (std::size_t k = 0; k < flags.size(); ++k) {
    const char* weighting = std::array{"uniform", "area", "angle", "max"}[k];
    const ProgramRun r =
        run("compute " + in.string() + " -o " + file("out.obj").string() + " " + flags[k] + " " + weighting);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const io::MeshFile out = io::read_mesh_file(file("out.obj").string());
    const auto& document = std::get<io::ObjDocument>(out.document);
    const auto expected = per_vertex_normals(out.mesh(), {*parse_weighting(weighting), 1});
    EXPECT_EQ(document.normals, expected) << weighting;
    EXPECT_TRUE(document.normals_by_vertex);  // written f v//v: each corner's vn is its vertex's
    EXPECT_TRUE(document.corner_normals.empty());
  }
}

TEST_F(Cli, KeepsEverythingElseOfAPly) {
  const ProgramRun r =
      run(std::string("compute ") + NORMALS_DATA_DIR "/meshes/tetra.ply -o " + file("out.ply").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string out = slurp(file("out.ply"));
  EXPECT_NE(out.find("format ascii 1.0\ncomment A tetrahedron"), std::string::npos);
  EXPECT_NE(out.find("property uchar blue\nproperty float nx\n"), std::string::npos);
  EXPECT_NE(out.find("property uchar material\n"), std::string::npos);
  EXPECT_NE(out.find("\n0 0 1 255 255 255 "), std::string::npos);
}

TEST_F(Cli, ConvertsBetweenFormats) {
  const fs::path in = write("in.obj", triangle_pair);
  ASSERT_EQ(run("compute " + in.string() + " -o " + file("a.ply").string()).exit_code, 0);
  ASSERT_EQ(run("compute " + file("a.ply").string() + " -o " + file("b.obj").string()).exit_code, 0);
  const io::MeshFile a = io::read_mesh_file(file("a.ply").string());
  const io::MeshFile b = io::read_mesh_file(file("b.obj").string());
  EXPECT_EQ(std::get<io::PlyDocument>(a.document).encoding, io::PlyEncoding::binary_little_endian);
  EXPECT_EQ(a.mesh().positions, b.mesh().positions);
  EXPECT_EQ(a.mesh().face_indices, b.mesh().face_indices);
  ASSERT_EQ(run("compute " + file("a.ply").string() + " -o " + file("c.ply").string() + " --ascii").exit_code, 0);
  EXPECT_EQ(slurp(file("c.ply")).substr(0, 22), "ply\nformat ascii 1.0\ne");
}

TEST_F(Cli, StandardInputAndOutput) {
  const fs::path in = write("in.obj", triangle_pair);
  const ProgramRun r = run("compute - -o - --format obj", in.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, 8), "v 0 0 0\n");
  EXPECT_NE(r.out.find("f 1//1 2//2 3//3\n"), std::string::npos);

  const ProgramRun no_format = run("compute " + in.string() + " -o -");
  EXPECT_EQ(no_format.exit_code, 2);
  EXPECT_EQ(no_format.err.substr(0, no_format.err.find('\n')),
            "error: -o: writing to standard output needs --format obj|ply|gltf|glb");
}

TEST_F(Cli, BadInputFailsWithLocationAndLeavesNoFile) {
  const fs::path in = write("in.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
  const ProgramRun r = run("compute " + in.string() + " -o " + file("out.obj").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: " + in.string() + ":4: face: vertex index 7 out of range (3 vertices)\n");
  EXPECT_EQ(listing(), (std::vector<std::string>{"in.obj"}));
}

TEST_F(Cli, PointCloudIsAnError) {
  const fs::path in = write("cloud.obj", "v 0 0 0\nv 1 0 0\n");
  const ProgramRun r = run("compute " + in.string() + " -o " + file("out.obj").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: " + in.string() + ": has no faces (a point cloud?): normals are computed from faces\n");
  EXPECT_FALSE(fs::exists(file("out.obj")));
}

TEST_F(Cli, OutputThatCannotCarryNormals) {
  const fs::path in = write("in.obj", triangle_pair);
  const ProgramRun r = run("compute " + in.string() + " -o " + file("out.stl").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')),
            "error: -o: stl cannot carry vertex normals: write .obj, .ply, .gltf or .glb");
  const ProgramRun unknown = run("compute " + in.string() + " -o " + file("out.xyz").string());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(listing(), (std::vector<std::string>{"in.obj"}));
}

// --confidence: the library's estimate of each vertex, as PLY's normal_error and glTF's _NORMAL_ERROR; formats
// without a place for it refuse before anything is written.
TEST_F(Cli, ConfidenceWritesEachVertexsEstimatedError) {
  const PolygonMesh sphere = testing::make_icosphere(2);
  std::string obj;
  for (const Vec3d& p : sphere.positions)
    obj += "v " + std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + "\n";
  for (std::size_t f = 0; f < sphere.face_count(); ++f)
    obj += "f " + std::to_string(sphere.face_indices[3 * f] + 1) + " " +
           std::to_string(sphere.face_indices[3 * f + 1] + 1) + " " +
           std::to_string(sphere.face_indices[3 * f + 2] + 1) + "\n";
  const fs::path in = write("in.obj", obj);
  const ProgramRun r = run("compute " + in.string() + " -o " + file("out.ply").string() + " --confidence --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("estimated error (degrees): median "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("  modelled 162, cone of faces 0, no normal 0\n"), std::string::npos) << r.err;
  const io::MeshFile out = io::read_mesh_file(file("out.ply").string());
  const io::PlyElement* vertex = std::get<io::PlyDocument>(out.document).find("vertex");
  ASSERT_NE(vertex, nullptr);
  const io::PlyProperty* written = vertex->find("normal_error");
  ASSERT_NE(written, nullptr);
  std::vector<float> expected(out.mesh().vertex_count());
  per_vertex_normal_errors(view(out.mesh()), build_vertex_corners(view(out.mesh())), {}, std::span(expected));
  ASSERT_EQ(written->values.size(), expected.size());
  for (std::size_t v = 0; v < expected.size(); ++v) {
    EXPECT_EQ(static_cast<float>(written->values[v]), expected[v]) << v;
    EXPECT_GT(expected[v], 0) << v;
  }
  // Again over its own output: the property replaced, not repeated.
  ASSERT_EQ(
      run("compute " + file("out.ply").string() + " -o " + file("again.ply").string() + " --confidence").exit_code, 0);
  const std::string again = slurp(file("again.ply"));
  EXPECT_EQ(again.find("normal_error"), again.rfind("normal_error"));
  // Split by a crease: every copy has its source vertex's estimate.
  ASSERT_EQ(run("compute " + in.string() + " -o " + file("split.ply").string() + " --confidence --crease 5").exit_code,
            0);
  const io::MeshFile split = io::read_mesh_file(file("split.ply").string());
  const io::PlyProperty* copies = std::get<io::PlyDocument>(split.document).find("vertex")->find("normal_error");
  ASSERT_GT(split.mesh().vertex_count(), expected.size());
  ASSERT_EQ(copies->values.size(), split.mesh().vertex_count());
  for (std::size_t v = 0; v < split.mesh().vertex_count(); ++v) {
    std::size_t source = 0;  // the copies come after the original vertices, at their positions
    while (source + 1 < expected.size() && out.mesh().positions[source] != split.mesh().positions[v]) ++source;
    EXPECT_EQ(static_cast<float>(copies->values[v]), expected[source]) << v;
  }
  fs::remove(file("split.ply"));
  // glTF: a scalar float attribute per primitive, with and without splits; a file's own, split without
  // --confidence, is copied to the copies like any attribute (as many values as positions).
  for (const std::string crease : {" --crease 5", ""}) {  // the last unsplit, for the split below
    ASSERT_EQ(run("compute " + in.string() + " -o " + file("out.gltf").string() + " --confidence" + crease).exit_code,
              0);
    EXPECT_NE(slurp(file("out.gltf")).find("\"_NORMAL_ERROR\""), std::string::npos);
  }
  ASSERT_EQ(
      run("compute " + file("out.gltf").string() + " -o " + file("split.gltf").string() + " --crease 1").exit_code, 0);
  const nlohmann::json split_gltf = nlohmann::json::parse(slurp(file("split.gltf")));
  for (const auto& primitive : split_gltf["meshes"][0]["primitives"]) {
    const auto count = [&](const char* name) {
      return split_gltf["accessors"][primitive["attributes"][name].get<std::size_t>()]["count"].get<std::size_t>();
    };
    EXPECT_GT(count("POSITION"), 162u);
    EXPECT_EQ(count("_NORMAL_ERROR"), count("POSITION"));
  }
  fs::remove(file("split.gltf"));
  // OBJ cannot carry it; keeping the file's own normals leaves nothing to estimate.
  const ProgramRun obj_out = run("compute " + in.string() + " -o " + file("out.obj").string() + " --confidence");
  EXPECT_EQ(obj_out.exit_code, 2);
  EXPECT_EQ(obj_out.err.substr(0, obj_out.err.find('\n')),
            "error: --confidence: obj cannot carry a value per vertex beside the normal: write .ply (property "
            "normal_error) or .gltf/.glb (attribute _NORMAL_ERROR)");
  EXPECT_EQ(run("compute " + in.string() + " -o " + file("k.ply").string() + " --confidence --keep-existing").exit_code,
            2);
  EXPECT_EQ(listing(), (std::vector<std::string>{"again.ply", "in.obj", "out.gltf", "out.ply"}));
}

TEST_F(Cli, InPlaceRewritesAtomicallyAndNeverDamagesOnError) {
  const fs::path in = write("in.obj", triangle_pair);
  ASSERT_EQ(run("compute " + in.string() + " --in-place").exit_code, 0);
  EXPECT_NE(slurp(in).find("vn "), std::string::npos);
  EXPECT_EQ(listing(), (std::vector<std::string>{"in.obj"}));

  const std::string broken = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n";
  const fs::path bad = write("bad.obj", broken);
  EXPECT_EQ(run("compute " + bad.string() + " --in-place").exit_code, 1);
  EXPECT_EQ(slurp(bad), broken);
  EXPECT_EQ(run("compute " + in.string() + " --in-place -o " + file("x.obj").string()).exit_code, 2);
}

TEST_F(Cli, StatsAndWarnings) {
  const fs::path in = write("in.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nv 9 9 9\nf 1 2 3\nf 1 2 4\nf 1 2 3 2\n");
  const ProgramRun r = run("compute " + in.string() + " -o " + file("out.obj").string() + " --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: " + in.string() + ":8: face repeats a vertex (kept)\n"), std::string::npos);
  EXPECT_NE(r.err.find("vertices 5, faces 3, corners 10\n"), std::string::npos);
  // Faces 2 (collinear) and 3 (1 2 3 2 folds back over itself: zero Newell area) are degenerate.
  EXPECT_NE(r.err.find("degenerate faces 2\n"), std::string::npos);
  EXPECT_NE(r.err.find("isolated vertices 1\n"), std::string::npos);
  EXPECT_NE(r.err.find("undefined vertices 1\n"), std::string::npos);  // vertex 4 lies only on the collinear face
  const ProgramRun quiet = run("compute " + in.string() + " -o " + file("out.obj").string() + " --quiet");
  EXPECT_EQ(quiet.err, "");
}

TEST_F(Cli, ThreadCountDoesNotChangeTheOutput) {
  const std::string in = std::string(NORMALS_DATA_DIR) + "/meshes/cube.obj";
  ASSERT_EQ(run("compute " + in + " -o " + file("one.obj").string() + " --threads 1").exit_code, 0);
  ASSERT_EQ(run("compute " + in + " -o " + file("two.obj").string() + " --threads 2").exit_code, 0);
  EXPECT_EQ(slurp(file("one.obj")), slurp(file("two.obj")));
  // The cube keeps its groups and texture coordinates, and its smoothing groups are honoured: the sides
  // (group 2) are smooth among themselves, the caps (group 1) flat.
  const std::string out = slurp(file("one.obj"));
  EXPECT_NE(out.find("g sides\ns 2\nf 1/1/3 2/2/4 6/3/4 5/4/3\n"), std::string::npos);
  EXPECT_NE(out.find("vn 0 0 -1\nvn 0 0 1\nvn -0.7071067811865476 -0.7071067811865476 0\n"), std::string::npos);
  // Without the groups a cube corner's angle-weighted normal is the diagonal.
  ASSERT_EQ(run("compute " + in + " -o " + file("plain.obj").string() + " --ignore-smoothing-groups").exit_code, 0);
  EXPECT_NE(slurp(file("plain.obj")).find("vn -0.5773502691896258 -0.5773502691896258 -0.5773502691896258\n"),
            std::string::npos);
}

TEST_F(Cli, CreaseWritesDeduplicatedObjNormalsAndSplitPlyVertices) {
  const std::string cube = std::string(NORMALS_DATA_DIR) + "/meshes/cube.obj";
  const ProgramRun obj =
      run("compute " + cube + " -o " + file("c.obj").string() + " --crease 30 --ignore-smoothing-groups --stats");
  ASSERT_EQ(obj.exit_code, 0) << obj.err;
  EXPECT_NE(obj.err.find("sharp edges 12\n  by crease angle 12\n"), std::string::npos);
  EXPECT_NE(obj.err.find("fans 24\nsplit vertices 8\ndistinct normals 6\n"), std::string::npos);
  const io::MeshFile c = io::read_mesh_file(file("c.obj").string());
  EXPECT_EQ(std::get<io::ObjDocument>(c.document).normals.size(), 6u);

  ASSERT_EQ(
      run("compute " + cube + " -o " + file("c.ply").string() + " --crease 30 --ignore-smoothing-groups").exit_code, 0);
  const io::MeshFile ply = io::read_mesh_file(file("c.ply").string());
  EXPECT_EQ(ply.mesh().vertex_count(), 24u);  // 8 corners of the cube, 3 faces each
  EXPECT_EQ(ply.mesh().face_count(), 6u);
}

TEST_F(Cli, SharpEdgesFromAListAndFromAPlyEdgeElement) {
  // Two triangles folded by 10 degrees: smooth unless their shared edge 1-2 is marked.
  const std::string ply_head =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar int vertex_indices\n";
  const std::string ply_body = "end_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0.25\n3 0 1 2\n3 1 3 2\n";
  const fs::path plain = write("plain.ply", ply_head + ply_body);
  const fs::path list = write("sharp.txt", "# shared edge\n2 1\n\n");
  const ProgramRun listed = run("compute " + plain.string() + " -o " + file("a.ply").string() + " --sharp-edges " +
                                list.string() + " --stats");
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  EXPECT_NE(listed.err.find("  marked 1\n"), std::string::npos);
  EXPECT_EQ(io::read_mesh_file(file("a.ply").string()).mesh().vertex_count(), 6u);

  const fs::path with_edges = write(
      "edges.ply", ply_head + "element edge 1\nproperty int vertex1\nproperty int vertex2\n" + ply_body + "1 2\n");
  const ProgramRun element = run("compute " + with_edges.string() + " -o " + file("b.ply").string() + " --stats");
  ASSERT_EQ(element.exit_code, 0) << element.err;
  EXPECT_NE(element.err.find("PLY edge element edges 1\n"), std::string::npos);
  EXPECT_EQ(io::read_mesh_file(file("b.ply").string()).mesh().vertex_count(), 6u);
  // Without marks: one normal per vertex, no split.
  ASSERT_EQ(run("compute " + plain.string() + " -o " + file("c.ply").string()).exit_code, 0);
  EXPECT_EQ(io::read_mesh_file(file("c.ply").string()).mesh().vertex_count(), 4u);

  // Written 1-based, the shared edge is "3 2" and "1 4" names no vertex: an error. A pair no face joins (0 3)
  // beside the shared edge: a warning, and the shared edge still splits.
  const fs::path one_based = write("one_based.txt", "3 2\n1 4\n");
  const ProgramRun shifted =
      run("compute " + plain.string() + " -o " + file("e.ply").string() + " --sharp-edges " + one_based.string());
  ASSERT_EQ(shifted.exit_code, 1) << shifted.err;  // 4 is no vertex of the four: an error still
  const fs::path non_edge = write("non_edge.txt", "2 1\n0 3\n");
  const ProgramRun ignored =
      run("compute " + plain.string() + " -o " + file("e.ply").string() + " --sharp-edges " + non_edge.string());
  ASSERT_EQ(ignored.exit_code, 0) << ignored.err;
  EXPECT_EQ(ignored.err, "warning: " + non_edge.string() +
                             ": 1 of the 2 listed edges join vertices no face joins (the first: 0 3); they change "
                             "nothing (vertex indices are 0-based)\n");
  EXPECT_EQ(io::read_mesh_file(file("e.ply").string()).mesh().vertex_count(), 6u);  // 2 1 still splits

  const fs::path bad = write("bad.txt", "1 2\n3 x\n");
  const ProgramRun r =
      run("compute " + plain.string() + " -o " + file("d.ply").string() + " --sharp-edges " + bad.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: " + bad.string() + ":2: expected two vertex indices\n");
  EXPECT_FALSE(fs::exists(file("d.ply")));
}

TEST_F(Cli, KeepSharpFromNormals) {
  // The file's own normals differ across edge 2-3 (a split) and agree across 1-2.
  const fs::path in = write("in.obj",
                            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 0 0.1\nvn 0 0 1\nvn 0 0.1 1\n"
                            "f 1//1 2//1 3//1\nf 2//1 4//1 3//1\nf 2//2 5//2 4//2\n");
  const ProgramRun r =
      run("compute " + in.string() + " -o " + file("out.obj").string() + " --keep-sharp-from-normals --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("edges where the file's normals differ 1\n"), std::string::npos);
  EXPECT_NE(r.err.find("  marked 1\n"), std::string::npos);
}

TEST_F(Cli, KeepExistingKeepsTheFilesNormalsAndCountsTheRest) {
  const fs::path in = write("in.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 1 0 0\nf 1//1 2//1 3//1\nf 2 4 3\n");
  const ProgramRun r = run("compute " + in.string() + " -o " + file("out.obj").string() + " --keep-existing --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("kept normals 3 corners, computed 3\n"), std::string::npos);
  EXPECT_EQ(slurp(file("out.obj")),
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 1 0 0\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\nf 1//1 2//1 3//1\nf 2//2 4//3 "
            "3//4\n");
  // Without the flag the file's normal is replaced.
  ASSERT_EQ(run("compute " + in.string() + " -o " + file("replaced.obj").string()).exit_code, 0);
  EXPECT_EQ(slurp(file("replaced.obj")).find("vn 1 0 0"), std::string::npos);

  const fs::path ply =
      write("in.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "property float nx\nproperty float ny\nproperty float nz\nelement face 1\n"
            "property list uchar int vertex_indices\nend_header\n"
            "0 0 0 1 0 0\n1 0 0 0 0 0\n0 1 0 0 1 0\n3 0 1 2\n");
  const ProgramRun p = run("compute " + ply.string() + " -o " + file("out.ply").string() + " --keep-existing --stats");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.err.find("kept normals 2 vertices, computed 1\n"), std::string::npos);
  const std::string body = slurp(file("out.ply"));
  EXPECT_EQ(body.substr(body.find("end_header\n") + 11), "0 0 0 1 0 0\n1 0 0 0 0 1\n0 1 0 0 1 0\n3 0 1 2\n");
}

TEST_F(Cli, WeldRemovesShadingSeamsAndKeepsTheVertices) {
  // Two triangles folded along x = 1, the fold's vertices duplicated (a UV seam): 6 vertices, no shared edge.
  const fs::path in = write("seam.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 1 0 0\nv 2 0 1\nv 1 1 0\nf 1 2 3\nf 4 5 6\n");
  ASSERT_EQ(run("compute " + in.string() + " -o " + file("unwelded.obj").string() + " --no-weld").exit_code, 0);
  const auto seam = std::get<io::ObjDocument>(io::read_mesh_file(file("unwelded.obj").string()).document);
  EXPECT_EQ(seam.normals[1], (Vec3d{0, 0, 1}));  // each side keeps its own face normal
  // Welding exactly is the default; --weld 0 says so explicitly.
  const ProgramRun d = run("compute " + in.string() + " -o " + file("default.obj").string());
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const ProgramRun r = run("compute " + in.string() + " -o " + file("welded.obj").string() + " --weld 0 --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("welded vertices 2\n"), std::string::npos);
  EXPECT_NE(r.err.find("isolated vertices 0\n"), std::string::npos);
  const auto welded = std::get<io::ObjDocument>(io::read_mesh_file(file("welded.obj").string()).document);
  ASSERT_EQ(welded.mesh.vertex_count(), 6u);
  EXPECT_EQ(welded.normals[1], welded.normals[3]);  // the seam's two copies now share one normal
  EXPECT_LT(testing::angle_between(welded.normals[1], {-1, 0, 1}), 0.4);
  EXPECT_EQ(welded.mesh.face_indices, seam.mesh.face_indices);
  EXPECT_EQ(slurp(file("default.obj")), slurp(file("welded.obj")));
}

TEST_F(Cli, OrientFlipsInconsistentFacesOutward) {
  // A tetrahedron with two faces inward: the bottom (1 2 3, normal +z) and the y = 0 side (1 4 2, normal +y).
  const std::string tetra = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 4 2\nf 1 4 3\nf 2 3 4\n";
  const fs::path in = write("tetra.obj", tetra);
  const ProgramRun r = run("compute " + in.string() + " -o " + file("o.obj").string() + " --orient --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("flipped faces 2\ncomponents 1\n  closed (turned outward) 1\n"), std::string::npos);
  const auto oriented = std::get<io::ObjDocument>(io::read_mesh_file(file("o.obj").string()).document);
  EXPECT_EQ(oriented.mesh.face_indices,
            (std::vector<Index>{0, 1, 2, 0, 3, 1, 0, 3, 2, 1, 2, 3}));  // faces as they were
  // Outward: the normal at the origin points away from the tetrahedron.
  EXPECT_LT(testing::angle_between(oriented.normals[0], {-1, -1, -1}), 0.2);
  ASSERT_EQ(run("compute " + in.string() + " -o " + file("w.obj").string() + " --orient --write-oriented").exit_code,
            0);
  const auto written = std::get<io::ObjDocument>(io::read_mesh_file(file("w.obj").string()).document);
  // Reversed faces keep their first corner: (0 1 2) -> (0 2 1), (0 3 1) -> (0 1 3).
  EXPECT_EQ(written.mesh.face_indices, (std::vector<Index>{0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}));
  EXPECT_EQ(written.normals, oriented.normals);
  EXPECT_EQ(run("compute " + in.string() + " -o " + file("x.obj").string() + " --write-oriented").exit_code, 2);
}

TEST_F(Cli, EveryBadInputOfTheCorpusFailsCleanly) {
  // data/bad/expected.tsv: each malformed file and the message after "error: <path>".
  std::ifstream index(std::string(NORMALS_DATA_DIR) + "/bad/expected.tsv");
  std::size_t cases = 0;
  for (std::string entry; std::getline(index, entry);) {
    if (entry.empty() || entry[0] == '#') continue;
    const std::string name = entry.substr(0, entry.find('\t'));
    const std::string message = entry.substr(entry.find('\t') + 1);
    const std::string in = std::string(NORMALS_DATA_DIR) + "/bad/" + name;
    const std::string before = slurp(in);
    const ProgramRun r = run("compute " + in + " -o " + file("out.ply").string());
    EXPECT_EQ(r.exit_code, 1) << name;
    EXPECT_EQ(r.err, "error: " + in + message + "\n") << name;
    EXPECT_EQ(listing(), std::vector<std::string>{}) << name;  // no output, no temporary left behind
    EXPECT_EQ(slurp(in), before) << name;                      // the input untouched
    ++cases;
  }
  EXPECT_GE(cases, 16u);
}

TEST_F(Cli, HelpAndVersion) {
  const ProgramRun help = run("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("compute"), std::string::npos);
  const ProgramRun compute_help = run("compute --help");
  EXPECT_EQ(compute_help.exit_code, 0);
  EXPECT_NE(compute_help.out.find("--weighting"), std::string::npos);
  const ProgramRun version = run("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out, std::string("normals ") + NORMALS_VERSION + "\n");
  EXPECT_EQ(run("compute a.obj -o b.obj --weighting best").exit_code, 2);
  EXPECT_EQ(run("").exit_code, 2);
}

TEST_F(Cli, GenerateWritesTheTessellationWithExactNormalsOnRequest) {
  const ProgramRun r = run("generate torus --param R=1 --param r=0.25 --tessellation irregular --resolution 24 -o " +
                           file("torus.ply").string() + " --exact-normals");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("torus R=1 r=0.25, irregular N=24"), std::string::npos) << r.err;
  const io::MeshFile torus = io::read_mesh_file(file("torus.ply").string());
  const auto expected = surfaces::tessellate(
      *surfaces::make_surface("torus", std::vector<std::pair<std::string, double>>{{"R", 1}, {"r", 0.25}}),
      {.kind = surfaces::Tessellation::irregular, .resolution = 24});
  ASSERT_EQ(torus.mesh().vertex_count(), expected.mesh.vertex_count());
  const auto& ply = std::get<io::PlyDocument>(torus.document);
  for (std::size_t v = 0; v < expected.mesh.vertex_count(); ++v)
    ASSERT_LT(testing::angle_between(ply.normals[v], expected.vertex_normals[v]), 1e-7);  // float in the file

  // Without --exact-normals no normals at all; a cylinder's rims get per-corner normals in OBJ.
  ASSERT_EQ(run("generate sphere -o " + file("plain.obj").string() + " -q").exit_code, 0);
  EXPECT_EQ(slurp(file("plain.obj")).find("vn "), std::string::npos);
  ASSERT_EQ(run("generate cylinder --resolution 8 --exact-normals -o " + file("c.obj").string()).exit_code, 0);
  const io::MeshFile cylinder = io::read_mesh_file(file("c.obj").string());
  EXPECT_EQ(std::get<io::ObjDocument>(cylinder.document).normals.size(), 8u + 2u);  // 8 radial, 2 axial

  EXPECT_EQ(run("generate torus --param R -o " + file("x.obj").string()).exit_code, 2);
  // A parameter out of range is a usage error naming the option.
  const ProgramRun bad = run("generate torus --param r=2 -o " + file("x.obj").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "error: --param: torus: r must be below R (a ring torus)\nRun with --help for usage.\n");
  EXPECT_EQ(run("generate torus --param r=nan -o " + file("x.obj").string()).exit_code, 2);
  EXPECT_EQ(run("generate torus --jitter nan -o " + file("x.obj").string()).exit_code, 2);
  EXPECT_EQ(run("generate torus --tessellation ico -o " + file("x.obj").string()).exit_code, 1);
  // Float positions where float holds the surface: radius 1e39 was written with infinite coordinates and 1e-46
  // with every vertex at the origin.
  for (const char* radius : {"1e39", "1e-46"}) {
    const ProgramRun out_of_range =
        run(std::string("generate sphere --float-positions --param r=") + radius + " -o " + file("x.ply").string());
    EXPECT_EQ(out_of_range.exit_code, 2) << radius;
    EXPECT_EQ(out_of_range.err,
              "error: --float-positions: the surface's size or position lies beyond float's range (about 1e-31 to "
              "3e38): rescale it or write double positions\nRun with --help for usage.\n");
  }
  EXPECT_EQ(listing(), (std::vector<std::string>{"c.obj", "plain.obj", "torus.ply"}));
  for (const auto& [text, radius] : {std::pair{"1e38", 1e38}, std::pair{"1e-30", 1e-30}}) {
    ASSERT_EQ(
        run(std::string("generate sphere --float-positions -q --param r=") + text + " -o " + file("f.ply").string())
            .exit_code,
        0);
    const io::MeshFile sphere = io::read_mesh_file(file("f.ply").string());
    for (const Vec3d& p : sphere.mesh().positions) ASSERT_NEAR(length(p) / radius, 1, 1e-6) << radius;
  }
}

TEST_F(Cli, CompareTwoFilesAndAFileAgainstAMethod) {
  const std::string sphere = file("sphere.obj").string();
  ASSERT_EQ(run("generate sphere --resolution 16 --exact-normals -q -o " + sphere).exit_code, 0);
  ASSERT_EQ(run("compute " + sphere + " --weighting max -o " + file("max.obj").string()).exit_code, 0);
  const ProgramRun same = run("compare " + sphere + " " + file("max.obj").string());
  ASSERT_EQ(same.exit_code, 0) << same.err;
  // Max is exact on a sphere: rounding only (the OBJ holds 9 significant digits or more).
  // 16 x 8 cells less the 16 collapsed at each pole: 224 triangles, 672 corners.
  EXPECT_NE(same.out.find("per corner: 672 compared, 0 left out"), std::string::npos) << same.out;
  const std::size_t max_at = same.out.find("max ");
  ASSERT_NE(max_at, std::string::npos);
  EXPECT_LT(std::stod(same.out.substr(max_at + 4)), 1e-5) << same.out;
  const ProgramRun uniform = run("compare " + sphere + " --method uniform");
  ASSERT_EQ(uniform.exit_code, 0) << uniform.err;
  EXPECT_NE(uniform.out.find("against uniform, per corner"), std::string::npos) << uniform.out;
  // The statistics line: mean, rms, p95, max in degrees, the mean of uniform weighting clearly above zero.
  const std::size_t mean_at = uniform.out.find("mean ");
  ASSERT_NE(mean_at, std::string::npos);
  EXPECT_GT(std::stod(uniform.out.substr(mean_at + 5)), 0.05);
  EXPECT_EQ(run("compare " + sphere).exit_code, 2);
  const ProgramRun other = run("compare " + sphere + " " + NORMALS_DATA_DIR "/meshes/cube.obj");
  EXPECT_EQ(other.exit_code, 1);
  // Normals on both sides but none usable on both (zero, or NaN in a PLY): an error, not a perfect score.
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const fs::path none = write("none.ply", head + "0 0 0 0 0 0\n1 0 0 nan 0 1\n0 1 0 0 0 0\n3 0 1 2\n");
  const fs::path good = write("good.ply", head + "0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
  const ProgramRun nothing = run("compare " + none.string() + " " + good.string());
  EXPECT_EQ(nothing.exit_code, 1);
  EXPECT_EQ(nothing.err, "error: " + none.string() + " against " + good.string() +
                             ": no vertex has a usable normal on both sides (3 left out)\n");
}

TEST_F(Cli, AccuracyPrintsEveryMethodBesideThePeers) {
  const ProgramRun r =
      run("accuracy --surfaces sphere,torus --tessellations uv --resolutions 12,24 --repetitions 1 "
          "--format csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* method : {",uniform,", ",area,", ",angle,", ",max,", ",quadric,", ",jet,", ",auto,", ",exact,",
                             ",openmesh,", ",openmesh-area,", ",cgal,", ",cgal-jet2,", ",cgal-jet3,", ",cgal-jet4,"})
    EXPECT_NE(r.out.find(method), std::string::npos) << method;
  // 14 mesh methods and 12 implicit gradients (sphere and torus have implicit counterparts).
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1 + 2 * 2 * 26);
  EXPECT_EQ(run("accuracy --methods best").exit_code, 2);
  EXPECT_EQ(run("accuracy --resolutions 2").exit_code, 2);
}

// The plot goes where --plot names, written like every output (a temporary beside it, renamed): a path with
// a quote in it broke gnuplot's script, and a folder named as the target left "FOLDER.tmp-PID" beside it.
TEST_F(Cli, AccuracyPlotsIntoAnyPathOrRefusesAFolder) {
  const std::string grid =
      "accuracy --surfaces sphere --tessellations uv --methods angle --repetitions 1 "
      "--resolutions 8,16 --plot ";
  const fs::path quoted = file("Bob's plot.png");
  const ProgramRun r = run(grid + "\"" + quoted.string() + "\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream png(quoted, std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  const fs::path folder = file("plots");
  fs::create_directories(folder);
  const ProgramRun refused = run(grid + folder.string());
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_EQ(refused.err, "error: " + folder.string() + ": is a directory\n");
  for (const auto& entry : fs::directory_iterator(folder.parent_path()))
    EXPECT_EQ(entry.path().filename().string().find("plots.tmp"), std::string::npos) << entry.path();
}

TEST_F(Cli, RenderAndDemoWritePngs) {
  const std::string sphere = file("sphere.ply").string();
  ASSERT_EQ(run("generate sphere -q -o " + sphere).exit_code, 0);
  EXPECT_FALSE(io::read_mesh_file(sphere).mesh().positions.empty());  // a PLY without normals reads back
  const ProgramRun r = run("render " + sphere + " --shading phong --size 64x48 --explain -o " + file("s.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("normals computed   0 face, 482 vertex"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("path               shader"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(file("s.png")).substr(1, 3), "PNG");
  const ProgramRun flat =
      run("render " + sphere + " --shading flat --path fixed-function -o " + file("f.png").string() + " --explain");
  EXPECT_NE(flat.out.find("face normals"), std::string::npos) << flat.out;
  EXPECT_EQ(run("render " + sphere + " --shading phong --path fixed-function -o " + file("x.png").string()).exit_code,
            1);
  const ProgramRun bad = run("render --scene " + write("bad.json", R"({"lights": 3})").string() + " -o x.png");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(bad.err, "error: " + file("bad.json").string() + ": lights: expected an array\n");

  // --size: both sides, within [1, 16384], nothing else; digits past int's range are refused, not wrapped.
  ASSERT_EQ(run("render " + sphere + " --size 3x2 -o " + file("small.png").string()).exit_code, 0);
  const shading::Image small = shading::read_png(file("small.png").string());
  EXPECT_EQ(small.width, 3);
  EXPECT_EQ(small.height, 2);
  for (const char* size : {"0x5", "5x0", "16385x2", "2x16385", "4294967299x2", "+5x5", " 5x5", "5x5x", "5X5", "5x",
                           "x5", "-1x5", "5x5 "}) {
    const ProgramRun refused = run("render " + sphere + " --size '" + size + "' -o " + file("r.png").string());
    EXPECT_EQ(refused.exit_code, 2) << size;
    EXPECT_NE(refused.err.find("--size: expected WIDTHxHEIGHT, each from 1 to 16384 pixels"), std::string::npos)
        << size << ": " << refused.err;
  }
  EXPECT_FALSE(fs::exists(file("r.png")));

  const ProgramRun demo = run("demo --size 256 -o " + file("demo").string());
  ASSERT_EQ(demo.exit_code, 0) << demo.err;
  EXPECT_NE(demo.out.find("| 8 | flat |"), std::string::npos) << demo.out;
  for (const char* name : {"sheet.png", "normal_error.png", "measurements.md"})
    EXPECT_TRUE(fs::exists(file("demo") / name)) << name;
}

TEST_F(Cli, ImplicitPolygonizesWithGradientNormals) {
  const ProgramRun r = run("implicit torus --param R=1 --param r=0.3 --gradient central -o " + file("t.ply").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("0 singular"), std::string::npos) << r.err;
  const io::MeshFile torus = io::read_mesh_file(file("t.ply").string());
  const auto& ply = std::get<io::PlyDocument>(torus.document);
  ASSERT_EQ(ply.normals.size(), torus.mesh().vertex_count());
  for (std::size_t v = 0; v < ply.normals.size(); ++v) {
    // The torus's exact normal at (the closest point to) each vertex.
    const Vec3d p = torus.mesh().positions[v];
    const Vec3d ring = normalized_or_zero(Vec3d{p.x, p.y, 0});
    ASSERT_LT(testing::angle_between(ply.normals[v], normalized_or_zero(p - ring)), 1e-5) << v;  // float in the file
  }
  // A CSG file: a box with a spherical bite, creases flagged.
  const std::string shape = write("bite.json", R"({"difference": [{"box": {"a": 0.5, "b": 0.5, "c": 0.5}},
      {"transform": {"translate": [0.5, 0.5, 0.5], "shape": {"sphere": {"r": 0.4}}}}]})")
                                .string();
  const ProgramRun csg = run("implicit --shape-file " + shape + " --gradient dual -o " + file("b.obj").string());
  ASSERT_EQ(csg.exit_code, 0) << csg.err;
  const ProgramRun bad =
      run("implicit --shape-file " + write("bad.json", R"({"union": [{"sphere": {"r": -1}}, {"box": {}}]})").string() +
          " -o " + file("x.ply").string());
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(bad.err, "error: " + file("bad.json").string() + ": shape.union[0].sphere.r: must be positive\n");
  EXPECT_EQ(run("implicit torus --gradient best -o " + file("x.ply").string()).exit_code, 2);
}

// A glTF file (buffers embedded as a data URI) of a triangle mesh, positions as floats, with per-vertex
// normals when given: what an exporter writes.
std::string gltf_text(const PolygonMesh& mesh, const std::vector<Vec3d>& normals = {}) {
  std::string bytes;
  const auto put_float = [&](double x) {
    const float f = static_cast<float>(x);
    bytes.append(reinterpret_cast<const char*>(&f), 4);
  };
  Vec3d low = mesh.positions[0], high = low;
  for (const Vec3d& p : mesh.positions)
    for (int i = 0; i < 3; ++i) {
      put_float(p[i]);
      low[i] = std::min(low[i], double(float(p[i])));
      high[i] = std::max(high[i], double(float(p[i])));
    }
  const std::size_t index_offset = bytes.size();
  for (const Index v : mesh.face_indices) bytes.append(reinterpret_cast<const char*>(&v), 4);
  const std::size_t normal_offset = bytes.size();
  for (const Vec3d& n : normals)
    for (int i = 0; i < 3; ++i) put_float(n[i]);
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string base64;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t word = 0;
    for (std::size_t k = 0; k < 3; ++k) word = word << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) base64 += k <= n ? alphabet[(word >> (18 - 6 * k)) & 63] : '=';
  }
  const auto number = [](double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", x);
    return std::string(text);
  };
  const std::string n = std::to_string(mesh.vertex_count()), k = std::to_string(mesh.corner_count());
  std::string json = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)";
  json += R"("meshes":[{"primitives":[{"attributes":{"POSITION":0)" +
          std::string(normals.empty() ? "" : R"(,"NORMAL":2)") + R"(},"indices":1}]}],)";
  json += R"("buffers":[{"byteLength":)" + std::to_string(bytes.size()) +
          R"(,"uri":"data:application/octet-stream;base64,)" + base64 + R"("}],)";
  json += R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":)" + std::to_string(index_offset) +
          R"(},{"buffer":0,"byteOffset":)" + std::to_string(index_offset) + R"(,"byteLength":)" +
          std::to_string(normal_offset - index_offset) + "}";
  if (!normals.empty())
    json += R"(,{"buffer":0,"byteOffset":)" + std::to_string(normal_offset) + R"(,"byteLength":)" +
            std::to_string(bytes.size() - normal_offset) + "}";
  json += R"(],"accessors":[{"bufferView":0,"componentType":5126,"count":)" + n + R"(,"type":"VEC3","min":[)" +
          number(low.x) + "," + number(low.y) + "," + number(low.z) + "],\"max\":[" + number(high.x) + "," +
          number(high.y) + "," + number(high.z) + "]}," + R"({"bufferView":1,"componentType":5125,"count":)" + k +
          R"(,"type":"SCALAR"})";
  if (!normals.empty()) json += R"(,{"bufferView":2,"componentType":5126,"count":)" + n + R"(,"type":"VEC3"})";
  return json + "]}\n";
}

// The largest angle `compare` printed.
double compared_max(const std::string& out) {
  const std::size_t at = out.find("  max ");
  return at == std::string::npos ? -1 : std::stod(out.substr(at + 6));
}

// compute and compare agree for every registered method, format, crease and sharp-edge source: compare
// recomputes with the options compute took, from the same file, and finds exactly the normals it wrote.
TEST_F(Cli, CompareFindsWhatComputeWroteForEveryMethodAndFormat) {
  const fs::path torus_obj = file("torus.obj"), torus_ply = file("torus.ply");
  ASSERT_EQ(run("generate torus --tessellation irregular --resolution 16 -q -o " + torus_obj.string()).exit_code, 0);
  ASSERT_EQ(run("generate torus --tessellation irregular --resolution 16 --float-positions -q -o " + torus_ply.string())
                .exit_code,
            0);
  const fs::path torus_gltf = write("torus.gltf", gltf_text(io::read_mesh_file(torus_ply.string()).mesh()));
  const std::pair<std::string, fs::path> inputs[] = {
      {"obj with smoothing groups", fs::path(NORMALS_DATA_DIR) / "meshes/cube.obj"},
      {"obj", torus_obj},
      {"ply", torus_ply},
      {"gltf", torus_gltf}};
  for (const auto& [what, in] : inputs)
    for (const MethodInfo& method : registered_methods())
      for (const std::string& crease : {std::string(), std::string(" --crease 30")}) {
        SCOPED_TRACE(what + ", " + std::string(method.name) + crease);
        const fs::path out = file("out" + in.extension().string());
        const std::string options = " --weighting " + std::string(method.name) + crease;
        const ProgramRun c = run("compute " + in.string() + " -o " + out.string() + options);
        ASSERT_EQ(c.exit_code, 0) << c.err;
        const ProgramRun r = run("compare " + out.string() + " --method " + std::string(method.name) + crease);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_NE(r.out.find(" 0 left out"), std::string::npos) << r.out;
        EXPECT_LE(compared_max(r.out), 1e-6) << r.out;
        EXPECT_GE(compared_max(r.out), 0) << r.out;
      }
}

TEST_F(Cli, RenderHonoursSmoothingGroupsAndSaysSo) {
  const fs::path cube = fs::path(NORMALS_DATA_DIR) / "meshes/cube.obj";
  std::string text = slurp(cube), without;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (!line.starts_with("s ")) without += line + "\n";
  const fs::path smooth = write("smooth.obj", without);
  const ProgramRun a = run("render " + cube.string() + " -o " + file("groups.png").string() + " --explain");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.out.find("normals computed   0 face, 0 vertex, 24 corner, 0 exact; from the file 0; sharp edges 8\n"),
            std::string::npos)
      << a.out;
  const ProgramRun b = run("render " + smooth.string() + " -o " + file("smooth.png").string() + " --explain");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(b.out.find("normals computed   0 face, 8 vertex, 0 corner"), std::string::npos) << b.out;
  const shading::ImageDifference d = shading::compare_images(shading::read_png(file("groups.png").string()),
                                                             shading::read_png(file("smooth.png").string()), 2);
  EXPECT_GT(d.max_channel, 20);
  EXPECT_GT(d.pixels_over, 1000u);
}

TEST_F(Cli, RenderShowsTheFilesOwnNormals) {
  // A quad facing the camera whose own normals point away from it and from the light: lit by ambient alone,
  // 0.2 (global) x 0.2 (material) = 0.04 of 255, where its computed normal (0, 0, 1) is lit.
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const fs::path quad =
      write("quad.ply", header + "-1 -1 0 0 0 -1\n1 -1 0 0 0 -1\n1 1 0 0 0 -1\n-1 1 0 0 0 -1\n4 0 1 2 3\n");
  const ProgramRun own = run("render " + quad.string() + " -o " + file("own.png").string() + " --explain --view front");
  ASSERT_EQ(own.exit_code, 0) << own.err;
  EXPECT_NE(own.out.find("0 vertex, 0 corner, 0 exact; from the file 4;"), std::string::npos) << own.out;
  ASSERT_EQ(run("render " + quad.string() + " -o " + file("computed.png").string() + " --weighting angle --view front")
                .exit_code,
            0);
  const shading::Image a = shading::read_png(file("own.png").string());
  const shading::Image b = shading::read_png(file("computed.png").string());
  const std::uint8_t* centre = a.pixel(a.width / 2, a.height / 2);
  EXPECT_EQ(int(centre[0]), shading::to_byte(0.04));
  EXPECT_EQ(int(centre[1]), shading::to_byte(0.04));
  EXPECT_EQ(int(centre[2]), shading::to_byte(0.04));
  EXPECT_GT(int(b.pixel(b.width / 2, b.height / 2)[0]), 100);
}

TEST_F(Cli, NormalsOptionsAreCheckedAlikeInEveryCommand) {
  const std::string cube = NORMALS_DATA_DIR "/meshes/cube.obj";
  for (const std::string& command :
       {"compute " + cube + " -o " + file("o.obj").string(), "compare " + cube + " --method angle",
        "render " + cube + " -o " + file("o.png").string()}) {
    SCOPED_TRACE(command);
    const ProgramRun nan = run(command + " --crease nan");
    EXPECT_EQ(nan.exit_code, 2);
    EXPECT_EQ(nan.err, "error: --crease: 'nan' is not in [0, 180]\nRun with --help for usage.\n");
    const ProgramRun weld = run(command + " --weld nan");
    EXPECT_EQ(weld.exit_code, 2);
    EXPECT_NE(weld.err.find("--weld: 'nan' is not in [0, 1]"), std::string::npos) << weld.err;
  }
  const ProgramRun unknown = run("compute " + cube + " -o " + file("o.obj").string() + " --weighting cubic");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("cubic not in {" + method_names(",") + "}"), std::string::npos) << unknown.err;
  EXPECT_FALSE(fs::exists(file("o.obj")));
  // Every registered method is in every command's help.
  for (const char* command : {"compute", "compare", "render"}) {
    const ProgramRun help = run(std::string(command) + " --help");
    for (const MethodInfo& m : registered_methods())
      EXPECT_NE(help.out.find("  " + std::string(m.name) + " "), std::string::npos) << command << " " << m.name;
  }
}

TEST_F(Cli, ReplacingAFileChangesNothingButItsContent) {
  const std::string cube = NORMALS_DATA_DIR "/meshes/cube.obj";
  // The output is the input, by any name: refused without --in-place, and the input untouched.
  const fs::path in = write("in.obj", slurp(cube));
  for (const std::string& name : {in.string(), (in.parent_path() / "." / "in.obj").string()}) {
    const ProgramRun same = run("compute " + in.string() + " -o " + name);
    EXPECT_EQ(same.exit_code, 2);
    EXPECT_EQ(same.err, "error: -o: '" + name +
                            "' is the input file: give --in-place to overwrite it\nRun with --help for usage.\n");
  }
  EXPECT_EQ(slurp(in), slurp(cube));
  // Mode and owner kept.
  const fs::path out = write("out.obj", "old");
  fs::permissions(out, fs::perms::owner_read | fs::perms::owner_write);
  ASSERT_EQ(run("compute " + cube + " -o " + out.string()).exit_code, 0);
  EXPECT_EQ(fs::status(out).permissions(), fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_NE(slurp(out), "old");
  // A read-only file is not replaced (even by root, who could).
  const fs::path locked = write("locked.obj", "old");
  fs::permissions(locked, fs::perms::owner_read);
  const ProgramRun ro = run("compute " + cube + " -o " + locked.string());
  EXPECT_EQ(ro.exit_code, 1);
  EXPECT_EQ(ro.err, "error: " + locked.string() + ": is read-only: it is not replaced\n");
  EXPECT_EQ(slurp(locked), "old");
  // A symbolic link is written through: its target replaced, the link kept.
  const fs::path target = write("target.obj", "old");
  fs::create_symlink(target, file("link.obj"));
  ASSERT_EQ(run("compute " + cube + " -o " + file("link.obj").string()).exit_code, 0);
  EXPECT_TRUE(fs::is_symlink(file("link.obj")));
  EXPECT_NE(slurp(target), "old");
  // A file with another hard link is refused rather than unlinked from it.
  fs::create_hard_link(target, file("hard.obj"));
  const ProgramRun hard = run("compute " + cube + " -o " + file("hard.obj").string());
  EXPECT_EQ(hard.exit_code, 1);
  EXPECT_EQ(hard.err, "error: " + file("hard.obj").string() +
                          ": has 1 other hard link(s), which replacing it would break: write to another name\n");
  // A device is written to, never replaced.
  ASSERT_EQ(run("compute " + cube + " -o /dev/null --format obj").exit_code, 0);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  // No temporary file is left anywhere.
  for (const std::string& name : listing()) EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
}

TEST_F(Cli, ErrorsAreOneLineWhateverTheFileName) {
  const fs::path odd = write("bad\nname.obj", "v 0 0 0\nf 1 2 3\n");
  const ProgramRun r = run("compute '" + odd.string() + "' -o " + file("o.obj").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("bad\\nname.obj:2: "), std::string::npos) << r.err;
  // A writer's refusal names the output.
  fs::create_directories(file("c.glb"));
  const ProgramRun glb =
      run("compute " + std::string(NORMALS_DATA_DIR) + "/meshes/cube.obj -o " + file("c.glb").string());
  EXPECT_EQ(glb.exit_code, 1);
  EXPECT_EQ(glb.err, "error: " + file("c.glb").string() + ": is a directory\n");
  fs::remove(file("c.glb"));
  // A folder the program cannot make (a file is in the way): the path and the reason, escaped like the rest.
  const fs::path in_the_way = write("in\nthe_way", "");
  const ProgramRun demo = run("demo --size 256 -o '" + in_the_way.string() + "'");
  EXPECT_EQ(demo.exit_code, 1);
  std::string escaped = in_the_way.string();
  escaped.replace(escaped.find('\n'), 1, "\\n");
  EXPECT_EQ(demo.err, "error: " + escaped + ": Not a directory\n");
  // A long output name still gets its temporary file beside it.
  const std::string long_name = std::string(250, 'n') + ".obj";
  EXPECT_EQ(
      run("compute " + std::string(NORMALS_DATA_DIR) + "/meshes/cube.obj -o " + file(long_name).string()).exit_code, 0);
  EXPECT_TRUE(fs::exists(file(long_name)));
}

TEST_F(Cli, ATerminatedWriteLeavesNoTemporaryFile) {
  // A large output, and SIGTERM as soon as its temporary file appears.
  const fs::path big = file("big.ply");
  ASSERT_EQ(run("generate sphere --tessellation ico --resolution 1800 -q -o " + big.string()).exit_code, 0);
  const pid_t child = ::fork();
  if (child == 0) {
    ::execl(NORMALS_BINARY, NORMALS_BINARY, "compute", big.c_str(), "-o", file("out.obj").c_str(), "--ascii",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Polled without sleeping, for up to a minute (a loaded machine may take long to start the child).
  bool seen = false;
  const auto start = std::chrono::steady_clock::now();
  while (!seen && std::chrono::steady_clock::now() - start < std::chrono::seconds(60))
    for (const std::string& name : listing()) seen = seen || name.find(".tmp.") != std::string::npos;
  ::kill(child, SIGTERM);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(seen) << "the temporary file never appeared";
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  for (const std::string& name : listing()) EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
}

TEST_F(Cli, ImplicitRefusesWhatItCannotFinish) {
  for (const auto& [text, why] :
       {std::pair<std::string, std::string>{R"({"plane": {"normal": [0, 0, 1], "offset": 0}})",
                                            "the surface is not bounded (a plane or a cone reaches infinity): "
                                            "intersect it with a bounded shape"},
        {R"({"double_cone": {"angle": 30}})",
         "the surface is not bounded (a plane or a cone reaches infinity): intersect it with a bounded shape"},
        {R"({"transform": {"scale": 1e200, "shape": {"sphere": {}}}})",
         "the shape's size or position lies beyond 1e+-100 (its function squares coordinates): rescale it"},
        {R"({"transform": {"scale": 1e-200, "shape": {"sphere": {}}}})",
         "the shape's size or position lies beyond 1e+-100 (its function squares coordinates): rescale it"}}) {
    const fs::path shape = write("shape.json", text);
    const ProgramRun r = run("implicit --shape-file " + shape.string() + " -o " + file("s.ply").string());
    EXPECT_EQ(r.exit_code, 1) << text;
    EXPECT_EQ(r.err, "error: " + shape.string() + ": " + why + "\n");
  }
  // In float, squares leave the range far sooner: every normal of a sphere of radius 1e20 or 1e-25 was the
  // singular zero; refused beyond 1e+-12 (a sphere of 1e-30 is fine in double).
  for (const char* radius : {"1e13", "1e-13"}) {
    const ProgramRun r =
        run(std::string("implicit sphere --float --param r=") + radius + " -o " + file("f.ply").string());
    EXPECT_EQ(r.exit_code, 1) << radius;
    EXPECT_EQ(r.err,
              "error: implicit sphere: --float: the shape's size or position lies beyond 1e+-12, where "
              "float's squares overflow or vanish: rescale it or evaluate in double\n");
  }
  EXPECT_FALSE(fs::exists(file("f.ply")));
  EXPECT_EQ(run("implicit sphere --float --param r=1e11 -q -o " + file("f.ply").string()).exit_code, 0);
  // A bounded piece of a plane is fine.
  EXPECT_EQ(run("implicit --shape-file " +
                write("piece.json", R"({"intersection": [{"plane": {}}, {"box": {"a": 0.5, "b": 0.5, "c": 0.5}}]})")
                    .string() +
                " -q -o " + file("p.ply").string())
                .exit_code,
            0);
  // A legal shape that would take too long ends at its time budget with a message.
  const ProgramRun slow = run("implicit torus --facet-size 0.002 --time-limit 1 -o " + file("t.ply").string());
  EXPECT_EQ(slow.exit_code, 1);
  EXPECT_EQ(slow.err,
            "error: implicit: polygonizing ran out of its time budget (--time-limit SECONDS raises it; 0: none)\n");
  EXPECT_FALSE(fs::exists(file("t.ply")));
  // Sizes beyond what a mesh can index are usage errors, not undefined behaviour.
  EXPECT_EQ(run("generate sphere --resolution 2147483647 -o " + file("g.ply").string()).exit_code, 2);
}

// The pixels that are not background (black), and their bounding box.
struct Silhouette {
  int left = 0, right = -1, top = 0, bottom = -1;  // pixel bounds, inclusive
  std::size_t covered = 0;
  double width = 0, height = 0, fill = 0;  // the box as fractions of the image, and how much of it is covered
};
template <class Each>
Silhouette silhouette_of(const shading::Image& image, const Each& each) {
  Silhouette s{image.width, -1, image.height, -1};
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      if (p[0] + p[1] + p[2] == 0) continue;
      ++s.covered;
      s.left = std::min(s.left, x), s.right = std::max(s.right, x);
      s.top = std::min(s.top, y), s.bottom = std::max(s.bottom, y);
      each(x, y);
    }
  if (s.right < 0) return {};
  s.width = double(s.right - s.left + 1) / image.width;
  s.height = double(s.bottom - s.top + 1) / image.height;
  s.fill = static_cast<double>(s.covered) / (double(s.right - s.left + 1) * (s.bottom - s.top + 1));
  return s;
}
Silhouette silhouette_of(const shading::Image& image) {
  return silhouette_of(image, [](int, int) {});
}

TEST_F(Cli, TheDefaultPreviewLooksAtAMeshFromThreeQuartersAndFillsTheFrame) {
  const std::string cube = NORMALS_DATA_DIR "/meshes/cube.obj";
  ASSERT_EQ(run("render " + cube + " -o " + file("iso.png").string() + " --size 256x256").exit_code, 0);
  const Silhouette iso = silhouette_of(shading::read_png(file("iso.png").string()));
  // A hexagon fills 3/4 of its bounding box where a square fills all of it; it spans most of the frame.
  EXPECT_GT(iso.fill, 0.65);
  EXPECT_LT(iso.fill, 0.85);
  EXPECT_GT(iso.width, 0.75);
  EXPECT_GT(iso.height, 0.75);
  ASSERT_EQ(run("render " + cube + " -o " + file("front.png").string() + " --size 256x256 --view front").exit_code, 0);
  const Silhouette front = silhouette_of(shading::read_png(file("front.png").string()));
  EXPECT_GT(front.fill, 0.97);  // face-on: a square
  EXPECT_EQ(run("render " + cube + " -o " + file("a.png").string() + " --size 64x64 --view 30,20").exit_code, 0);
  const ProgramRun bad = run("render " + cube + " -o " + file("b.png").string() + " --view sideways");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, std::string("error: --view: expected ") + shading::view_names + "\nRun with --help for usage.\n");
}

TEST_F(Cli, NormalsAsColoursDecodeBackToTheSpheresNormals) {
  ASSERT_EQ(run("generate sphere --resolution 96 -q -o " + file("s.obj").string()).exit_code, 0);
  ASSERT_EQ(run("render " + file("s.obj").string() + " --color normals --view front --size 256x256 -o " +
                file("n.png").string())
                .exit_code,
            0);
  const shading::Image image = shading::read_png(file("n.png").string());
  const auto decoded = [&](int x, int y) {
    const std::uint8_t* p = image.pixel(x, y);
    return Vec3d{p[0] / 127.5 - 1, p[1] / 127.5 - 1, p[2] / 127.5 - 1};
  };
  bool all_unit_and_facing = true;
  const Silhouette disc = silhouette_of(image, [&](int x, int y) {
    const Vec3d n = decoded(x, y);
    // Unit to the colours' 8 bits, and seen from the front every normal faces the camera.
    if (std::fabs(length(n) - 1) > 0.03 || n.z < -0.02) {
      ADD_FAILURE() << "pixel " << x << " " << y << ": " << n.x << " " << n.y << " " << n.z;
      all_unit_and_facing = false;
    }
  });
  ASSERT_TRUE(all_unit_and_facing);
  ASSERT_GT(disc.covered, 256u * 256 / 2);
  const int left = disc.left, right = disc.right, top = disc.top, bottom = disc.bottom;
  const int cx = (left + right) / 2, cy = (top + bottom) / 2;
  EXPECT_LT(testing::angle_between(decoded(cx, cy), {0, 0, 1}), 0.05);
  // Towards the outline the normals turn to +x at the right, +y at the top (row 0 is the top).
  EXPECT_GT(decoded(right - 2, cy).x, 0.8);
  EXPECT_GT(decoded(cx, top + 2).y, 0.8);
  EXPECT_LT(decoded(left + 2, cy).x, -0.8);
}

TEST_F(Cli, PreviewWritesOneLabelledSheetOfFourPanels) {
  const std::string cube = NORMALS_DATA_DIR "/meshes/cube.obj";
  const ProgramRun r = run("preview " + cube + " --size 256 -o " + file("sheet.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, file("sheet.png").string() +
                       ": 8 vertices, 6 faces; at 30 degrees 12 sharp and 0 boundary edges; 0 fallback, 0 undefined, 0 "
                       "isolated vertices\n");
  const shading::Image sheet = shading::read_png(file("sheet.png").string());
  ASSERT_EQ(sheet.width, 512);
  ASSERT_EQ(sheet.height, 512 + 32);
  // Every panel shows the cube: lit yellow in the first three, the normals' colours in the fourth.
  for (int panel = 0; panel < 4; ++panel) {
    const int x0 = (panel % 2) * 256, y0 = 32 + (panel / 2) * 256;
    std::size_t cube_pixels = 0, pure_normal_colours = 0;
    for (int y = y0 + 40; y < y0 + 256; ++y)
      for (int x = x0; x < x0 + 256; ++x) {
        const std::uint8_t* p = sheet.pixel(x, y);
        cube_pixels += p[0] > 60 && std::abs(p[0] - p[2]) > 40;
        // A face normal along an axis: one channel 255 or 0, the others 128.
        const auto mid = [](int v) { return std::abs(v - 128) <= 2; };
        pure_normal_colours += (mid(p[0]) + mid(p[1]) + mid(p[2])) == 2;
      }
    EXPECT_GT(cube_pixels, 10000u) << "panel " << panel;
    if (panel == 3) {
      EXPECT_GT(pure_normal_colours, 20000u);
    }
  }
  EXPECT_EQ(run("preview " + cube + " --size 10 -o " + file("x.png").string()).exit_code, 2);
  const ProgramRun missing = run("preview " + file("none.obj").string() + " -o " + file("x.png").string());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("none.obj"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(file("x.png")));
}

TEST_F(Cli, ColourViewsAndEdgeLinesRefuseWhatTheyCannotShow) {
  const std::string cube = NORMALS_DATA_DIR "/meshes/cube.obj";
  // Each view draws the cube: most of the frame covered, in more than one colour.
  for (const char* view :
       {"status", "error --against uniform", "confidence", "normals --edges all", "lit --edges sharp,boundary"}) {
    ASSERT_EQ(run("render " + cube + " --size 64x64 --color " + std::string(view) + " -o " + file("v.png").string())
                  .exit_code,
              0)
        << view;
    const shading::Image image = shading::read_png(file("v.png").string());
    std::set<std::uint32_t> colours;
    const Silhouette s = silhouette_of(image, [&](int x, int y) {
      const std::uint8_t* p = image.pixel(x, y);
      colours.insert(std::uint32_t{p[0]} << 16 | std::uint32_t{p[1]} << 8 | p[2]);
    });
    EXPECT_GT(s.covered, 64u * 64 / 3) << view;
    EXPECT_GT(colours.size(), 2u) << view;
  }
  const ProgramRun edges = run("render " + cube + " --edges creases -o " + file("v.png").string());
  EXPECT_EQ(edges.exit_code, 2);
  EXPECT_EQ(
      edges.err,
      "error: --edges: expected sharp, boundary, non-manifold or all, not 'creases'\nRun with --help for usage.\n");
  const ProgramRun against = run("render " + cube + " --color error --against best -o " + file("v.png").string());
  EXPECT_EQ(against.exit_code, 2);
  EXPECT_NE(against.err.find("--against"), std::string::npos) << against.err;
  const ProgramRun own = run("render " + cube + " --color error -o " + file("w.png").string());
  EXPECT_EQ(own.exit_code, 1);
  EXPECT_EQ(own.err,
            std::string("error: ") + cube + " has no normals of its own to compare with: name a method instead\n");
  EXPECT_FALSE(fs::exists(file("w.png")));
  const ProgramRun shader = run("render " + cube + " --color status --path shader -o " + file("w.png").string());
  EXPECT_EQ(shader.exit_code, 2);
}

// What `compute` writes, the error view against the file's own normals shows as zero: the same method.
TEST_F(Cli, ErrorViewOfTheNormalsComputeWroteIsZero) {
  ASSERT_EQ(run("generate torus --tessellation irregular --resolution 24 -q -o " + file("t.obj").string()).exit_code,
            0);
  ASSERT_EQ(run("compute " + file("t.obj").string() + " -w max -o " + file("n.obj").string()).exit_code, 0);
  ASSERT_EQ(
      run("render " + file("n.obj").string() + " --color error -w max --size 128x128 -o " + file("zero.png").string())
          .exit_code,
      0);
  ASSERT_EQ(run("render " + file("n.obj").string() + " --color error -w uniform --size 128x128 -o " +
                file("some.png").string())
                .exit_code,
            0);
  // Zero: every surface pixel the colour map's bottom (0.1, 0.1, 0.5); otherwise far more colours than that.
  const auto bottom_colour_share = [](const shading::Image& image) {
    std::size_t bottom = 0, covered = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width * 3 / 4; ++x) {  // left of the colour bar
        const std::uint8_t* p = image.pixel(x, y);
        if (p[0] + p[1] + p[2] == 0 || (p[0] > 200 && p[1] > 200)) continue;  // background, text
        ++covered;
        bottom += std::abs(p[0] - 26) <= 2 && std::abs(p[1] - 26) <= 2 && std::abs(p[2] - 128) <= 2;
      }
    return covered ? static_cast<double>(bottom) / static_cast<double>(covered) : 0.0;
  };
  EXPECT_GT(bottom_colour_share(shading::read_png(file("zero.png").string())), 0.99);
  EXPECT_LT(bottom_colour_share(shading::read_png(file("some.png").string())), 0.5);
}

}  // namespace
}  // namespace normals
