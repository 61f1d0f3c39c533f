// What hostile or damaged input must not do: wrong answers with exit 0, reads past a buffer or outside the
// input's folder, memory amplification, a SIGBUS when the mapped input shrinks.
#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/stat.h>

#include "normals/io/file_io.h"
#include "normals/io/file_normals.h"
#include "normals/io/io_error.h"
#include "normals/io/mesh_file.h"
#include "normals/io/ply.h"
#include "normals/vertex_normals.h"
#include "test_support.h"

namespace normals {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("normals_hostile_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

TEST(HostileInput, ByteOrderMarkIsSkippedNotAStatement) {
  // Before: the mark made the first line an unknown statement, every index shifted, and the normals came out
  // wrong with exit 0.
  const io::MeshFile file = io::read_mesh_file(NORMALS_DATA_DIR "/io/obj/byte_order_mark.obj");
  EXPECT_TRUE(file.warnings.empty());
  ASSERT_EQ(file.mesh().vertex_count(), 4u);
  EXPECT_EQ(file.mesh().positions[0], (Vec3d{0, 0, 0}));
  for (const Vec3d& n : per_vertex_normals(file.mesh())) EXPECT_EQ(n, (Vec3d{0, 0, 1}));
}

TEST(HostileInput, PrimitivesSharingAnAccessorAreReadOnce) {
  // 2000 primitives over one 300-vertex accessor and one index accessor: one copy of the geometry, not 2000.
  const io::MeshFile file = io::read_mesh_file(NORMALS_DATA_DIR "/io/gltf/shared_accessor.gltf");
  const auto& gltf = std::get<io::GltfDocument>(file.document);
  EXPECT_EQ(file.mesh().vertex_count(), 300u);
  EXPECT_EQ(file.mesh().face_count(), 298u);
  ASSERT_EQ(gltf.primitives.size(), 2000u);
  for (const io::GltfPrimitive& p : gltf.primitives) {
    EXPECT_EQ(p.first_vertex, 0u);
    EXPECT_EQ(p.face_count, 298u);
  }
}

TEST(HostileInput, BuffersResolveOnlyInsideTheModelsFolder) {
  // A buffer in the current directory (tinygltf also searches it) or beside the folder is not read.
  const fs::path dir = scratch("model");
  fs::create_directories(dir);
  const std::string positions(36, '\0');
  std::ofstream(dir.parent_path() / "outside.bin", std::ios::binary) << positions;
  std::ofstream(dir / "inside.bin", std::ios::binary) << positions;
  const auto model = [&](const std::string& uri) {
    const fs::path path = dir / "m.gltf";
    std::ofstream(path) << R"({"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
                        << R"("buffers":[{"byteLength":36,"uri":")" << uri << R"("}],)"
                        << R"("bufferViews":[{"buffer":0,"byteLength":36}],)"
                        << R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}]})";
    return path.string();
  };
  EXPECT_NO_THROW(io::read_gltf(io::read_file(model("inside.bin")), model("inside.bin"), false));
  EXPECT_EQ(testing::error_message(
                [&] { io::read_gltf(io::read_file(model("../outside.bin")), model("../outside.bin"), false); }),
            model("../outside.bin") + ": not a readable glTF file: File not found : ../outside.bin");
  const fs::path previous = fs::current_path();
  fs::current_path(dir.parent_path());
  const std::string in_cwd = model("outside.bin");
  EXPECT_EQ(testing::error_message([&] { io::read_gltf(io::read_file(in_cwd), in_cwd, false); }),
            in_cwd + ": not a readable glTF file: File not found : outside.bin");
  fs::current_path(previous);
  fs::remove_all(dir.parent_path());
}

TEST(HostileInput, RequiredExtensionsThatChangeTheGeometryAreRefusedByName) {
  // A compressed primitive's accessors hold no data (refused as such) or a placeholder the decoder replaces:
  // read as it stood, the placeholder's normals were written back with exit 0. Here three points at 0.
  const auto model = [](const std::string& required) {
    return R"({"asset":{"version":"2.0"},"extensionsUsed":[")" + required + R"("],"extensionsRequired":[")" + required +
           R"("],"meshes":[{"primitives":[{"attributes":{"POSITION":0},"extensions":{")" + required +
           R"(":{"bufferView":0,"attributes":{"POSITION":0}}}}]}],)" +
           R"("buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,)" + std::string(48, 'A') +
           R"("}],"bufferViews":[{"buffer":0,"byteLength":36}],)" +
           R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}]})";
  };
  EXPECT_EQ(testing::error_message([&] { io::read_gltf(model("KHR_draco_mesh_compression"), "d.gltf", false); }),
            "d.gltf: requires the extension KHR_draco_mesh_compression, which this reader does not support "
            "(compressed geometry: decompress it first, e.g. gltf-transform copy)");
  EXPECT_EQ(testing::error_message([&] { io::read_gltf(model("EXT_unknown_thing"), "u.gltf", false); }),
            "u.gltf: requires the extension EXT_unknown_thing, which this reader does not support");
  // Required but harmless to the geometry: read.
  const io::GltfDocument kept = io::read_gltf(model("KHR_materials_unlit"), "m.gltf", false);
  EXPECT_EQ(kept.mesh.vertex_count(), 3u);
  // Draco used but not required: the accessors are a full copy, read, with a warning that Draco decoders will
  // not see the new normals.
  std::string used = model("KHR_draco_mesh_compression");
  used.erase(used.find(R"("extensionsRequired")"),
             std::string(R"("extensionsRequired":["KHR_draco_mesh_compression"],)").size());
  const io::GltfDocument fallback = io::read_gltf(used, "f.gltf", false);
  EXPECT_EQ(fallback.mesh.vertex_count(), 3u);
  ASSERT_EQ(fallback.warnings.size(), 1u);
  EXPECT_EQ(fallback.warnings[0],
            " mesh 0 primitive 0: also Draco-compressed; the new normals go to its uncompressed "
            "accessors, not to the compressed stream that Draco decoders read");
}

TEST(HostileInput, AMappedFileThatShrinksIsAnErrorNotASignal) {
  const fs::path path = scratch("shrinking.bin");
  std::ofstream(path, std::ios::binary) << std::string(1 << 20, 'x');
  const auto contents = io::FileContents::open(path.string());
  ASSERT_EQ(::truncate(path.c_str(), 0), 0);
  std::size_t sum = 0;
  for (const char c : contents->view()) sum += static_cast<unsigned char>(c);  // SIGBUS before the guard
  EXPECT_LT(sum, std::size_t{'x'} << 20);                                      // the vanished pages read as zeros
  EXPECT_TRUE(contents->changed());
  fs::remove_all(path.parent_path());
}

// The resident file-backed memory of this process, from /proc/self/status (kB).
std::size_t resident_file_kb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("RssFile:", 0) == 0) return std::stoul(line.substr(8));
  return 0;
}

// Releasing a mapped file's pages lets go of them (the process's resident memory drops) and changes no byte;
// mapping ahead changes none either; a range outside the mapping, or owned bytes, are left alone.
TEST(HostileInput, AReleasedMappingReadsTheSameBytes) {
  const fs::path path = scratch("released.bin");
  std::string bytes(64u << 20, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>('a' + i % 23);
  std::ofstream(path, std::ios::binary) << bytes;
  const auto contents = io::FileContents::open(path.string());
  const std::string_view view = contents->view();
  ASSERT_EQ(view, bytes);
  const std::size_t before = resident_file_kb();
  contents->release(view.substr(12345, view.size() - 20000));  // unaligned: the whole pages inside
  EXPECT_LT(resident_file_kb() + 40000, before);               // 64 MiB mapped, most of it let go
  EXPECT_EQ(view, bytes);                                      // read again: the same bytes
  contents->release(view);
  contents->map_ahead(view.substr(1000, 5u << 20));
  EXPECT_EQ(view, bytes);
  contents->release(bytes);  // not inside the mapping: ignored
  const auto held = io::FileContents::hold("abc");
  held->release(held->view());
  held->map_ahead(held->view());
  EXPECT_EQ(held->view(), "abc");
  fs::remove_all(path.parent_path());
}

TEST(HostileInput, SameFileIsFoundByInodeNotByName) {
  const fs::path path = scratch("a.obj");
  std::ofstream(path) << "v 0 0 0\n";
  const fs::path link = scratch("b.obj");
  fs::remove(link);
  fs::create_symlink(path, link);
  EXPECT_TRUE(io::same_file(path.string(), (path.parent_path() / "." / "a.obj").string()));
  EXPECT_TRUE(io::same_file(path.string(), link.string()));
  EXPECT_FALSE(io::same_file(path.string(), "-"));
  fs::remove_all(path.parent_path());
}

TEST(HostileInput, AHugePolygonCostsLinearTime) {
  // One face of 200000 corners: every vertex's normal is the face's, found once (before: the face's normal
  // was recomputed at each corner, minutes of work).
  PolygonMesh mesh;
  std::vector<Index> face;
  constexpr int k = 200000;
  for (int i = 0; i < k; ++i) {
    const double a = 2 * 3.14159265358979323846 * i / k;
    mesh.positions.push_back({std::cos(a), std::sin(a), 0});
    face.push_back(static_cast<Index>(i));
  }
  mesh.add_face(face);
  NormalsReport report;
  const std::vector<Vec3d> normals = per_vertex_normals(mesh, {}, &report);
  for (const Vec3d& n : normals) ASSERT_EQ(n, (Vec3d{0, 0, 1}));
}

TEST(HostileInput, APlyHeaderOfManyPropertiesCostsLinearTime) {
  std::string text = "ply\nformat ascii 1.0\nelement vertex 3\n";
  constexpr int k = 200000;
  for (int i = 0; i < k; ++i) text += "property uchar p" + std::to_string(i) + "\n";
  text +=
      "property float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n";
  std::string zeros;
  for (int i = 0; i < k; ++i) zeros += "0 ";
  text += zeros + "0 0 0\n" + zeros + "1 0 0\n" + zeros + "0 1 0\n3 0 1 2\n";
  const io::PlyDocument document = io::read_ply(text, "many.ply");
  EXPECT_EQ(document.elements[0].properties.size(), std::size_t{k + 3});
  EXPECT_EQ(document.mesh.positions[1], (Vec3d{1, 0, 0}));
  // A name declared twice is still found.
  EXPECT_EQ(testing::error_message([] {
              io::read_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header\n",
                           "twice.ply");
            }),
            "twice.ply:5: property 'x' declared twice");
}

TEST(HostileInput, ABufferNamingAFifoIsRefusedNotWaitedOn) {
  const fs::path dir = scratch("fifo");
  fs::create_directories(dir);
  ASSERT_EQ(::mkfifo((dir / "buffer.bin").c_str(), 0600), 0);
  const fs::path path = dir / "m.gltf";
  std::ofstream(path)
      << R"({"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
      << R"("buffers":[{"byteLength":36,"uri":"buffer.bin"}],"bufferViews":[{"buffer":0,"byteLength":36}],)"
      << R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],)"
      << R"("images":[{"uri":"buffer.bin"}]})";
  EXPECT_EQ(testing::error_message([&] { io::read_mesh_file(path.string()); }),
            path.string() + ": not a readable glTF file: File not found : buffer.bin");
  fs::remove_all(dir.parent_path());
}

TEST(HostileInput, WeldingCoordinatesNearTheDoubleRangeWorks) {
  // The bounding-box diagonal overflows: a relative tolerance cannot be scaled, so the weld is exact.
  PolygonMesh mesh;
  mesh.positions = {{-1.7e308, 0, 0}, {1.7e308, 0, 0}, {0, 1, 0}, {1.7e308, 0, 0}};
  mesh.add_face({0, 1, 2});
  mesh.add_face({2, 1, 3});
  io::NormalsRequest request;
  request.weld = 1e-3;
  const io::FileNormals result = io::compute_file_normals(io::make_mesh_file(mesh, io::FileFormat::ply), request);
  EXPECT_EQ(result.report.welded_vertices, 1u);
  for (const Vec3d& n : result.normals.values) EXPECT_TRUE(is_finite(n));
}

// glTF holds positions as floats: a mesh too large for them, or too small (its coordinates among float's
// subnormals: a triangle 1e-46 across was written as a point, exit 0), is refused and nothing is written.
TEST(HostileInput, GltfRefusesPositionsFloatCannotHold) {
  EXPECT_TRUE(float_holds(BoundingBox{}));
  EXPECT_TRUE(float_holds(BoundingBox{{1e-50, 0, 0}, {1e-50, 0, 0}}));  // one point: no extent to lose
  EXPECT_TRUE(float_holds(BoundingBox{{0, 0, 0}, {1e-31, 0, 0}}));
  EXPECT_FALSE(float_holds(BoundingBox{{0, 0, 0}, {9e-32, 0, 0}}));
  EXPECT_TRUE(float_holds(BoundingBox{{-3.4e38, 0, 0}, {0, 0, 0}}));
  EXPECT_FALSE(float_holds(BoundingBox{{-3.5e38, 0, 0}, {0, 0, 0}}));
  for (const auto& [size, message] :
       {std::pair{1e-46,
                  "glTF stores positions as floats: this mesh is smaller than they can hold (about 1e-31 "
                  "across): rescale it"},
        std::pair{1e39, "glTF stores positions as floats: a vertex at (1e+39, 0, 0) is beyond their range"}}) {
    PolygonMesh mesh;
    mesh.positions = {{0, 0, 0}, {size, 0, 0}, {0, size, 0}};
    mesh.add_face({0, 1, 2});
    const io::MeshFile file = io::make_mesh_file(mesh, io::FileFormat::obj);
    const io::FileNormals normals = io::compute_file_normals(file, {});
    const fs::path out = scratch("tiny.gltf");
    try {
      io::write_mesh_file(out.string(), file, io::FileFormat::gltf, normals.normals);
      ADD_FAILURE() << "written: " << size;
    } catch (const io::IoError& e) {
      EXPECT_EQ(std::string(e.what()), out.string() + ": " + message);
    }
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace
}  // namespace normals
