#include "gltf_obj.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "normals/io/mtl.h"
#include "normals/io/sharp_edges.h"
#include "normals/weld.h"
#include "relative_reference.h"

namespace normals::io::detail {
namespace {

// Names OBJ can use: the glTF's where it gives one, else KIND_N; repeats made unique with a suffix.
std::vector<std::string> unique_names(const std::vector<std::string>& given, const std::string& kind) {
  std::vector<std::string> names;
  std::set<std::string> taken;
  for (std::size_t i = 0; i < given.size(); ++i) {
    std::string name = given[i].empty() ? kind + "_" + std::to_string(i) : given[i];
    for (char& c : name)
      if (c == '\n' || c == '\r') c = ' ';  // one line of OBJ
    std::string candidate = name;
    for (int k = 2; taken.count(candidate); ++k) candidate = name + "_" + std::to_string(k);
    taken.insert(candidate);
    names.push_back(candidate);
  }
  return names;
}

std::vector<std::string> material_names(const GltfDocument& gltf) {
  std::vector<std::string> names;
  for (const Material& m : gltf.materials) names.push_back(m.name);
  return unique_names(names, "material");
}

// Per welded vertex, the RGB of the glTF vertices welded into it (clamped to [0, 1]; NaN for a vertex without
// one, which takes the others', or white as glTF reads a missing COLOR_0): none when two of them differ, for OBJ
// gives a position one colour. `lost` names what is not carried.
std::vector<std::array<float, 3>> welded_colours(const std::vector<std::array<double, 4>>& colours,
                                                 const std::vector<Index>& welded, std::size_t count,
                                                 std::string& lost) {
  if (colours.empty()) return {};
  std::vector<std::array<float, 3>> out(count);
  std::vector<bool> seen(count, false);
  bool translucent = false;
  for (std::size_t v = 0; v < colours.size(); ++v) {
    if (std::isnan(colours[v][0])) continue;
    std::array<float, 3> rgb;
    for (std::size_t k = 0; k < 3; ++k) rgb[k] = static_cast<float>(std::clamp(colours[v][k], 0.0, 1.0));
    translucent = translucent || colours[v][3] < 1;
    if (seen[welded[v]] && out[welded[v]] != rgb) {
      lost = "vertex colours (a position with two colours; OBJ gives each one)";
      return {};
    }
    out[welded[v]] = rgb;
    seen[welded[v]] = true;
  }
  if (translucent) lost = "vertex colours' alpha";
  for (std::size_t v = 0; v < count; ++v)
    if (!seen[v]) out[v] = {1, 1, 1};
  return out;
}

// The mesh's positions, then each points and lines primitive's (the first of each in `first`), with their
// colours where the mesh has them (NaN for a primitive without: see welded_colours).
struct AllVertices {
  PolygonMesh positions;  // no faces
  std::vector<std::array<double, 4>> colours;
  std::vector<Index> first;
};

AllVertices all_vertices(const GltfDocument& gltf) {
  AllVertices all;
  all.positions.positions = gltf.mesh.positions;
  all.colours = gltf.colours;
  for (const GltfLoosePrimitive& l : gltf.loose) {
    all.first.push_back(static_cast<Index>(all.positions.positions.size()));
    all.positions.positions.insert(all.positions.positions.end(), l.positions.begin(), l.positions.end());
    if (gltf.colours.empty()) continue;
    if (l.colours.empty())
      all.colours.insert(all.colours.end(), l.positions.size(), {std::nan(""), 0, 0, 1});
    else
      all.colours.insert(all.colours.end(), l.colours.begin(), l.colours.end());
  }
  return all;
}

// Each primitive's object and material (triangles, points and lines, in mesh and primitive order), its
// points and segments by the OBJ's vertices (`welded`, from all_vertices' `first`).
std::vector<ObjExtras::Group> groups(const GltfDocument& gltf, const std::vector<Index>& welded,
                                     const std::vector<Index>& first) {
  const std::vector<std::string> objects = unique_names(gltf.mesh_names, "mesh");
  const std::vector<std::string> materials = material_names(gltf);
  const auto group = [&](int mesh, int material, Index first_face) {
    return ObjExtras::Group{
        first_face,
        static_cast<std::size_t>(mesh) < objects.size() ? objects[static_cast<std::size_t>(mesh)] : std::string(),
        material >= 0 && static_cast<std::size_t>(material) < materials.size()
            ? materials[static_cast<std::size_t>(material)]
            : std::string(),
        {},
        {}};
  };
  std::vector<ObjExtras::Group> result;
  auto triangles = gltf.primitives.begin();
  for (std::size_t l = 0; l <= gltf.loose.size(); ++l) {
    for (; triangles != gltf.primitives.end() &&
           (l == gltf.loose.size() ||
            std::pair{triangles->mesh, triangles->primitive} < std::pair{gltf.loose[l].mesh, gltf.loose[l].primitive});
         ++triangles)
      result.push_back(group(triangles->mesh, triangles->material, triangles->first_face));
    if (l == gltf.loose.size()) break;
    const GltfLoosePrimitive& loose = gltf.loose[l];
    result.push_back(group(loose.mesh, loose.material, loose.first_face));
    std::vector<Index>& elements = loose.points ? result.back().points : result.back().segments;
    for (const Index v : loose.vertices) elements.push_back(welded[first[l] + v]);
  }
  return result;
}

}  // namespace

std::string gltf_material_library(const GltfDocument& gltf, const std::string& target_directory) {
  const std::vector<std::string> names = material_names(gltf);
  std::vector<Material> materials = gltf.materials;
  for (std::size_t m = 0; m < materials.size(); ++m) {
    materials[m].name = names[m];
    if (!materials[m].base_color_texture.empty())
      materials[m].base_color_texture =
          rebased_reference(materials[m].base_color_texture, gltf.directory, target_directory);
  }
  return "# materials of a glTF file: base colour, metallic-roughness, emission, base colour texture\n" +
         mtl_text(materials);
}

GltfAsObj gltf_as_obj(const GltfDocument& gltf, const NormalsAttribute& normals, const std::string& library_name) {
  const PolygonMesh& plain = gltf.mesh;
  // Positions welded exactly: glTF splits vertices for every attribute, OBJ indexes each attribute apart.
  // The points' and lines' are welded with them, so a line along an edge is drawn between its vertices (no
  // copy of a large mesh's positions where there are none).
  const AllVertices all = gltf.loose.empty() ? AllVertices{} : all_vertices(gltf);
  const PolygonMesh& positions = gltf.loose.empty() ? plain : all.positions;
  const std::vector<Index> representative = weld_vertices(positions, 0);
  std::vector<Index> welded(positions.vertex_count());
  PolygonMesh mesh;
  for (std::size_t v = 0; v < positions.vertex_count(); ++v) {
    if (representative[v] == v) {
      welded[v] = static_cast<Index>(mesh.positions.size());
      mesh.positions.push_back(positions.positions[v]);
    } else {
      welded[v] = welded[representative[v]];
    }
  }
  mesh.face_offsets = plain.face_offsets;
  mesh.face_indices.reserve(plain.corner_count());
  for (const Index v : plain.face_indices) mesh.face_indices.push_back(welded[v]);

  GltfAsObj result;
  ObjExtras extras;
  extras.float_positions = true;  // glTF positions are floats
  extras.vertex_colours =
      welded_colours(gltf.loose.empty() ? gltf.colours : all.colours, welded, mesh.vertex_count(), result.colours_lost);
  if (!gltf.materials.empty()) extras.material_library = library_name;
  if (!gltf.texcoords.empty())
    for (const Index v : plain.face_indices)  // glTF's v runs downwards
      extras.corner_texcoords.push_back(
          {static_cast<float>(gltf.texcoords[v][0]), static_cast<float>(1 - gltf.texcoords[v][1])});
  extras.groups = groups(gltf, welded, all.first);

  result.document = make_obj_document(mesh, extras);
  // Per corner, the distinct values only (none: written without normals).
  if (!normals.per_corner() && normals.values.empty()) return result;
  result.normals = deduplicate_normals(plain, normals);
  return result;
}

}  // namespace normals::io::detail
