// glTF 2.0 (.gltf with its buffers, .glb) through tinygltf: every triangle primitive's positions and indices
// form the plain mesh (primitives after one another, vertices not shared between them); writing adds a
// NORMAL attribute per primitive and carries everything else of the model through (other attributes,
// materials, nodes, animations, extras). tinygltf stays out of this header.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "normals/io/material.h"
#include "normals/io/normals_attribute.h"
#include "normals/mesh.h"

namespace normals::io {

struct GltfModel;  // the tinygltf model, opaque here

// Which vertices of the plain mesh a primitive owns.
struct GltfPrimitive {
  int mesh = 0;
  int primitive = 0;
  Index first_vertex = 0;
  Index vertex_count = 0;
  Index first_face = 0;  // its triangles in the plain mesh (strips and fans as triangles)
  Index face_count = 0;
  int material = -1;  // index into GltfDocument::materials, or -1
};

// A points or lines primitive (lines, strips and loops as segments), read apart from the mesh: it has no normals.
struct GltfLoosePrimitive {
  int mesh = 0;
  int primitive = 0;
  int material = -1;                           // index into GltfDocument::materials, or -1
  bool points = false;                         // else segments
  Index first_face = 0;                        // the mesh's faces read before it: where it stands among them
  std::vector<Vec3d> positions;                // its POSITION
  std::vector<std::array<double, 4>> colours;  // COLOR_0 per position, RGBA; empty unless it has finite ones
  std::vector<Index> vertices;                 // into positions: two per segment, or one per point
};

struct GltfDocument {
  std::shared_ptr<GltfModel> model;
  PolygonMesh mesh;
  std::vector<GltfPrimitive> primitives;  // the triangle primitives, in mesh and primitive order
  std::vector<Vec3d> normals;             // the primitives' own NORMAL attributes; empty unless all have one
  std::vector<std::array<double, 2>>
      texcoords;  // TEXCOORD_0 per vertex (glTF's v, downwards); empty unless every primitive has finite ones
  std::vector<std::array<double, 4>> colours;  // COLOR_0 per vertex, RGBA; empty unless every primitive has finite ones
  std::vector<Material> materials;             // every material of the file, in order
  std::vector<std::string> mesh_names;         // per glTF mesh
  std::vector<GltfLoosePrimitive> loose;       // the points and lines primitives read, in mesh and primitive order
  std::vector<std::string> warnings;           // tinygltf's warnings, Draco streams left as they are, points and
                                               // lines not read (a bad accessor: the triangles do not need them)
  bool binary = false;                         // read from .glb
  std::string directory;                       // the folder its relative URIs are relative to ("." for standard input)
  bool faces_rewritten = false;                // mesh faces changed (reoriented): written as indexed triangle lists
};

// Reads a .gltf (buffers and images resolved relative to its directory) or .glb file. Images are not decoded.
GltfDocument read_gltf(std::string_view bytes, const std::string& path, bool binary);

// Thrown when a model that was read cannot be written back faithfully (a tinygltf limitation).
struct GltfWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What the file holds that neither an OBJ nor a PLY made from it carries, as a comma-separated list ("node
// transforms, skins"), or empty: both keep positions, normals, TEXCOORD_0 and COLOR_0 (where every primitive
// has them), the OBJ also meshes as objects, the materials, and the points and lines read.
std::string gltf_features_lost(const GltfDocument& document);

// The MIME type glTF's core gives an image file by its name's extension ("image/png", "image/jpeg"; any case),
// or empty for an image glTF cannot hold without an extension.
std::string gltf_image_mime_type(const std::string& path);

struct GltfWriteOptions {
  bool binary = false;           // .glb (every buffer in its BIN chunk), else .gltf (buffers embedded as data URIs)
  std::string target_directory;  // the output's folder, which relative image URIs are rewritten to resolve from;
                                 // the document's own directory when empty
  std::span<const float> normal_errors;  // empty, or per document vertex: each primitive's _NORMAL_ERROR attribute
};

// Appends the model with `normals` as each primitive's NORMAL attribute: one self-contained file, a .glb with
// all its binary data in the BIN chunk (whatever the input: data URIs, external .bin files, a .glb) or a .gltf
// with its buffers embedded. Per-vertex normals leave everything else as it was. Per-corner normals (creases)
// split each primitive's vertices where their corners disagree: every attribute and morph target is copied to
// the copies, and the primitive becomes an indexed triangle list; so does every primitive when
// faces_rewritten. What nothing refers to afterwards (the replaced accessors, their buffer views and bytes) is
// not written and indices are renumbered, unless an extension in use that may refer to accessors or views is
// not known here (then all is kept). Images are carried by URI, rebased to the output's folder. Sparse
// accessors cannot be split (GltfWriteError).
void write_gltf(const GltfDocument& document, const NormalsAttribute& normals, const GltfWriteOptions& options,
                std::string& out);

// The most primitives write_new_gltf makes (one per object, material and kind of element): tinygltf holds some
// 18 KB for each while it writes, so more would let a small file (a face per material) take gigabytes.
constexpr std::size_t max_new_gltf_primitives = std::size_t{1} << 14;

// Elements beside the faces: OBJ's `l` polylines as segments, its `p` points.
struct LooseElements {
  std::vector<Index> vertices;               // mesh vertices: two per segment, or one per point
  std::vector<std::array<float, 4>> colors;  // empty, or per entry of `vertices`, RGBA in [0, 1]
  std::vector<std::uint32_t> materials;      // empty, or per element: index into MeshAttributes::materials
  std::vector<std::uint32_t> objects;        // empty, or per element: index into MeshAttributes::object_names
};

// What a mesh from another format brings to a new glTF file, per corner of the mesh and beside it.
struct MeshAttributes {
  std::vector<std::array<float, 2>> texcoords;  // empty, or per corner (OBJ's v, upwards)
  std::vector<std::array<float, 4>> colors;     // empty, or per corner, RGBA in [0, 1]
  std::vector<std::uint32_t> face_materials;    // empty, or per face: index into materials
  std::vector<Material> materials;              // one primitive per material; texture paths relative to the
                                                // output's folder
  std::vector<std::uint32_t> face_objects;      // empty, or per face: index into object_names
  std::vector<std::string> object_names;        // one glTF mesh and node per object
  LooseElements segments;                       // drawn as LINES, without normals
  LooseElements points;                         // drawn as POINTS, without normals
};

// The primitives write_new_gltf makes of `attributes` over a mesh of `face_count` faces: one per object, material
// and kind of element (triangles, segments, points) that has any.
std::size_t new_gltf_primitive_count(const MeshAttributes& attributes, std::size_t face_count);

// A new glTF model of `mesh`: a mesh (and node) per object, of a triangle primitive per material (polygons
// fanned) and a LINES and a POINTS one per material of its loose elements, a vertex per distinct (position, normal,
// texcoord, colour) within each, 32-bit indices; POSITION with its
// bounds, NORMAL (unit, zero ones as +z), TEXCOORD_0 (v flipped to glTF's), COLOR_0; the materials with their factors
// and base colour textures (images by URI, written as given: none where the mesh has no texture coordinates).
// `normal_errors`: as GltfWriteOptions', per mesh vertex. Throws GltfWriteError beyond max_new_gltf_primitives.
void write_new_gltf(const PolygonMesh& mesh, const NormalsAttribute& normals, const MeshAttributes& attributes,
                    bool binary, std::string& out, std::span<const float> normal_errors = {});

}  // namespace normals::io
