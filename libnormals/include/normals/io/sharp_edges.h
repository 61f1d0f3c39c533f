// Where a file says its surface is sharp: OBJ smoothing groups, OBJ per-corner normal splits, PLY edge
// elements, and edge lists given by the user. The marks feed per_corner_normals (corner_normals.h).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "normals/io/mesh_file.h"

namespace normals::io {

struct FileSharpEdges {
  std::vector<std::uint32_t> face_smoothing_groups;  // empty unless the OBJ file has `s` statements
  std::vector<std::array<Index, 2>> edges;           // from PLY edge elements and corner-normal splits
  std::size_t ply_edges = 0;                         // how many came from a PLY edge element
  std::size_t normal_split_edges = 0;                // how many from differing per-corner normals
};

struct SharpEdgeSources {
  bool smoothing_groups = true;       // OBJ `s` groups, when the file has any
  bool ply_edge_element = true;       // every edge of a PLY `edge` element (vertex1, vertex2)
  bool corner_normal_splits = false;  // an edge whose two faces reference different normals at an endpoint
};

FileSharpEdges find_file_sharp_edges(const MeshFile& file, const SharpEdgeSources& sources = {});

// Reads a sharp-edge list: one edge a line as two 0-based vertex indices; blank lines and '#' comments are
// skipped. Throws IoError ("FILE:LINE: what") for anything else or an index >= vertex_count.
std::vector<std::array<Index, 2>> read_sharp_edge_list(const std::string& path, std::size_t vertex_count);

// Per-corner normals as a NormalsAttribute with each distinct normal (bit for bit) stored once.
NormalsAttribute deduplicate_corner_normals(std::span<const Vec3d> corner_normals);

}  // namespace normals::io
