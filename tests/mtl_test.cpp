#include "normals/io/mtl.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <sys/stat.h>

#include "normals/io/file_normals.h"
#include "normals/io/gltf.h"
#include "normals/io/mesh_file.h"
#include "test_support.h"

namespace normals::io {
namespace {

namespace fs = std::filesystem;

const Material& named(const MaterialLibrary& library, const std::string& name) {
  for (const Material& m : library.materials)
    if (m.name == name) return m;
  throw std::runtime_error("no material " + name);
}

// Every statement read, with the values Blender 3.4's OBJ import and glTF export give the same material (Kd and
// d, Ke, Ns 250 -> roughness 0.5, Pr and Pm, and a bare newmtl: 0.8 grey, not metallic, roughness 1), except
// where the format says otherwise (Kd stays the texture's factor; Tr is 1 - opacity).
TEST(Mtl, ReadsTheMetallicRoughnessPartOfEachMaterial) {
  const MaterialLibrary library = parse_mtl(
      "# exported\nnewmtl A\nKa 1 1 1\nKd 0.2 0.4 0.6\nd 0.5\nNs 250\nKe 0.1 0.2 0.3\nillum 2\n"
      "newmtl B\nPr 0.3\nNs 1000\nKd 1 0 0\nPm 0.7\nmap_Kd -s 1 1 1 -bm 0.5 -clamp on textures\\wood grain.png  \n"
      "newmtl C\t\r\t\n"  // a stray carriage return among the blanks after a name

      "newmtl D\nKd 0.5\nTr 0.25\nKs 0.5 0.5 0.5\n"
      "newmtl E\nKd 2 -1 0.5\nNs 4000\nd -halo 0.25\n",
      "lib.mtl");
  ASSERT_EQ(library.materials.size(), 5u);
  const Material& a = named(library, "A");
  EXPECT_EQ(a.base_color, (std::array<double, 4>{0.2, 0.4, 0.6, 0.5}));
  EXPECT_EQ(a.emissive, (std::array<double, 3>{0.1, 0.2, 0.3}));
  EXPECT_EQ(a.roughness, 0.5);
  EXPECT_EQ(a.metallic, 0);
  const Material& b = named(library, "B");
  EXPECT_EQ(b.base_color, (std::array<double, 4>{1, 0, 0, 1}));
  EXPECT_EQ(b.roughness, 0.3);  // Pr wins over an Ns after it
  EXPECT_EQ(b.metallic, 0.7);
  EXPECT_EQ(b.base_color_texture, "textures/wood grain.png");
  const Material& c = named(library, "C");
  EXPECT_EQ(c.base_color, (std::array<double, 4>{0.8, 0.8, 0.8, 1}));
  EXPECT_EQ(c.emissive, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(c.roughness, 1);
  EXPECT_EQ(c.metallic, 0);
  EXPECT_TRUE(c.base_color_texture.empty());
  EXPECT_EQ(named(library, "D").base_color, (std::array<double, 4>{0.5, 0.5, 0.5, 0.75}));  // "Kd 0.5": grey
  const Material& e = named(library, "E");                                                  // clamped to glTF's ranges
  EXPECT_EQ(e.base_color, (std::array<double, 4>{1, 0, 0.5, 0.25}));
  EXPECT_EQ(e.roughness, 0);
  EXPECT_EQ(library.ignored, (std::vector<std::string>{"Ka", "Ks", "illum"}));
  EXPECT_TRUE(library.problems.empty()) << library.problems.front();
}

// What is not understood is named by line, and spoils nothing else; a repeated name keeps its first definition.
TEST(Mtl, NamesStatementsItCannotReadByLine) {
  const MaterialLibrary library = parse_mtl(
      "Kd 1 0 0\nnewmtl A\nKd 0.5 nan 0\nd\nKd 0.25 0.5 0.75\nNs many\nmap_Kd -s 1 1\nKe 1 2 3 4\n"
      "newmtl A\nKd 0 0 0\n",
      "lib.mtl");
  ASSERT_EQ(library.materials.size(), 1u);
  EXPECT_EQ(library.materials[0].base_color, (std::array<double, 4>{0.25, 0.5, 0.75, 1}));
  EXPECT_EQ(
      library.problems,
      (std::vector<std::string>{
          "lib.mtl line 1: Kd before any newmtl", "lib.mtl line 3: Kd without the values it takes",
          "lib.mtl line 4: d without the values it takes", "lib.mtl line 6: Ns without the values it takes",
          "lib.mtl line 7: map_Kd without the values it takes", "lib.mtl line 8: Ke without the values it takes"}));
}

// What mtl_text writes, parse_mtl reads back to the same values (Ns is written for readers without Pr).
TEST(Mtl, WrittenTextReadsBackToTheSameMaterials) {
  Material m;
  m.name = "skin tone";
  m.base_color = {0.1, 0.2, 0.30000000000000004, 0.5};
  m.emissive = {0, 0.5, 1};
  m.metallic = 0.25;
  m.roughness = 0.7;
  m.base_color_texture = "maps/skin.png";
  Material plain;
  plain.name = "plain";
  const std::vector<Material> materials{m, plain};
  const std::string text = mtl_text(materials);
  EXPECT_TRUE(text.ends_with("newmtl plain\nKd 1 1 1\nd 1\nNs 0\nPr 1\nPm 1\n")) << text;
  const MaterialLibrary back = parse_mtl(text, "back.mtl");
  ASSERT_EQ(back.materials.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.materials[i].name, materials[i].name);
    EXPECT_EQ(back.materials[i].base_color, materials[i].base_color);
    EXPECT_EQ(back.materials[i].emissive, materials[i].emissive);
    EXPECT_EQ(back.materials[i].metallic, materials[i].metallic);
    EXPECT_EQ(back.materials[i].roughness, materials[i].roughness);
    EXPECT_EQ(back.materials[i].base_color_texture, materials[i].base_color_texture);
  }
  EXPECT_TRUE(back.ignored.empty());
  EXPECT_TRUE(back.problems.empty());
}

struct Folder {
  fs::path root = fs::temp_directory_path() / ("normals_mtl_test_" + std::to_string(::getpid()));
  Folder() { fs::create_directories(root / "model" / "mats"); }
  ~Folder() { fs::remove_all(root); }
  void write(const fs::path& relative, const std::string& text) const { std::ofstream(root / relative) << text; }
};

// An OBJ's libraries are read only inside its folder: one in a subfolder (its texture's path then relative
// to the OBJ), not one above it, not a FIFO (which would block), not a missing one; each of those is named.
TEST(Mtl, ReadsAnObjsLibrariesOnlyInsideItsFolder) {
  const Folder f;
  f.write("model/mats/a.mtl", "newmtl A\nKd 1 0 0\nmap_Kd t.png\n");
  f.write("outside.mtl", "newmtl B\nKd 0 1 0\n");
  ASSERT_EQ(::mkfifo((f.root / "model" / "pipe.mtl").c_str(), 0600), 0);
  f.write("model/m.obj",
          "mtllib mats/a.mtl\nmtllib ../outside.mtl\nmtllib pipe.mtl\nmtllib none.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
          "f 1 2 3\n");
  const MeshFile file = read_mesh_file((f.root / "model" / "m.obj").string());
  const MaterialLibrary library = read_obj_materials(std::get<ObjDocument>(file.document));
  ASSERT_EQ(library.materials.size(), 1u);
  EXPECT_EQ(library.materials[0].name, "A");
  EXPECT_EQ(library.materials[0].base_color_texture, "mats/t.png");
  EXPECT_EQ(library.problems, (std::vector<std::string>{"../outside.mtl (OBJ line 2): not a file in the OBJ's folder",
                                                        "pipe.mtl (OBJ line 3): not a file in the OBJ's folder",
                                                        "none.mtl (OBJ line 4): not a file in the OBJ's folder"}));
}

// OBJ -> glTF: each usemtl material with its library's factors and texture (reachable from the output's
// folder), a material no library defines with a newmtl's defaults; what is left out is named.
TEST(Mtl, ObjMaterialsReachAGltfWithTheirProperties) {
  const Folder f;
  f.write("model/m.mtl",
          "newmtl red\nKd 1 0 0\nKs 1 1 1\nPm 0.5\nmap_Kd mats/red.png\nnewmtl glass\nKd 0 0 1\nd 0.25\n"
          "newmtl tga\nmap_Kd mats/t.tga\nnewmtl gone\nmap_Kd mats/gone.png\n");
  f.write("model/mats/red.png", "not decoded");
  f.write("model/mats/t.tga", "not decoded");
  f.write("model/m.obj",
          "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\nusemtl red\n"
          "f 2/2 4/1 3/3\nusemtl glass\nf 1/1 3/3 4/1\nusemtl tga\nf 1/1 2/2 4/1\nusemtl gone\nf 1/1 4/1 3/3\n"
          "usemtl undefined\nf 2/2 3/3 4/1\n");
  const MeshFile obj = read_mesh_file((f.root / "model" / "m.obj").string());
  fs::create_directories(f.root / "out");
  const fs::path output = f.root / "out" / "m.gltf";
  std::vector<std::string> not_carried;
  WriteOptions options;
  options.not_carried = &not_carried;
  write_mesh_file(output.string(), obj, FileFormat::gltf, compute_file_normals(obj, {}).normals, options);
  ASSERT_EQ(not_carried.size(), 1u);
  EXPECT_EQ(not_carried[0],
            "not converted to glTF: the OBJ's material statements (Ks), definitions of materials (undefined), base "
            "colour textures (mats/t.tga: glTF's core takes PNG and JPEG; mats/gone.png: not found)");
  const MeshFile gltf = read_mesh_file(output.string());
  const std::vector<Material>& materials = std::get<GltfDocument>(gltf.document).materials;
  ASSERT_EQ(materials.size(), 6u);  // the faces before any usemtl, and five named
  EXPECT_EQ(materials[0].name, "default");
  EXPECT_EQ(materials[0].base_color, (std::array<double, 4>{0.8, 0.8, 0.8, 1}));
  EXPECT_EQ(materials[1].name, "red");
  EXPECT_EQ(materials[1].base_color, (std::array<double, 4>{1, 0, 0, 1}));
  EXPECT_EQ(materials[1].metallic, 0.5);
  EXPECT_TRUE(
      fs::equivalent(output.parent_path() / materials[1].base_color_texture, f.root / "model" / "mats" / "red.png"))
      << materials[1].base_color_texture;
  EXPECT_EQ(materials[2].base_color, (std::array<double, 4>{0, 0, 1, 0.25}));
  EXPECT_TRUE(materials[3].base_color_texture.empty());
  EXPECT_TRUE(materials[4].base_color_texture.empty());
  EXPECT_EQ(materials[5].name, "undefined");
  EXPECT_EQ(materials[5].metallic, 0);
  const std::string text = read_file(output.string());
  const std::size_t blend = text.find("\"BLEND\"");
  EXPECT_NE(blend, std::string::npos);
  EXPECT_EQ(text.find("\"alphaMode\"", blend), std::string::npos);  // the glass only
}

}  // namespace
}  // namespace normals::io
