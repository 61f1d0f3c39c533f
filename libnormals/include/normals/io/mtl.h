// Wavefront material libraries (.mtl), as far as Material (material.h) carries them, for converting an OBJ's
// materials to glTF and a glTF's to an OBJ.
//
// Read: newmtl, Kd, d, Tr (opacity 1 - Tr), Ke, Ns, Pr, Pm (the PBR extension Blender and three.js read) and
// map_Kd with its options. A material starts as Blender's OBJ importer starts one: base colour 0.8 grey,
// opaque, not metallic, not emissive, roughness 1, or from Ns as Blender reads it (1 - sqrt(Ns / 1000)) where
// there is no Pr. A base colour texture keeps Kd as its factor: the format multiplies the two, as three.js and
// assimp do (Blender drops Kd where there is a texture, and ignores Tr). Everything else (Ka, Ks, Ni, illum, the
// other maps) is named, not read.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "normals/io/material.h"
#include "normals/io/obj.h"

namespace normals::io {

struct MaterialLibrary {
  std::vector<Material> materials;    // in order of newmtl; a repeated name keeps its first definition
  std::vector<std::string> ignored;   // the statements' keywords not read ("Ks", "map_Bump"), each once, sorted
  std::vector<std::string> problems;  // "NAME line N: what" for statements not understood (a number missing)
};

// A material named `name` as a newmtl statement starts one (see above), for a material an OBJ uses and no
// library defines.
Material mtl_default_material(std::string name);

// The materials `text` defines; `name` names it in problems. Texture paths as the text gives them (relative
// to the library's folder), backslashes turned into slashes (Windows exporters write them).
MaterialLibrary parse_mtl(std::string_view text, const std::string& name);

// The materials of `obj`'s mtllib libraries, texture paths relative to obj.directory. A library is read only
// where it is a regular file inside the OBJ's folder (or below it); one that is not is a problem, not an error.
MaterialLibrary read_obj_materials(const ObjDocument& obj);

// .mtl text for `materials`: newmtl with its name, Kd, d, Ns (from the roughness, as parse_mtl reads it
// back), Pr, Pm, Ke where it is not black, map_Kd where there is a texture (its path as given).
std::string mtl_text(std::span<const Material> materials);

}  // namespace normals::io
