// Reading and writing mesh files by format: the entry point of the CLI and of library users who want files.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "normals/io/file_io.h"
#include "normals/io/gltf.h"
#include "normals/io/normals_attribute.h"
#include "normals/io/obj.h"
#include "normals/io/ply.h"

namespace normals::io {

enum class FileFormat { obj, ply, off, stl, gltf, glb };

std::string_view to_string(FileFormat format);
std::span<const FileFormat> all_file_formats();
std::optional<FileFormat> parse_file_format(std::string_view name);  // "obj", "ply", "off", "stl", "gltf", "glb"
// By the file name's extension, case-insensitively; nullopt for an unknown one.
std::optional<FileFormat> format_from_extension(std::string_view path);
// Whether a format can be written with vertex normals (OBJ, PLY, glTF, GLB).
bool can_write_normals(FileFormat format);
// Whether the format has a place for a value per vertex beside the normal (WriteOptions::normal_errors): PLY
// and glTF.
bool can_write_normal_errors(FileFormat format);
// Which formats are read and which written, in one sentence for help texts.
std::string formats_help();
// Why a format that cannot carry vertex normals is refused as an output, naming the ones that can:
// "stl cannot carry vertex normals: write .obj, .ply, .gltf or .glb".
std::string cannot_write_normals_message(FileFormat format);

// A file as read: the format's document, which keeps what the format carries beyond the mesh.
struct MeshFile {
  FileFormat format = FileFormat::obj;
  std::variant<ObjDocument, PlyDocument, PolygonMesh, GltfDocument> document;  // OFF reads as PLY; STL as a welded mesh
  std::vector<std::string> warnings;  // recoverable oddities, "LINE: what" where a line is known
  std::vector<std::string> notes;     // what reading did that a user may want to know (STL welding)

  const PolygonMesh& mesh() const;
};

// A fresh document of `mesh` in `format` (OBJ or PLY), for writing a mesh made in memory. Throws IoError for
// another format.
MeshFile make_mesh_file(const PolygonMesh& mesh, FileFormat format);

// Reads path ("-" is standard input) in `format`, or by extension, or (for "-" or an unknown extension) by
// the content's first bytes. Throws IoError: unreadable, malformed (with line or byte), or without faces.
// threads: workers for the formats that parse in parts (OBJ, binary PLY); 0 = all cores; the file is the same for any
// count.
MeshFile read_mesh_file(const std::string& path, std::optional<FileFormat> format = std::nullopt,
                        const Progress& progress = {}, int threads = 1);

// The normals to write when the file's own are to be kept: OBJ corners with a `vn` reference keep it, PLY
// vertices with a finite non-zero nx, ny, nz keep theirs; every other corner or vertex takes its normal from
// `computed` (per vertex or per corner). Per vertex when both the file's and the computed normals are (PLY
// with vertex normals), per corner otherwise (the kept normals followed by the computed ones needed).
// The file's own normals: per corner for OBJ (a corner without a vn reference has corner_values no_index),
// per vertex for PLY, OFF and glTF (a vertex may hold a zero or non-finite one); nullopt when it has none.
std::optional<NormalsAttribute> file_normals(const MeshFile& file);
// Whether file_normals has anything to give, without copying it.
bool has_file_normals(const MeshFile& file);

// Whether the file stores its normals in single precision (PLY float nx, glTF), so that computed normals
// must be rounded to float to be set against them.
bool stores_normals_as_float(const MeshFile& file);

struct KeptNormals {
  NormalsAttribute normals;
  std::size_t kept = 0;      // corners, or vertices when per vertex, that kept the file's normal
  std::size_t computed = 0;  // those that took a computed one
};
KeptNormals keep_existing_normals(const MeshFile& file, const NormalsAttribute& computed);

// Reverses the flagged faces in the document itself (orientation.h's convention), with everything that is
// per corner: OBJ texture and normal references, the PLY face index lists.
void flip_faces(MeshFile& file, const std::vector<std::uint8_t>& flipped);

struct WriteOptions {
  std::optional<PlyEncoding>
      ply_encoding;  // PLY output encoding; default: the input's, binary little-endian for others
  // The output's folder, for references to other files (OBJ mtllib, glTF image URIs) that must still resolve
  // from there; empty: the input's own folder (nothing rewritten). write_mesh_file sets it from its path.
  std::string target_directory;
  // An OBJ written from a glTF names its material library so ("" : none); write_mesh_file sets it to the
  // output's name with .mtl and writes the library beside it.
  std::string material_library;
  // When not null, receives one line naming what of the input a conversion leaves out, if anything: what the
  // output format cannot carry or this writer does not convert ("not converted to PLY: the OBJ's lines").
  std::vector<std::string>* not_carried = nullptr;
  // Empty, or per file vertex the estimated error of its normal in degrees (FileNormals::vertex_errors), written
  // as PLY's float vertex property normal_error or glTF's attribute _NORMAL_ERROR; other formats refuse it.
  std::span<const float> normal_errors;
};

// Appends `file` in `format` with `normals` to out: faithfully when the format is the file's own, as a fresh
// document of the mesh otherwise. Throws IoError for a format that cannot carry normals.
// `drain` (file_io.h) takes the text out as it grows, for OBJ and PLY.
void write_mesh(const MeshFile& file, FileFormat format, const NormalsAttribute& normals, const WriteOptions& options,
                std::string& out, const Drain& drain = {});

// write_mesh into path ("-" is standard output) through a temporary file renamed into place.
void write_mesh_file(const std::string& path, const MeshFile& file, FileFormat format, const NormalsAttribute& normals,
                     const WriteOptions& options = {});

}  // namespace normals::io
