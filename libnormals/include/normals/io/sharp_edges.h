// Where a file says its surface is sharp: OBJ smoothing groups, PLY edge elements, the file's normals where
// they differ across an edge, and edge lists given by the user. The marks feed per_corner_normals (corner_normals.h).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "normals/io/mesh_file.h"

namespace normals::io {

struct FileSharpEdges {
  std::vector<std::uint32_t> face_smoothing_groups;  // empty unless the OBJ file has `s` statements
  std::vector<std::array<Index, 2>> edges;           // from PLY edge elements
  std::size_t ply_edges = 0;                         // how many came from a PLY edge element
};

struct SharpEdgeSources {
  bool smoothing_groups = true;  // OBJ `s` groups, when the file has any
  bool ply_edge_element = true;  // every edge of a PLY `edge` element (vertex1, vertex2)
};

FileSharpEdges find_file_sharp_edges(const MeshFile& file, const SharpEdgeSources& sources = {});

// The edges of a connectivity (welded_indices, laid out as the file's face_indices with the same face_offsets:
// the file's own, or the welded one) whose two faces carry the file's normals more than split_normal_degrees
// apart at an endpoint (file_normals.h); with only_at_splits, only where those two corners are different file
// vertices at one position (a split). A corner without a usable normal never makes an edge sharp. Sorted.
std::vector<std::array<Index, 2>> edges_where_normals_differ(std::span<const Index> file_indices,
                                                             std::span<const Index> face_offsets,
                                                             std::span<const Index> welded_indices,
                                                             const NormalsAttribute& normals, bool only_at_splits);

// Reads a sharp-edge list: one edge a line as two 0-based vertex indices; blank lines and '#' comments are
// skipped. Throws IoError ("FILE:LINE: what") for anything else or an index >= vertex_count.
std::vector<std::array<Index, 2>> read_sharp_edge_list(const std::string& path, std::size_t vertex_count);

// Normals per corner with each distinct normal (bit for bit) stored once, numbered in the order of the first
// corner using it (an OBJ's vn lines). `normals` is per vertex or per corner of mesh; a corner whose index is
// out of range (an OBJ corner without vn) gets the zero normal. Each value is hashed once, not each corner.
NormalsAttribute deduplicate_normals(const PolygonMesh& mesh, const NormalsAttribute& normals);

// The same for one normal per corner.
NormalsAttribute deduplicate_corner_normals(std::span<const Vec3d> corner_normals);

}  // namespace normals::io
