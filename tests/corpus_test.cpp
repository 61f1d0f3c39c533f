// Round trips over the corpus in data/io/: every file read, written back with normals, and read again gives
// the same elements, attributes, groups and statements, plus the normals.
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#define TINYGLTF_NO_STB_IMAGE  // as the library includes it
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>

#include "normals/io/file_io.h"
#include "normals/io/file_normals.h"
#include "normals/io/gltf.h"
#include "normals/io/io_error.h"
#include "normals/io/mesh_file.h"
#include "normals/io/obj.h"
#include "normals/io/ply.h"

namespace normals::io {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> corpus() {
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(NORMALS_DATA_DIR "/io"))
    // Mesh files only: a glTF's .bin buffer and .png texture lie beside it.
    if (entry.is_regular_file() && format_from_extension(entry.path().string()))
      files.push_back(fs::relative(entry.path(), NORMALS_DATA_DIR "/io").string());
  std::sort(files.begin(), files.end());
  return files;
}

class Corpus : public ::testing::TestWithParam<std::string> {};

// Distinct normals, so that a writer mixing them up is caught.
NormalsAttribute numbered_normals(std::size_t vertices) {
  NormalsAttribute normals;
  for (std::size_t v = 0; v < vertices; ++v) normals.values.push_back(normalized_or_zero(Vec3d{1, double(v), 0.5}));
  return normals;
}

// Each statement on its own (runs expanded): kind and raw text, normals left out.
std::vector<std::pair<ObjStatementKind, std::string_view>> single_statements(const ObjDocument& document) {
  std::vector<std::pair<ObjStatementKind, std::string_view>> singles;
  for (const ObjStatement& s : document.statements)
    if (s.kind != ObjStatementKind::normal)
      for_each_statement(document, s, [&](const ObjLine& line) { singles.emplace_back(s.kind, line.raw); });
  return singles;
}

void expect_same_statements(const ObjDocument& before, const ObjDocument& after) {
  const auto kept = single_statements(before);
  const auto written = single_statements(after);
  ASSERT_EQ(written.size(), kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    EXPECT_EQ(written[i].first, kept[i].first);
    // Everything but faces (rewritten with normal references) is kept verbatim.
    if (kept[i].first != ObjStatementKind::face) {
      EXPECT_EQ(written[i].second, kept[i].second);
    }
  }
}

void expect_same_elements(const PlyDocument& before, const PlyDocument& after) {
  ASSERT_EQ(before.elements.size(), after.elements.size());
  for (std::size_t e = 0; e < before.elements.size(); ++e) {
    const PlyElement& a = before.elements[e];
    const PlyElement& b = after.elements[e];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.count, b.count);
    for (const PlyProperty& p : a.properties) {
      if (p.name == "nx" || p.name == "ny" || p.name == "nz") continue;
      const PlyProperty* q = b.find(p.name);
      ASSERT_NE(q, nullptr) << a.name << "." << p.name;
      EXPECT_EQ(q->type, p.type) << p.name;
      EXPECT_EQ(q->is_list, p.is_list) << p.name;
      EXPECT_EQ(q->values, p.values) << p.name;
      EXPECT_EQ(q->list_offsets, p.list_offsets) << p.name;
    }
  }
  ASSERT_EQ(before.header_lines.size(), after.header_lines.size());
  for (std::size_t i = 0; i < before.header_lines.size(); ++i) {
    EXPECT_EQ(before.header_lines[i].text, after.header_lines[i].text);
    EXPECT_EQ(before.header_lines[i].before_element, after.header_lines[i].before_element);
  }
}

TEST_P(Corpus, RoundTripKeepsEverythingAndAddsNormals) {
  const MeshFile file = read_mesh_file(std::string(NORMALS_DATA_DIR) + "/io/" + GetParam());
  const PolygonMesh& mesh = file.mesh();
  const NormalsAttribute normals = numbered_normals(mesh.vertex_count());
  const bool gltf = file.format == FileFormat::gltf || file.format == FileFormat::glb;
  const FileFormat out_format = file.format == FileFormat::obj || gltf ? file.format : FileFormat::ply;
  std::string bytes;
  write_mesh(file, out_format, normals, {}, bytes);
  if (gltf) {
    const GltfDocument again = read_gltf(bytes, "again", file.format == FileFormat::glb);
    EXPECT_EQ(again.mesh.positions, mesh.positions);
    EXPECT_EQ(again.mesh.face_indices, mesh.face_indices);
    std::vector<Vec3d> in_float;
    for (const Vec3d& n : normals.values)
      in_float.push_back({static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)});
    EXPECT_EQ(again.normals, in_float);
    // Everything but the added normals is the same model: compare the JSON, NORMAL attributes removed and
    // accessors named by what they hold (the replaced ones are gone, so the others are renumbered).
    const auto json_of = [&](const std::string& content) {
      std::string text = content;
      if (file.format == FileFormat::glb) {
        std::uint32_t length;
        std::memcpy(&length, content.data() + 12, 4);
        text = content.substr(20, length);
      }
      nlohmann::json j = nlohmann::json::parse(text);
      const auto described = [&](const nlohmann::json& index) {
        nlohmann::json a = j["accessors"][index.get<std::size_t>()];
        a.erase("bufferView");
        a.erase("byteOffset");
        return a;
      };
      for (auto& m : j["meshes"])
        for (auto& p : m["primitives"]) {
          p["attributes"].erase("NORMAL");
          for (auto& [name, index] : p["attributes"].items()) index = described(index);
          if (p.contains("indices")) p["indices"] = described(p["indices"]);
          if (!p.contains("mode")) p["mode"] = 4;  // the default, which tinygltf writes out
        }
      return j;
    };
    const nlohmann::json before = json_of(read_file(std::string(NORMALS_DATA_DIR) + "/io/" + GetParam()));
    const nlohmann::json after = json_of(bytes);
    for (const char* key : {"asset", "scene", "scenes", "nodes", "materials", "meshes", "extras"}) {
      EXPECT_EQ(after.contains(key), before.contains(key)) << key;
      if (after.contains(key) && before.contains(key)) {
        EXPECT_EQ(after.at(key), before.at(key)) << key;
      }
    }
  } else if (out_format == FileFormat::obj) {
    const ObjDocument again = read_obj(bytes, "again.obj");
    const auto& before = std::get<ObjDocument>(file.document);
    EXPECT_EQ(again.mesh.positions, mesh.positions);
    EXPECT_EQ(again.mesh.face_offsets, mesh.face_offsets);
    EXPECT_EQ(again.mesh.face_indices, mesh.face_indices);
    EXPECT_EQ(again.corner_texcoords, before.corner_texcoords);
    EXPECT_EQ(again.face_smoothing_groups, before.face_smoothing_groups);
    EXPECT_EQ(again.normals, normals.values);
    EXPECT_TRUE(again.normals_by_vertex);  // f v//v: each corner's vn is its vertex's
    EXPECT_TRUE(again.corner_normals.empty());
    expect_same_statements(before, again);
  } else {
    const PlyDocument again = read_ply(bytes, "again.ply");
    EXPECT_EQ(again.mesh.positions, mesh.positions);
    EXPECT_EQ(again.mesh.face_indices, mesh.face_indices);
    ASSERT_EQ(again.normals.size(), mesh.vertex_count());
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      // Written as float unless the positions are double.
      const bool as_double = again.find("vertex")->find("nx")->type == PlyType::float64;
      const Vec3d n = normals.values[v];
      const Vec3d in_float{static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)};
      EXPECT_EQ(again.normals[v], (as_double ? n : in_float));
    }
    if (const auto* ply = std::get_if<PlyDocument>(&file.document)) {
      expect_same_elements(*ply, again);
      EXPECT_EQ(again.encoding, ply->encoding);
    } else {
      EXPECT_EQ(again.encoding, PlyEncoding::binary_little_endian);  // OFF and STL become binary PLY
    }
  }
}

INSTANTIATE_TEST_SUITE_P(DataIo, Corpus, ::testing::ValuesIn(corpus()), [](const auto& test_info) {
  std::string name = test_info.param;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
});

TEST(Corpus, CoversEveryFormat) {
  std::set<std::string> extensions;
  for (const std::string& f : corpus()) extensions.insert(fs::path(f).extension().string());
  EXPECT_EQ(extensions, (std::set<std::string>{".glb", ".gltf", ".obj", ".off", ".ply", ".stl"}));
}

// .gltf or .glb bytes as tinygltf loads them.
tinygltf::Model loaded_gltf(const std::string& bytes, bool binary) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string error, warning;
  const auto data = reinterpret_cast<const unsigned char*>(bytes.data());
  const bool ok =
      binary
          ? loader.LoadBinaryFromMemory(&model, &error, &warning, data, static_cast<unsigned>(bytes.size()))
          : loader.LoadASCIIFromString(&model, &error, &warning, bytes.data(), static_cast<unsigned>(bytes.size()), "");
  EXPECT_TRUE(ok) << error;
  return model;
}

// A primitive's float attribute of N components at each of its corners, through its indices.
template <std::size_t N>
std::vector<std::array<float, N>> corner_values(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                                                const char* attribute) {
  const auto element = [&](int accessor_index, std::size_t i) {
    const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(accessor_index)];
    const tinygltf::BufferView& v = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
    const std::size_t size = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(a.componentType) *
                                                      tinygltf::GetNumComponentsInType(a.type));
    return model.buffers[static_cast<std::size_t>(v.buffer)].data.data() + v.byteOffset + a.byteOffset +
           i * (v.byteStride ? v.byteStride : size);
  };
  const tinygltf::Accessor& indices = model.accessors[static_cast<std::size_t>(primitive.indices)];
  std::vector<std::array<float, N>> result;
  for (std::size_t i = 0; i < indices.count; ++i) {
    const unsigned char* at = element(primitive.indices, i);
    std::uint32_t index = 0;
    if (indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) index = *at;
    if (indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
      std::uint16_t i16;
      std::memcpy(&i16, at, 2);
      index = i16;
    }
    if (indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) std::memcpy(&index, at, 4);
    std::array<float, N> value;
    std::memcpy(value.data(), element(primitive.attributes.at(attribute), index), 4 * N);
    result.push_back(value);
  }
  return result;
}

// The first primitive's TEXCOORD_0 at each of its corners.
std::vector<std::array<float, 2>> corner_texcoords(const std::string& bytes, bool binary) {
  const tinygltf::Model model = loaded_gltf(bytes, binary);
  if (model.meshes.empty()) return {};
  return corner_values<2>(model, model.meshes[0].primitives[0], "TEXCOORD_0");
}

// Per-corner normals in glTF: each corner of every triangle its own normal (crease 0 on a non-planar quad and
// a strip), so every primitive's vertices split; read back, each corner must show its normal and its vertex's
// position and texture coordinate, in both .gltf and .glb.
TEST(GltfWriter, CornerNormalsSplitVerticesAndCarryEveryAttribute) {
  for (const char* name : {"quad.gltf", "quad.glb"}) {
    const MeshFile file = read_mesh_file(std::string(NORMALS_DATA_DIR) + "/io/gltf/" + name);
    const PolygonMesh& mesh = file.mesh();
    const auto& document = std::get<GltfDocument>(file.document);
    NormalsAttribute normals;
    for (std::size_t c = 0; c < mesh.corner_count(); ++c) {
      normals.values.push_back(normalized_or_zero(Vec3d{1, static_cast<double>(c), 2}));
      normals.corner_values.push_back(static_cast<Index>(c));
    }
    std::string bytes;
    write_mesh(file, file.format, normals, {}, bytes);
    const GltfDocument again = read_gltf(bytes, "again", file.format == FileFormat::glb);
    ASSERT_EQ(again.mesh.corner_count(), mesh.corner_count()) << name;
    ASSERT_EQ(again.normals.size(), again.mesh.vertex_count()) << name;
    ASSERT_EQ(again.primitives.size(), document.primitives.size());
    for (std::size_t c = 0; c < mesh.corner_count(); ++c) {
      const Index v = again.mesh.face_indices[c];
      const Vec3d n = normals.values[c];
      EXPECT_EQ(again.normals[v], (Vec3d{static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)}))
          << name << " corner " << c;
      EXPECT_EQ(again.mesh.positions[v], mesh.positions[mesh.face_indices[c]]) << name << " corner " << c;
    }
    // Every corner of a triangle was given its own normal: as many vertices as corners (the quad's shared
    // diagonal, the strip's shared edges all split).
    EXPECT_EQ(again.mesh.vertex_count(), mesh.corner_count()) << name;
    // The texture coordinates went with their vertices: the first primitive's per-corner coordinates, read
    // with tinygltf itself, are the same before and after.
    EXPECT_EQ(
        corner_texcoords(bytes, file.format == FileFormat::glb),
        corner_texcoords(read_file(std::string(NORMALS_DATA_DIR) + "/io/gltf/" + name), file.format == FileFormat::glb))
        << name;
  }
}

// Reoriented faces in glTF (--write-oriented): the primitives' index lists are rewritten from the mesh, strips
// and fans included, and read back as the flipped faces.
TEST(GltfWriter, ReorientedFacesAreWrittenAsNewIndexLists) {
  MeshFile file = read_mesh_file(std::string(NORMALS_DATA_DIR) + "/io/gltf/quad.gltf");
  std::vector<std::uint8_t> flipped(file.mesh().face_count(), 0);
  for (std::size_t f = 0; f < flipped.size(); f += 2) flipped[f] = 1;
  flip_faces(file, flipped);
  const PolygonMesh& mesh = file.mesh();
  std::vector<Vec3d> values(mesh.vertex_count(), Vec3d{0, 0, 1});
  std::string bytes;
  write_mesh(file, FileFormat::gltf, {values, {}}, {}, bytes);
  const GltfDocument again = read_gltf(bytes, "again", false);
  EXPECT_EQ(again.mesh.positions, mesh.positions);
  EXPECT_EQ(again.mesh.face_offsets, mesh.face_offsets);
  EXPECT_EQ(again.mesh.face_indices, mesh.face_indices);
  const MeshFile original = read_mesh_file(std::string(NORMALS_DATA_DIR) + "/io/gltf/quad.gltf");
  EXPECT_NE(again.mesh.face_indices, original.mesh().face_indices);
}

// The JSON and the binary chunk of a .glb, checked as the container format says (a reader of our own,
// beside tinygltf): magic, version, a JSON chunk, then a BIN chunk.
struct Glb {
  nlohmann::json json;
  std::string bin;
};
Glb parse_glb(const std::string& bytes) {
  const auto word = [&](std::size_t at) {
    std::uint32_t w = 0;
    if (at + 4 <= bytes.size()) std::memcpy(&w, bytes.data() + at, 4);
    return w;
  };
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  EXPECT_EQ(word(4), 2u);
  EXPECT_EQ(word(8), bytes.size());
  const std::uint32_t json_length = word(12);
  EXPECT_EQ(bytes.substr(16, 4), "JSON");
  Glb glb{nlohmann::json::parse(bytes.substr(20, json_length)), {}};
  const std::size_t bin_at = 20 + json_length;
  EXPECT_LE(bin_at + 8, bytes.size()) << "no BIN chunk";
  if (bin_at + 8 <= bytes.size()) {
    EXPECT_EQ(bytes.substr(bin_at + 4, 4), std::string("BIN\0", 4));
    glb.bin = bytes.substr(bin_at + 8, word(bin_at));
  }
  return glb;
}

// Every accessor is referenced by a primitive (no skins or animations here), every buffer view by an accessor
// or an image, each lies inside its buffer, and the buffers hold little besides their views (padding).
void expect_nothing_dead(const nlohmann::json& j) {
  std::set<std::size_t> accessors, views;
  for (const auto& mesh : j["meshes"])
    for (const auto& p : mesh["primitives"]) {
      for (const auto& [name, index] : p["attributes"].items()) accessors.insert(index.get<std::size_t>());
      if (p.contains("indices")) accessors.insert(p["indices"].get<std::size_t>());
    }
  EXPECT_EQ(accessors.size(), j["accessors"].size());
  for (const auto& a : j["accessors"]) views.insert(a["bufferView"].get<std::size_t>());
  if (j.contains("images"))
    for (const auto& image : j["images"])
      if (image.contains("bufferView")) views.insert(image["bufferView"].get<std::size_t>());
  EXPECT_EQ(views.size(), j["bufferViews"].size());
  std::vector<std::size_t> covered(j["buffers"].size(), 0);
  for (const auto& v : j["bufferViews"]) {
    const std::size_t b = v["buffer"], offset = v.value("byteOffset", std::size_t{0}), length = v["byteLength"];
    EXPECT_LE(offset + length, j["buffers"][b]["byteLength"].get<std::size_t>());
    covered[b] += length;
  }
  for (std::size_t b = 0; b < covered.size(); ++b)
    EXPECT_LE(j["buffers"][b]["byteLength"].get<std::size_t>(), covered[b] + 3 * j["bufferViews"].size());
}

// An exporter's box (24 vertices split for UVs and hard normals, two materials over one vertex array, a
// texture beside it; its buffer external or a data URI) written elsewhere as .glb and .gltf, with vertex and
// with crease normals: one self-contained file, nothing unreferenced, no bigger than the input and its new
// normals, the texture still reachable, and it reads back.
TEST(GltfWriter, ExporterFilesWrittenElsewhereAreSelfContainedWithNothingDead) {
  const fs::path source = fs::path(NORMALS_DATA_DIR) / "io/gltf/exporter";
  const fs::path elsewhere = fs::temp_directory_path() / ("normals_gltf_" + std::to_string(::getpid()));
  fs::create_directories(elsewhere / "sub");
  for (const char* input : {"box.gltf", "box_embedded.gltf"})
    for (const bool crease : {false, true})
      for (const char* output : {"sub/out.glb", "sub/out.gltf"}) {
        SCOPED_TRACE(std::string(input) + (crease ? " --crease 30 " : " ") + output);
        const MeshFile file = read_mesh_file((source / input).string());
        NormalsRequest request;
        if (crease) request.crease_degrees = 30;
        const FileNormals normals = compute_file_normals(file, request);
        const fs::path out = elsewhere / output;
        const FileFormat format = *format_from_extension(out.string());
        write_mesh_file(out.string(), file, format, normals.normals);
        const std::string bytes = read_file(out.string());
        nlohmann::json j;
        if (format == FileFormat::glb) {
          const Glb glb = parse_glb(bytes);
          j = glb.json;
          ASSERT_EQ(j["buffers"].size(), 1u);
          EXPECT_FALSE(j["buffers"][0].contains("uri"));
          EXPECT_GE(j["buffers"][0]["byteLength"].get<std::size_t>() + 3, glb.bin.size());
          // The input's 840 bytes less its own normals (288), plus one normal per vertex (the two primitives
          // over one vertex array share theirs).
          EXPECT_LE(glb.bin.size(), 840u - 288 + 288 + 3);
        } else {
          j = nlohmann::json::parse(bytes);
          for (const auto& b : j["buffers"]) EXPECT_TRUE(b["uri"].get<std::string>().starts_with("data:"));
        }
        expect_nothing_dead(j);
        const fs::path image = out.parent_path() / j["images"][0]["uri"].get<std::string>();
        EXPECT_TRUE(fs::exists(image) && fs::equivalent(image, source / "box.png")) << image;
        const MeshFile again = read_mesh_file(out.string());
        EXPECT_EQ(again.mesh().positions, file.mesh().positions);
        EXPECT_EQ(again.mesh().face_indices, file.mesh().face_indices);
        // Hard edges kept: every corner's normal is its face's (the file's own, split at the box's edges).
        const auto& own = std::get<GltfDocument>(file.document).normals;
        for (std::size_t c = 0; c < again.mesh().corner_count(); ++c)
          EXPECT_EQ(std::get<GltfDocument>(again.document).normals[again.mesh().face_indices[c]],
                    own[file.mesh().face_indices[c]]);
      }
  fs::remove_all(elsewhere);
}

// Each face as a comparable record: its material's name and, per corner, position and texture coordinate
// (rounded to float, as both formats hold them here), starting from its smallest corner.
using FaceRecord = std::tuple<std::string, std::vector<std::array<float, 5>>>;
std::vector<FaceRecord> face_records(const GltfDocument& d) {
  std::vector<FaceRecord> faces;
  for (const GltfPrimitive& p : d.primitives)
    for (Index f = p.first_face; f < p.first_face + p.face_count; ++f) {
      std::vector<std::array<float, 5>> corners;
      for (Index c = d.mesh.face_offsets[f]; c < d.mesh.face_offsets[f + 1]; ++c) {
        const Index v = d.mesh.face_indices[c];
        const Vec3d x = d.mesh.positions[v];
        corners.push_back({static_cast<float>(x.x), static_cast<float>(x.y), static_cast<float>(x.z),
                           static_cast<float>(d.texcoords[v][0]), static_cast<float>(d.texcoords[v][1])});
      }
      std::rotate(corners.begin(), std::min_element(corners.begin(), corners.end()), corners.end());
      faces.emplace_back(d.materials[static_cast<std::size_t>(p.material)].name, corners);
    }
  std::sort(faces.begin(), faces.end());
  return faces;
}

// glTF -> OBJ -> glTF: positions, texture coordinates (V flipped and back) and which material each face has
// survive, and so do the materials (base colour, metallic-roughness, emission, the texture); the OBJ shares its
// positions, names its objects and materials, and its .mtl beside it has the texture reachable from there.
TEST(Conversions, GltfToObjToGltfKeepsPositionsTexcoordsAndMaterials) {
  const fs::path source = fs::path(NORMALS_DATA_DIR) / "io/gltf/exporter/box.gltf";
  const fs::path folder = fs::temp_directory_path() / ("normals_convert_" + std::to_string(::getpid()));
  fs::create_directories(folder);
  const MeshFile gltf = read_mesh_file(source.string());
  std::vector<std::string> not_carried;
  WriteOptions options;
  options.not_carried = &not_carried;
  write_mesh_file((folder / "box.obj").string(), gltf, FileFormat::obj, compute_file_normals(gltf, {}).normals,
                  options);
  EXPECT_TRUE(not_carried.empty()) << not_carried.front();
  const MeshFile obj = read_mesh_file((folder / "box.obj").string());
  EXPECT_EQ(obj.mesh().vertex_count(), 8u);  // welded: glTF's 24 split vertices are 8 positions
  const std::string text = read_file((folder / "box.obj").string());
  for (const char* line : {"mtllib box.mtl\n", "o BoxMesh\n", "usemtl Red\n", "usemtl Blue\n"})
    EXPECT_NE(text.find(line), std::string::npos) << line;
  const std::string mtl = read_file((folder / "box.mtl").string());
  EXPECT_NE(mtl.find("newmtl Red\nKd 0.8 0.1 0.1\nd 1\nNs 0\nPr 1\nPm 1\nmap_Kd "), std::string::npos) << mtl;
  const std::string texture =
      mtl.substr(mtl.find("map_Kd ") + 7, mtl.find('\n', mtl.find("map_Kd ")) - mtl.find("map_Kd ") - 7);
  EXPECT_TRUE(fs::equivalent(folder / texture, source.parent_path() / "box.png")) << texture;

  write_mesh_file((folder / "again.gltf").string(), obj, FileFormat::gltf, compute_file_normals(obj, {}).normals);
  const MeshFile again = read_mesh_file((folder / "again.gltf").string());
  const auto& before = std::get<GltfDocument>(gltf.document);
  const auto& after = std::get<GltfDocument>(again.document);
  ASSERT_EQ(after.texcoords.size(), after.mesh.vertex_count());
  const std::vector<FaceRecord> a = face_records(before), b = face_records(after);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t f = 0; f < a.size(); ++f) {
    EXPECT_EQ(std::get<0>(a[f]), std::get<0>(b[f]));
    const auto& ca = std::get<1>(a[f]);
    const auto& cb = std::get<1>(b[f]);
    ASSERT_EQ(ca.size(), cb.size());
    for (std::size_t c = 0; c < ca.size(); ++c)
      for (std::size_t k = 0; k < 5; ++k) EXPECT_NEAR(ca[c][k], cb[c][k], k < 3 ? 0 : 1e-7) << f << " " << c;
  }
  EXPECT_EQ(after.mesh_names, before.mesh_names);  // the OBJ's `o` per mesh became a mesh again
  ASSERT_EQ(after.materials.size(), before.materials.size());
  for (std::size_t m = 0; m < before.materials.size(); ++m) {
    const Material &was = before.materials[m], &is = after.materials[m];
    EXPECT_EQ(is.name, was.name);
    EXPECT_EQ(is.base_color, was.base_color);
    EXPECT_EQ(is.emissive, was.emissive);
    EXPECT_EQ(is.metallic, was.metallic);
    EXPECT_EQ(is.roughness, was.roughness);
    EXPECT_EQ(was.base_color_texture.empty(), is.base_color_texture.empty());
    if (!is.base_color_texture.empty()) {
      EXPECT_TRUE(fs::equivalent(folder / is.base_color_texture, source.parent_path() / was.base_color_texture));
    }
  }
  // A file whose nodes move its meshes says the OBJ cannot carry that.
  const MeshFile quad = read_mesh_file(std::string(NORMALS_DATA_DIR) + "/io/gltf/quad.gltf");
  not_carried.clear();
  write_mesh_file((folder / "quad.obj").string(), quad, FileFormat::obj, compute_file_normals(quad, {}).normals,
                  options);
  ASSERT_EQ(not_carried.size(), 1u);
  EXPECT_TRUE(not_carried[0].starts_with("not converted to OBJ: the glTF's node transforms")) << not_carried[0];
  fs::remove_all(folder);
}

// OBJ, PLY, OFF and STL into glTF: valid files (tinygltf reads them back) with the same triangles' positions,
// and the normals given.
TEST(Conversions, EveryFormatWritesGltf) {
  const fs::path folder = fs::temp_directory_path() / ("normals_to_gltf_" + std::to_string(::getpid()));
  fs::create_directories(folder);
  for (const std::string& name : corpus()) {
    const MeshFile file = read_mesh_file(std::string(NORMALS_DATA_DIR) + "/io/" + name);
    if (file.format == FileFormat::gltf || file.format == FileFormat::glb) continue;
    SCOPED_TRACE(name);
    const FileNormals normals = compute_file_normals(file, {});
    for (const FileFormat format : {FileFormat::gltf, FileFormat::glb}) {
      const fs::path out = folder / (std::string("out.") + std::string(to_string(format)));
      fs::remove(out);  // the last file's
      // OFF files with coordinates near the double range, meshes scaled far below float's precision
      const bool beyond_float = !float_holds(bounding_box(file.mesh().positions));
      if (beyond_float) {
        try {
          write_mesh_file(out.string(), file, format, normals.normals);
          ADD_FAILURE() << "written with positions beyond float range";
        } catch (const IoError& e) {
          EXPECT_NE(std::string(e.what()).find("glTF stores positions as floats"), std::string::npos) << e.what();
        }
        EXPECT_FALSE(fs::exists(out));
        continue;
      }
      write_mesh_file(out.string(), file, format, normals.normals);
      const MeshFile again = read_mesh_file(out.string());
      const auto& document = std::get<GltfDocument>(again.document);
      // Fanned into triangles: as many as the polygons' corners less two each.
      std::size_t triangles = 0;
      for (std::size_t f = 0; f < file.mesh().face_count(); ++f)
        triangles += file.mesh().face_offsets[f + 1] - file.mesh().face_offsets[f] - 2;
      EXPECT_EQ(again.mesh().face_count(), triangles);
      EXPECT_EQ(document.normals.size(), again.mesh().vertex_count());
      for (const Vec3d& n : document.normals) EXPECT_NEAR(length(n), 1.0, 1e-6);
    }
  }
  fs::remove_all(folder);
}

// PLY -> OBJ: float positions printed as floats, texture coordinates become vt (per corner, distinct
// values) and the colours as v x y z r g b; OBJ -> PLY names the texture coordinates and materials it drops.
TEST(Conversions, PlyAndObjNameWhatTheOtherCannotCarry) {
  const fs::path folder = fs::temp_directory_path() / ("normals_ply_obj_" + std::to_string(::getpid()));
  fs::create_directories(folder);
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property float u\nproperty float v\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0.2 0 0 0 0 255 0 0\n1 0 0 1 0 0 255 0\n1 1 0 1 1 0 0 255\n0 1 0 0 1 9 9 9\n3 0 1 2\n3 0 2 3\n";
  write_file_atomically((folder / "in.ply").string(), [&](std::string& out, const Drain&) { out += ply; });
  const MeshFile file = read_mesh_file((folder / "in.ply").string());
  std::vector<std::string> not_carried;
  WriteOptions options;
  options.not_carried = &not_carried;
  write_mesh_file((folder / "out.obj").string(), file, FileFormat::obj, compute_file_normals(file, {}).normals,
                  options);
  EXPECT_TRUE(not_carried.empty()) << not_carried[0];  // the colours were named as not converted
  // glTF takes the colours (COLOR_0) and the texture coordinates: they were named anyway.
  write_mesh_file((folder / "out.gltf").string(), file, FileFormat::gltf, compute_file_normals(file, {}).normals,
                  options);
  EXPECT_TRUE(not_carried.empty()) << not_carried[0];
  const ObjDocument obj = read_obj(read_file((folder / "out.obj").string()), "out.obj");
  EXPECT_EQ(obj.texcoord_count, 4u);
  const std::string text = read_file((folder / "out.obj").string());
  EXPECT_NE(text.find("vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"), std::string::npos) << text;
  // A float position printed as the float it is, the colour (255, 0, 0) as OBJ's 0-1 r g b.
  EXPECT_TRUE(
      text.starts_with("v 0.2 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\nv 0 1 0 0.03529412 0.03529412 "
                       "0.03529412\n"))
      << text;
  EXPECT_NE(text.find("f 1/1/1 2/2/2 3/3/3\nf 1/1/1 3/3/3 4/4/4\n"), std::string::npos) << text;

  const MeshFile cube = read_mesh_file(std::string(NORMALS_DATA_DIR) + "/meshes/cube.obj");
  not_carried.clear();
  write_mesh_file((folder / "cube.ply").string(), cube, FileFormat::ply, compute_file_normals(cube, {}).normals,
                  options);
  ASSERT_EQ(not_carried.size(), 1u);
  EXPECT_EQ(not_carried[0], "not converted to PLY: the OBJ's texture coordinates, materials, objects and groups");

  // An OBJ's vertex colours, lines and points were dropped without a word: the colours are converted (to
  // glTF's COLOR_0, a PLY's 8-bit red green blue), lines and points to glTF, the rest named.
  write_file_atomically((folder / "extras.obj").string(), [&](std::string& out, const Drain&) {
    out += "mtllib m.mtl\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nusemtl skin\nf 1 2 3\nl 1 2\np 3\n";
  });
  const MeshFile extras = read_mesh_file((folder / "extras.obj").string());
  const std::pair<FileFormat, const char*> expected[] = {
      {FileFormat::ply, "not converted to PLY: the OBJ's materials, lines, points"},
      {FileFormat::gltf,
       "not converted to glTF: the OBJ's definitions of materials (skin), material libraries (m.mtl "
       "(OBJ line 1): not a file in the OBJ's folder)"}};
  for (const auto& [format, line] : expected) {
    not_carried.clear();
    write_mesh_file((folder / (std::string("extras.") + std::string(to_string(format)))).string(), extras, format,
                    compute_file_normals(extras, {}).normals, options);
    ASSERT_EQ(not_carried.size(), 1u);
    EXPECT_EQ(not_carried[0], line);
  }
  const PlyDocument coloured = read_ply(read_file((folder / "extras.ply").string()), "extras.ply");
  EXPECT_EQ(coloured.find("vertex")->find("green")->values, (std::vector<double>{0, 255, 0}));
  EXPECT_NE(read_file((folder / "extras.gltf").string()).find("\"COLOR_0\""), std::string::npos);
  // Colours on only some vertices, or outside [0, 1], are not converted, and named.
  for (const char* partial_text : {"v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 0 0 1\nf 1 2 3\n",
                                   "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 255\nf 1 2 3\n"}) {
    write_file_atomically((folder / "partial.obj").string(),
                          [&](std::string& out, const Drain&) { out += partial_text; });
    const MeshFile partial = read_mesh_file((folder / "partial.obj").string());
    not_carried.clear();
    write_mesh_file((folder / "partial.ply").string(), partial, FileFormat::ply,
                    compute_file_normals(partial, {}).normals, options);
    ASSERT_EQ(not_carried.size(), 1u) << partial_text;
    EXPECT_EQ(not_carried[0],
              "not converted to PLY: the OBJ's vertex colours (not on every vertex, or outside [0, 1])");
  }
  write_file_atomically((folder / "plain.obj").string(),
                        [&](std::string& out, const Drain&) { out += "v 0 0 0 1\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"; });
  not_carried.clear();
  const MeshFile plain = read_mesh_file((folder / "plain.obj").string());
  write_mesh_file((folder / "plain.gltf").string(), plain, FileFormat::gltf, compute_file_normals(plain, {}).normals,
                  options);
  EXPECT_TRUE(not_carried.empty()) << not_carried[0];  // x y z w is no colour, and nothing else is lost
  fs::remove_all(folder);
}

// `model` with `primitive` as its one mesh, written by tinygltf and read back as a glTF file named `name`.
MeshFile gltf_with_primitive(tinygltf::Model model, const tinygltf::Primitive& primitive, const std::string& name) {
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(primitive);
  model.meshes.push_back(mesh);
  std::ostringstream stream;
  tinygltf::TinyGLTF writer;
  EXPECT_TRUE(writer.WriteGltfSceneToStream(&model, stream, false, false));
  return {FileFormat::gltf, read_gltf(stream.str(), name, false), {}, {}};
}

// Found by the glTF fuzzer: a TEXCOORD_0 with a NaN became `vt nan` in the OBJ, which no reader takes.
// Texture coordinates that are not all finite are not carried (and the warning says so).
TEST(Conversions, NonFiniteTextureCoordinatesAreNotCarried) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  const float data[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, std::nanf(""), 0, 1, 1};  // 3 positions, 3 texcoords
  tinygltf::Buffer buffer;
  buffer.data.assign(reinterpret_cast<const unsigned char*>(data), reinterpret_cast<const unsigned char*>(data) + 60);
  model.buffers.push_back(buffer);
  for (const auto& [offset, length] : {std::pair{0, 36}, std::pair{36, 24}}) {
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = static_cast<std::size_t>(offset);
    view.byteLength = static_cast<std::size_t>(length);
    model.bufferViews.push_back(view);
  }
  for (const auto& [view, type] : {std::pair{0, TINYGLTF_TYPE_VEC3}, std::pair{1, TINYGLTF_TYPE_VEC2}}) {
    tinygltf::Accessor accessor;
    accessor.bufferView = view;
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    accessor.type = type;
    accessor.count = 3;
    if (view == 0) accessor.minValues = {0, 0, 0}, accessor.maxValues = {1, 1, 0};
    model.accessors.push_back(accessor);
  }
  tinygltf::Primitive primitive;
  primitive.attributes = {{"POSITION", 0}, {"TEXCOORD_0", 1}};
  const MeshFile file = gltf_with_primitive(model, primitive, "nan.gltf");
  EXPECT_TRUE(std::get<GltfDocument>(file.document).texcoords.empty());
  std::vector<std::string> not_carried;
  WriteOptions options;
  options.not_carried = &not_carried;
  std::string obj;
  write_mesh(file, FileFormat::obj, compute_file_normals(file, {}).normals, options, obj);
  const ObjDocument again = read_obj(obj, "again.obj");
  EXPECT_EQ(again.mesh.face_count(), 1u);
  EXPECT_EQ(again.texcoord_count, 0u);
  ASSERT_EQ(not_carried.size(), 1u);
  EXPECT_NE(not_carried[0].find("texture coordinates"), std::string::npos) << not_carried[0];
}

// A one-primitive glTF of two triangles over four vertices, the first and last at one position, with
// TEXCOORD_0 (floats) and COLOR_0 as normalized unsigned bytes of `components` per vertex.
MeshFile coloured_gltf(const std::vector<unsigned char>& colours, int components) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  const float floats[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0.25f, 0.75f};  // positions, uv
  const std::uint16_t indices[] = {0, 1, 2, 3, 2, 1};
  tinygltf::Buffer buffer;
  buffer.data.resize(sizeof floats + sizeof indices + colours.size());
  std::memcpy(buffer.data.data(), floats, sizeof floats);
  std::memcpy(buffer.data.data() + sizeof floats, indices, sizeof indices);
  std::copy(colours.begin(), colours.end(), buffer.data.begin() + sizeof floats + sizeof indices);
  model.buffers.push_back(buffer);
  const std::size_t lengths[] = {48, 32, 12, colours.size()};
  std::size_t offset = 0;
  for (const std::size_t length : lengths) {
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = length;
    model.bufferViews.push_back(view);
    offset += length;
  }
  const struct {
    int type, component, count;
    bool normalized;
  } accessors[] = {
      {TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT, 4, false},
      {TINYGLTF_TYPE_VEC2, TINYGLTF_COMPONENT_TYPE_FLOAT, 4, false},
      {TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, 6, false},
      {components == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, 4, true}};
  for (std::size_t a = 0; a < 4; ++a) {
    tinygltf::Accessor accessor;
    accessor.bufferView = static_cast<int>(a);
    accessor.type = accessors[a].type;
    accessor.componentType = accessors[a].component;
    accessor.count = static_cast<std::size_t>(accessors[a].count);
    accessor.normalized = accessors[a].normalized;
    if (a == 0) accessor.minValues = {0, 0, 0}, accessor.maxValues = {1, 1, 0};
    model.accessors.push_back(accessor);
  }
  tinygltf::Primitive primitive;
  primitive.attributes = {{"POSITION", 0}, {"TEXCOORD_0", 1}, {"COLOR_0", 3}};
  primitive.indices = 2;
  return gltf_with_primitive(model, primitive, "coloured.gltf");
}

// glTF's COLOR_0 and TEXCOORD_0 were dropped on the way to PLY without a word, and COLOR_0 on the way to OBJ
// with one: a PLY takes them per vertex (8-bit red green blue, alpha where one is below 1; float s t with v
// upwards), an OBJ the colours where each welded position has one (no alpha).
TEST(Conversions, GltfVertexColoursAndTexcoordsReachPlyAndObj) {
  const std::vector<unsigned char> opaque = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 0, 0};
  std::vector<std::string> not_carried;
  WriteOptions options;
  options.not_carried = &not_carried;
  const MeshFile same = coloured_gltf(opaque, 3);
  std::string ply_text;
  write_mesh(same, FileFormat::ply, compute_file_normals(same, {}).normals, options, ply_text);
  EXPECT_TRUE(not_carried.empty()) << not_carried.front();
  const PlyDocument ply = read_ply(ply_text, "coloured.ply");
  const PlyElement& vertex = *ply.find("vertex");
  EXPECT_EQ(vertex.find("red")->values, (std::vector<double>{255, 0, 0, 255}));
  EXPECT_EQ(vertex.find("blue")->values, (std::vector<double>{0, 0, 255, 0}));
  EXPECT_EQ(vertex.find("alpha"), nullptr);
  EXPECT_EQ(vertex.find("s")->values, (std::vector<double>{0, 1, 0, 0.25}));
  EXPECT_EQ(vertex.find("t")->values, (std::vector<double>{1, 1, 0, 0.25}));  // 1 - glTF's v
  std::string obj_text;
  write_mesh(same, FileFormat::obj, compute_file_normals(same, {}).normals, options, obj_text);
  EXPECT_TRUE(not_carried.empty()) << not_carried.front();
  EXPECT_TRUE(obj_text.starts_with("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\n")) << obj_text;

  std::vector<unsigned char> two = opaque;
  two[9] = 0;  // the welded position's second vertex black
  const MeshFile differing = coloured_gltf(two, 3);
  obj_text.clear();
  write_mesh(differing, FileFormat::obj, compute_file_normals(differing, {}).normals, options, obj_text);
  ASSERT_EQ(not_carried.size(), 1u);
  EXPECT_EQ(not_carried[0],
            "not converted to OBJ: the glTF's vertex colours (a position with two colours; OBJ gives each one)");
  EXPECT_TRUE(obj_text.starts_with("v 0 0 0\n")) << obj_text;

  const MeshFile translucent = coloured_gltf({255, 0, 0, 128, 0, 255, 0, 255, 0, 0, 255, 255, 255, 0, 0, 128}, 4);
  not_carried.clear();
  ply_text.clear();
  write_mesh(translucent, FileFormat::ply, compute_file_normals(translucent, {}).normals, options, ply_text);
  EXPECT_TRUE(not_carried.empty()) << not_carried.front();
  EXPECT_EQ(read_ply(ply_text, "alpha.ply").find("vertex")->find("alpha")->values,
            (std::vector<double>{128, 255, 255, 128}));
  obj_text.clear();
  write_mesh(translucent, FileFormat::obj, compute_file_normals(translucent, {}).normals, options, obj_text);
  ASSERT_EQ(not_carried.size(), 1u);
  EXPECT_EQ(not_carried[0], "not converted to OBJ: the glTF's vertex colours' alpha");
}

// `file` written as `format` in memory, with what the conversion named as not carried (one line, or none).
struct Converted {
  std::string bytes;
  std::string not_carried;
};
Converted converted(const MeshFile& file, FileFormat format) {
  std::vector<std::string> not_carried;
  WriteOptions options;
  options.not_carried = &not_carried;
  Converted result;
  write_mesh(file, format, compute_file_normals(file, {}).normals, options, result.bytes);
  EXPECT_LE(not_carried.size(), 1u);
  if (!not_carried.empty()) result.not_carried = not_carried[0];
  return result;
}

// An OBJ's objects were lost on the way to glTF: each `o` becomes a mesh and a node of its name (as Blender
// imports them), its materials primitives in it, a material used by two objects one glTF material; faces
// before any `o` a mesh without a name; a tab after `o` or `usemtl` is a blank. Groups (`g`) are still named
// as not converted.
TEST(Conversions, ObjObjectsBecomeGltfMeshes) {
  const std::string text =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\no first one \nusemtl red\nf 2 4 3\ng part\nusemtl\tblue\n"
      "f 1 3 4\no\tsecond\nusemtl red\nf 1 2 4\n";
  const MeshFile obj{FileFormat::obj, read_obj(text, "objects.obj"), {}, {}};
  const Converted out = converted(obj, FileFormat::gltf);
  EXPECT_TRUE(out.not_carried.starts_with("not converted to glTF: the OBJ's groups, ")) << out.not_carried;
  const GltfDocument gltf = read_gltf(out.bytes, "objects.gltf", false);
  EXPECT_EQ(gltf.mesh_names, (std::vector<std::string>{"", "first one", "second"}));
  ASSERT_EQ(gltf.primitives.size(), 4u);
  const int expected[][2] = {{0, 0}, {1, 1}, {1, 2}, {2, 1}};  // mesh, material (default, red, blue)
  for (std::size_t p = 0; p < 4; ++p) {
    EXPECT_EQ(gltf.primitives[p].mesh, expected[p][0]) << p;
    EXPECT_EQ(gltf.primitives[p].material, expected[p][1]) << p;
  }
  ASSERT_EQ(gltf.materials.size(), 3u);
  EXPECT_EQ(gltf.materials[1].name, "red");
  const nlohmann::json json = nlohmann::json::parse(out.bytes);
  EXPECT_EQ(json["nodes"][2]["name"], "second");
  EXPECT_EQ(json["nodes"][2]["mesh"], 2);
  EXPECT_EQ(json["scenes"][0]["nodes"].size(), 3u);
  // To PLY, which has no objects, they are named.
  EXPECT_EQ(converted(obj, FileFormat::ply).not_carried,
            "not converted to PLY: the OBJ's materials, objects and groups");
}

// An OBJ's lines and points were lost on the way to glTF: each `l` polyline becomes the segments of a LINES
// primitive and each `p` a POINTS one, per object and material as the faces are, without normals, coloured
// where the vertices are; negative indices count back from the vertices before; one that names no vertex is
// left out and named with its line.
TEST(Conversions, ObjLinesAndPointsBecomeGltfLinesAndPoints) {
  const std::string text =
      "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 2 2 2 1 1 1\nf 1 2 3\nl 1 2 -1\nusemtl red\nl 4/1 3\n"
      "p 4 -2\nl 1 9\no other\np\t1\n";
  const MeshFile obj{FileFormat::obj, read_obj(text, "loose.obj"), {}, {}};
  const Converted out = converted(obj, FileFormat::gltf);
  EXPECT_EQ(out.not_carried,
            "not converted to glTF: the OBJ's lines and points naming no vertex (lines 10), definitions of "
            "materials (red)");
  const tinygltf::Model model = loaded_gltf(out.bytes, false);
  ASSERT_EQ(model.meshes.size(), 2u);
  EXPECT_EQ(model.meshes[1].name, "other");
  struct Expected {
    std::size_t mesh, primitive;
    int mode, material;
    std::vector<std::array<float, 3>> positions;
  };
  const std::array<float, 3> v1{0, 0, 0}, v2{1, 0, 0}, v3{0, 1, 0}, v4{2, 2, 2};
  const Expected expected[] = {{0, 0, TINYGLTF_MODE_TRIANGLES, 0, {v1, v2, v3}},
                               {0, 1, TINYGLTF_MODE_LINE, 0, {v1, v2, v2, v4}},
                               {0, 2, TINYGLTF_MODE_LINE, 1, {v4, v3}},
                               {0, 3, TINYGLTF_MODE_POINTS, 1, {v4, v3}},
                               {1, 0, TINYGLTF_MODE_POINTS, 1, {v1}}};
  ASSERT_EQ(model.meshes[0].primitives.size(), 4u);
  ASSERT_EQ(model.meshes[1].primitives.size(), 1u);
  for (const Expected& e : expected) {
    const tinygltf::Primitive& p = model.meshes[e.mesh].primitives[e.primitive];
    EXPECT_EQ(p.mode, e.mode) << e.mesh << " " << e.primitive;
    EXPECT_EQ(p.material, e.material) << e.mesh << " " << e.primitive;
    EXPECT_EQ(corner_values<3>(model, p, "POSITION"), e.positions) << e.mesh << " " << e.primitive;
    EXPECT_EQ(p.attributes.count("NORMAL"), e.mode == TINYGLTF_MODE_TRIANGLES ? 1u : 0u);
    // The colour of each vertex (v x y z r g b): red, green, blue, white.
    std::vector<std::array<float, 4>> colours;
    for (const std::array<float, 3>& v : e.positions)
      colours.push_back(v == v1   ? std::array<float, 4>{1, 0, 0, 1}
                        : v == v2 ? std::array<float, 4>{0, 1, 0, 1}
                        : v == v3 ? std::array<float, 4>{0, 0, 1, 1}
                                  : std::array<float, 4>{1, 1, 1, 1});
    EXPECT_EQ(corner_values<4>(model, p, "COLOR_0"), colours) << e.mesh << " " << e.primitive;
  }
  // Read back, the faces are the mesh; the lines and points are kept beside it.
  EXPECT_EQ(read_gltf(out.bytes, "loose.gltf", false).mesh.face_count(), 1u);
  // To PLY they are named.
  EXPECT_EQ(converted(obj, FileFormat::ply).not_carried,
            "not converted to PLY: the OBJ's materials, lines, points, objects");
}

// Each primitive of a glTF model: its mesh, mode, material and the position at each of its corners.
std::vector<std::tuple<std::size_t, int, int, std::vector<std::array<float, 3>>>> primitives_of(
    const tinygltf::Model& model) {
  std::vector<std::tuple<std::size_t, int, int, std::vector<std::array<float, 3>>>> result;
  for (std::size_t m = 0; m < model.meshes.size(); ++m)
    for (const tinygltf::Primitive& p : model.meshes[m].primitives)
      result.emplace_back(m, p.mode, p.material, corner_values<3>(model, p, "POSITION"));
  return result;
}

// A glTF's points and lines were named as lost on the way to OBJ: they become `p` and `l` of their mesh's
// object and material, on the vertices the faces use where they meet them, a segment a line (Blender 3.4 reads
// only the first segment of a longer one); an
// OBJ made from a glTF made from an OBJ makes the same glTF again. To PLY they are named.
TEST(Conversions, GltfPointsAndLinesReachObj) {
  const std::string text =
      "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 2 2 2 1 1 1\nf 1 2 3\nl 1 2 -1\nusemtl red\nl 4 3\np 4 -2\n"
      "o other\np 1\n";
  const Converted gltf = converted({FileFormat::obj, read_obj(text, "loose.obj"), {}, {}}, FileFormat::gltf);
  const MeshFile file{FileFormat::gltf, read_gltf(gltf.bytes, "loose.gltf", false), {}, {}};
  ASSERT_EQ(std::get<GltfDocument>(file.document).loose.size(), 4u);
  const Converted obj = converted(file, FileFormat::obj);
  EXPECT_EQ(obj.not_carried, "");
  EXPECT_TRUE(obj.bytes.starts_with("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 2 2 2 1 1 1\n")) << obj.bytes;
  EXPECT_TRUE(obj.bytes.ends_with(" 3//1\nl 1 2\nl 2 4\nusemtl red\nl 4 3\np 4\np 3\no other\np 1\n")) << obj.bytes;
  const Converted again = converted({FileFormat::obj, read_obj(obj.bytes, "again.obj"), {}, {}}, FileFormat::gltf);
  EXPECT_EQ(primitives_of(loaded_gltf(again.bytes, false)), primitives_of(loaded_gltf(gltf.bytes, false)));
  EXPECT_EQ(converted(file, FileFormat::ply).not_carried,
            "not converted to PLY: the glTF's points and lines, materials");
}

// Strips and loops are read as segments (a loop closed); a points or lines primitive that cannot be read
// leaves the triangles readable, is named in a warning and as not converted, and stays in a glTF written back.
TEST(GltfReader, LineStripsAndLoopsAreSegmentsAndABadOneIsKept) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  const float data[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  tinygltf::Buffer buffer;
  buffer.data.assign(reinterpret_cast<const unsigned char*>(data), reinterpret_cast<const unsigned char*>(data) + 36);
  model.buffers.push_back(buffer);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteLength = 36;
  model.bufferViews.push_back(view);
  tinygltf::Accessor accessor;
  accessor.bufferView = 0;
  accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  accessor.type = TINYGLTF_TYPE_VEC3;
  accessor.count = 3;
  accessor.minValues = {0, 0, 0};
  accessor.maxValues = {1, 1, 0};
  model.accessors.push_back(accessor);
  accessor.type = TINYGLTF_TYPE_VEC2;  // no positions
  accessor.minValues = accessor.maxValues = {};
  model.accessors.push_back(accessor);
  tinygltf::Mesh mesh;
  for (const int mode :
       {TINYGLTF_MODE_TRIANGLES, TINYGLTF_MODE_LINE_STRIP, TINYGLTF_MODE_LINE_LOOP, TINYGLTF_MODE_POINTS}) {
    tinygltf::Primitive primitive;
    primitive.mode = mode;
    primitive.attributes = {{"POSITION", mode == TINYGLTF_MODE_POINTS ? 1 : 0}};  // the points' is VEC2
    mesh.primitives.push_back(primitive);
  }
  model.meshes.push_back(mesh);
  std::ostringstream stream;
  tinygltf::TinyGLTF writer;
  ASSERT_TRUE(writer.WriteGltfSceneToStream(&model, stream, false, false));
  const GltfDocument document = read_gltf(stream.str(), "lines.gltf", false);
  EXPECT_EQ(document.mesh.face_count(), 1u);
  ASSERT_EQ(document.loose.size(), 2u);
  EXPECT_EQ(document.loose[0].vertices, (std::vector<Index>{0, 1, 1, 2}));
  EXPECT_EQ(document.loose[1].vertices, (std::vector<Index>{0, 1, 1, 2, 2, 0}));
  EXPECT_EQ(document.warnings,
            (std::vector<std::string>{
                " mesh 0 primitive 3 POSITION: POSITION must be float VEC3 (points or lines: not read, kept)"}));
  const MeshFile file{FileFormat::gltf, document, {}, {}};
  const Converted obj = converted(file, FileFormat::obj);
  EXPECT_EQ(obj.not_carried, "not converted to OBJ: the glTF's points and lines not read (see the warnings)");
  EXPECT_TRUE(obj.bytes.ends_with("\nl 1 2\nl 2 3\nl 1 2\nl 2 3\nl 3 1\n")) << obj.bytes;
  EXPECT_EQ(loaded_gltf(converted(file, FileFormat::gltf).bytes, false).meshes[0].primitives.size(), 4u);
}

// A face per object or per material made a primitive each: 40000 of them took 730 MB in tinygltf for a 0.5 MB
// OBJ (a face per material of 200000 took 9 s and 2.2 GB). Beyond max_new_gltf_primitives the objects are
// merged into one mesh (and named), and materials beyond it refused; the warning names the first eight only.
TEST(Conversions, ManyObjectsAndMaterialsStayWithinThePrimitiveBudget) {
  const auto obj_of = [](std::size_t objects, std::size_t materials) {
    std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (std::size_t i = 0; i < std::max(objects, materials); ++i)
      text += "o part" + std::to_string(i % objects) + "\nusemtl m" + std::to_string(i % materials) + "\nf 1 2 3\n";
    return MeshFile{FileFormat::obj, read_obj(text, "many.obj"), {}, {}};
  };
  std::vector<std::string> not_carried;
  WriteOptions options;
  options.not_carried = &not_carried;
  const MeshFile parts = obj_of(max_new_gltf_primitives + 1, 10);
  std::string out;
  write_mesh(parts, FileFormat::glb, compute_file_normals(parts, {}).normals, options, out);
  ASSERT_EQ(not_carried.size(), 1u);
  EXPECT_EQ(not_carried[0],
            "not converted to GLB: the OBJ's definitions of materials (m0, m1, m2, m3, m4, m5, m6, m7, and 2 more), "
            "objects (more objects and materials than a glTF written here holds, 16384 primitives: one mesh)");
  const GltfDocument merged = read_gltf(out, "many.glb", true);
  EXPECT_EQ(merged.mesh_names.size(), 1u);
  EXPECT_EQ(merged.primitives.size(), 10u);
  const MeshFile fits = obj_of(max_new_gltf_primitives, 1);  // at the budget: kept
  out.clear();
  write_mesh(fits, FileFormat::glb, compute_file_normals(fits, {}).normals, options, out);
  EXPECT_EQ(read_gltf(out, "fits.glb", true).mesh_names.size(), max_new_gltf_primitives);
  const MeshFile materials = obj_of(1, max_new_gltf_primitives + 1);
  out.clear();
  EXPECT_THROW(write_mesh(materials, FileFormat::glb, compute_file_normals(materials, {}).normals, options, out),
               GltfWriteError);
  // Lines make a primitive of their own in each object: half the budget of objects with faces and lines is over.
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (std::size_t i = 0; i <= max_new_gltf_primitives / 2; ++i) text += "o part\nf 1 2 3\nl 1 2\n";
  const Converted lines = converted({FileFormat::obj, read_obj(text, "lines.obj"), {}, {}}, FileFormat::glb);
  EXPECT_TRUE(lines.not_carried.ends_with("16384 primitives: one mesh)")) << lines.not_carried;
  const tinygltf::Model model = loaded_gltf(lines.bytes, true);
  ASSERT_EQ(model.meshes.size(), 1u);
  EXPECT_EQ(model.meshes[0].primitives.size(), 2u);
}

// A PLY's properties not converted are named eight at a time: a Gaussian-splat PLY has some sixty.
TEST(Conversions, LongListsOfWhatIsNotConvertedAreShortened) {
  std::string text = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  for (int i = 0; i < 10; ++i) text += "property float f_rest_" + std::to_string(i) + "\n";
  text += "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  for (const char* position : {"0 0 0", "1 0 0", "0 1 0"}) text += std::string(position) + " 0 0 0 0 0 0 0 0 0 0\n";
  text += "3 0 1 2\n";
  const MeshFile ply{FileFormat::ply, read_ply(text, "splats.ply"), {}, {}};
  std::vector<std::string> not_carried;
  WriteOptions options;
  options.not_carried = &not_carried;
  std::string out;
  write_mesh(ply, FileFormat::obj, compute_file_normals(ply, {}).normals, options, out);
  ASSERT_EQ(not_carried.size(), 1u);
  EXPECT_EQ(not_carried[0],
            "not converted to OBJ: the PLY's vertex f_rest_0, vertex f_rest_1, vertex f_rest_2, vertex f_rest_3, "
            "vertex f_rest_4, vertex f_rest_5, vertex f_rest_6, vertex f_rest_7, and 2 more");
}

// Found by the OBJ fuzzer: an OBJ material name that is not UTF-8 made tinygltf's JSON writer throw. glTF
// strings are UTF-8: the bytes that are not become U+FFFD.
TEST(Conversions, ObjMaterialNamesBecomeUtf8InGltf) {
  const std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl gr\xfa y \xe2\x82\xac\nf 1 2 3\n";
  const MeshFile file{FileFormat::obj, read_obj(text, "odd.obj"), {}, {}};
  std::string glb;
  write_mesh(file, FileFormat::glb, compute_file_normals(file, {}).normals, {}, glb);
  const GltfDocument again = read_gltf(glb, "again.glb", true);
  ASSERT_EQ(again.materials.size(), 1u);
  EXPECT_EQ(again.materials[0].name, "gr\xef\xbf\xbd y \xe2\x82\xac");  // the euro sign was UTF-8 already
}

// Found by the glTF fuzzer: two primitives drawing the same vertices and indices (read once, as one) but with
// different other attributes were split apart at creases, so the output read back with its faces twice. Split
// primitives over the same vertices now share their copies, normals and index list.
TEST(GltfWriter, RepeatedPrimitivesStayRepeatedAfterASplit) {
  nlohmann::json j =
      nlohmann::json::parse(read_file(std::string(NORMALS_DATA_DIR) + "/io/gltf/exporter/box_embedded.gltf"));
  auto& primitives = j["meshes"][0]["primitives"];
  primitives[1]["indices"] = primitives[0]["indices"];
  primitives[0]["attributes"].erase("NORMAL");
  primitives[0]["attributes"]["_EXTRA"] = 1;  // the normals' accessor under another name
  const GltfDocument document = read_gltf(j.dump(), "repeated.gltf", false);
  ASSERT_EQ(document.primitives.size(), 2u);
  ASSERT_EQ(document.mesh.face_count(), 6u);  // the second repeats the first
  NormalsAttribute corners{{{0, 0, 1}, {1, 0, 0}}, std::vector<Index>(document.mesh.corner_count())};
  for (std::size_t c = 0; c < corners.corner_values.size(); ++c) corners.corner_values[c] = c % 2;
  std::string split;
  write_gltf(document, corners, {}, split);
  const GltfDocument again = read_gltf(split, "split.gltf", false);
  EXPECT_EQ(again.mesh.face_count(), 6u);
  const nlohmann::json out = nlohmann::json::parse(split);
  EXPECT_EQ(out["meshes"][0]["primitives"][0]["attributes"]["POSITION"],
            out["meshes"][0]["primitives"][1]["attributes"]["POSITION"]);
  EXPECT_EQ(out["meshes"][0]["primitives"][0]["indices"], out["meshes"][0]["primitives"][1]["indices"]);
}

}  // namespace
}  // namespace normals::io
