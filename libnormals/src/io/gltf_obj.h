// glTF -> OBJ: what OBJ can carry of a glTF file, for writing one as the other.
#pragma once

#include <string>

#include "normals/io/gltf.h"
#include "normals/io/obj.h"

namespace normals::io::detail {

struct GltfAsObj {
  ObjDocument document;      // welded positions, TEXCOORD_0 as vt (v flipped), `o` per mesh, `usemtl` per material,
                             // COLOR_0 as v x y z r g b where each position has one colour
  NormalsAttribute normals;  // per corner of document.mesh, distinct values
  std::string colours_lost;  // what of COLOR_0 the OBJ lacks ("vertex colours' alpha"), or empty
};

// `normals` are per vertex or per corner of gltf.mesh (none: none written). Materials are named by their glTF
// names (made unique, material_N where there is none). Without a library_name no mtllib is written.
GltfAsObj gltf_as_obj(const GltfDocument& gltf, const NormalsAttribute& normals, const std::string& library_name);

// The .mtl text of the glTF's materials (mtl_text), by the names gltf_as_obj uses, each texture's path rebased
// from the glTF's folder to `target_directory`, where the .mtl is written.
std::string gltf_material_library(const GltfDocument& gltf, const std::string& target_directory);

}  // namespace normals::io::detail
