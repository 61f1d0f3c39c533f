// PLY (ascii, binary little and big endian): a document that keeps every element, property, comment and
// obj_info line, so that writing it back loses nothing.
//
// The vertex element's x, y, z and the face element's vertex_indices (or vertex_index) list fill the
// document's mesh, and nx, ny, nz its normals: those properties hold no values of their own (their column
// says where the values are), so a large file's mesh is in memory once. Other values, of every type, are held
// as double, which represents each PLY type (up to 32-bit integers and float64) exactly.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "normals/io/file_io.h"
#include "normals/io/normals_attribute.h"
#include "normals/io/progress.h"
#include "normals/mesh.h"

namespace normals::io {

enum class PlyType : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, float32, float64 };
enum class PlyEncoding : std::uint8_t { ascii, binary_little_endian, binary_big_endian };

// Where a property's values are: its own `values`, or the document's mesh (positions, face_indices with
// face_offsets) or normals.
enum class PlyColumn : std::uint8_t { own, x, y, z, nx, ny, nz, vertex_indices };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;  // of the value, or of a list's items
  bool is_list = false;
  PlyType count_type = PlyType::uint8;  // of a list's length
  std::vector<double> values;           // own column: scalars one per record; lists every item in record order
  std::vector<Index> list_offsets;      // own list: record r's items are [list_offsets[r], list_offsets[r+1])
  PlyColumn column = PlyColumn::own;    // not own: values and list_offsets are empty
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;

  PlyProperty* find(std::string_view property_name);
  const PlyProperty* find(std::string_view property_name) const;
};

// A comment or obj_info line of the header, with the number of elements declared before it, so it is
// written back in its place.
struct PlyHeaderLine {
  std::string text;  // the whole line, keyword included
  std::size_t before_element;
};

struct PlyDocument {
  PlyEncoding encoding = PlyEncoding::binary_little_endian;
  std::vector<PlyHeaderLine> header_lines;
  std::vector<PlyElement> elements;
  PolygonMesh mesh;                   // from vertex x, y, z and the face index lists
  std::vector<Vec3d> normals;         // from vertex nx, ny, nz; empty if absent
  std::vector<std::string> warnings;  // "what (where)" for recoverable oddities (faces repeating a vertex)

  PlyElement* find(std::string_view element_name);
  const PlyElement* find(std::string_view element_name) const;
};

// Parses a PLY file's bytes; path names the file in errors (IoError with the line, or the byte offset of
// binary data). Binary vertex records and triangle faces are read in parts on up to `threads` workers (0: all
// hardware threads); the document is the same for any count.
PlyDocument read_ply(std::string_view bytes, const std::string& path, const Progress& progress = {}, int threads = 1);

// A document holding just a mesh (float positions where every coordinate is a float exactly, else double).
PlyDocument make_ply_document(const PolygonMesh& mesh);

// Appends the document to out with `normals` as the vertex element's nx, ny, nz (added or replaced; float
// unless x is double), in `encoding` (default: the document's). Per-corner normals split vertices as
// VertexSplit describes: every vertex property is copied to the copies and the face lists are rewritten.
// Empty `normals` write the vertex element's properties as they are (a mesh without normals stays so).
// `normal_errors`, when not empty (one per document vertex), becomes the float vertex property normal_error
// (replacing the document's own, if any), a split vertex taking its source's.
void write_ply(const PlyDocument& document, const NormalsAttribute& normals, std::string& out,
               std::optional<PlyEncoding> encoding = std::nullopt, const Drain& drain = {},
               std::span<const float> normal_errors = {});

std::string_view to_string(PlyType type);

}  // namespace normals::io
