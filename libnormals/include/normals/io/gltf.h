// glTF 2.0 (.gltf with its buffers, .glb) through tinygltf: every triangle primitive's positions and indices
// form the plain mesh (primitives after one another, vertices not shared between them); writing adds a
// NORMAL attribute per primitive and carries everything else of the model through (other attributes,
// materials, nodes, animations, extras). tinygltf stays out of this header.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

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
};

struct GltfDocument {
  std::shared_ptr<GltfModel> model;
  PolygonMesh mesh;
  std::vector<GltfPrimitive> primitives;  // the triangle primitives, in mesh and primitive order
  std::vector<Vec3d> normals;             // the primitives' own NORMAL attributes; empty unless all have one
  std::vector<std::string> warnings;      // primitives skipped (points, lines), tinygltf's warnings
  bool binary = false;                    // read from .glb
  std::string directory;                  // the folder its relative URIs are relative to ("." for standard input)
  bool faces_rewritten = false;           // mesh faces changed (reoriented): written as indexed triangle lists
};

// Reads a .gltf (buffers and images resolved relative to its directory) or .glb file. Images are not decoded.
GltfDocument read_gltf(std::string_view bytes, const std::string& path, bool binary);

// Thrown when a model that was read cannot be written back faithfully (a tinygltf limitation).
struct GltfWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct GltfWriteOptions {
  bool binary = false;           // .glb (every buffer in its BIN chunk), else .gltf (buffers embedded as data URIs)
  std::string target_directory;  // the output's folder, which relative image URIs are rewritten to resolve from;
                                 // the document's own directory when empty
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

}  // namespace normals::io
