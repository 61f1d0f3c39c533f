// Round trips over the corpus in data/io/: every file read, written back with normals, and read again gives
// the same elements, attributes, groups and statements, plus the normals.
#include <cstring>
#include <filesystem>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "normals/io/file_io.h"
#include "normals/io/mesh_file.h"
#include "normals/io/obj.h"
#include "normals/io/ply.h"

namespace normals::io {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> corpus() {
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(NORMALS_DATA_DIR "/io"))
    if (entry.is_regular_file()) files.push_back(fs::relative(entry.path(), NORMALS_DATA_DIR "/io").string());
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

void expect_same_statements(const ObjDocument& before, const ObjDocument& after) {
  std::vector<const ObjStatement*> kept;
  for (const ObjStatement& s : before.statements)
    if (s.kind != ObjStatementKind::normal) kept.push_back(&s);
  std::size_t i = 0;
  for (const ObjStatement& s : after.statements) {
    if (s.kind == ObjStatementKind::normal) continue;
    ASSERT_LT(i, kept.size());
    EXPECT_EQ(s.kind, kept[i]->kind);
    // Everything but faces (rewritten with normal references) is kept verbatim.
    if (s.kind != ObjStatementKind::face) {
      const std::string_view a(before.text.data() + kept[i]->begin, kept[i]->end - kept[i]->begin);
      const std::string_view b(after.text.data() + s.begin, s.end - s.begin);
      EXPECT_EQ(a, b);
    }
    ++i;
  }
  EXPECT_EQ(i, kept.size());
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
    // Everything but the added normals is the same model: compare the JSON, NORMAL attributes removed.
    const auto json_of = [&](const std::string& content) {
      std::string text = content;
      if (file.format == FileFormat::glb) {
        std::uint32_t length;
        std::memcpy(&length, content.data() + 12, 4);
        text = content.substr(20, length);
      }
      nlohmann::json j = nlohmann::json::parse(text);
      for (auto& m : j["meshes"])
        for (auto& p : m["primitives"]) {
          p["attributes"].erase("NORMAL");
          if (!p.contains("mode")) p["mode"] = 4;  // the default, which tinygltf writes out
        }
      return j;
    };
    const nlohmann::json before = json_of(read_file(std::string(NORMALS_DATA_DIR) + "/io/" + GetParam()));
    const nlohmann::json after = json_of(bytes);
    for (const char* key : {"asset", "scene", "scenes", "nodes", "materials", "meshes", "extras"})
      EXPECT_EQ(after[key], before[key]) << key;
  } else if (out_format == FileFormat::obj) {
    const ObjDocument again = read_obj(bytes, "again.obj");
    const auto& before = std::get<ObjDocument>(file.document);
    EXPECT_EQ(again.mesh.positions, mesh.positions);
    EXPECT_EQ(again.mesh.face_offsets, mesh.face_offsets);
    EXPECT_EQ(again.mesh.face_indices, mesh.face_indices);
    EXPECT_EQ(again.corner_texcoords, before.corner_texcoords);
    EXPECT_EQ(again.face_smoothing_groups, before.face_smoothing_groups);
    EXPECT_EQ(again.normals, normals.values);
    for (std::size_t c = 0; c < mesh.corner_count(); ++c) EXPECT_EQ(again.corner_normals[c], mesh.face_indices[c]);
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

}  // namespace
}  // namespace normals::io
