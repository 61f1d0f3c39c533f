// Wavefront OBJ: a document that keeps every statement it read, so that writing it back loses nothing.
//
// Understood: v (x y z, optional w or r g b), vt, vn, f with v, v/vt, v//vn, v/vt/vn and negative (relative)
// indices, polygons of any size, s (smoothing groups). Kept verbatim and in order: everything else (o, g,
// usemtl, mtllib, l, p, comments, unknown statements), and the v and vt lines themselves, so coordinates are
// written back digit for digit. Line continuations (a trailing backslash), CRLF and trailing blanks are read.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "normals/io/file_io.h"
#include "normals/io/normals_attribute.h"
#include "normals/io/progress.h"
#include "normals/mesh.h"

namespace normals::io {

enum class ObjStatementKind : std::uint8_t { vertex, texcoord, normal, face, smoothing, other };

// One statement, or a run of consecutive statements of one kind (v, vt, vn and f are kept as runs: a large file
// holds millions of them, and one entry each was a third of the document's memory).
struct ObjStatement {
  ObjStatementKind kind;
  std::uint32_t line;       // 1-based line of its (first statement's) first physical line
  std::uint32_t count = 1;  // statements in the run: each a logical line, one right after the other
  std::size_t begin;        // raw text [begin, end) in ObjDocument::text: of the whole run, continuations included,
  std::size_t end;          // the last line end excluded
};

// One statement of a run: its raw text (continuations included, line end excluded), its logical content
// (continuations joined) and its first physical line.
struct ObjLine {
  std::string_view raw;
  std::string_view content;
  std::uint32_t line;
};

constexpr Index no_index = ~Index(0);

struct ObjDocument {
  std::shared_ptr<const FileContents> storage;       // keeps `text` alive: a mapping of the file, or owned bytes
  std::string_view text;                             // the file as read; statements point into it
  std::vector<ObjStatement> statements;              // in file order, runs of v, vt, vn and f
  PolygonMesh mesh;                                  // v and f
  std::vector<Vec3d> normals;                        // vn, in order
  std::size_t texcoord_count = 0;                    // vt statements
  std::vector<Index> corner_texcoords;               // per corner: 0-based vt index or no_index; empty when no
                                                     // face refers to a texture coordinate
  std::vector<Index> corner_normals;                 // per corner: 0-based vn index or no_index; empty when
                                                     // normals_by_vertex
  bool normals_by_vertex = false;                    // every corner refers to its vertex's vn (f v//v, as the
                                                     // exporters of a normal per vertex write): corner c's normal
                                                     // is normals[mesh.face_indices[c]] (not held: 4 bytes a corner)
  std::vector<std::uint32_t> face_smoothing_groups;  // per face: the group of the last `s` before it; 0 = off;
                                                     // empty when the file has no `s` statement
  std::vector<std::string> warnings;                 // "LINE: what" for recoverable oddities (faces repeating a vertex)
  std::string directory;                             // where its mtllib names are relative to ("." for standard input)
};

// Calls visit for each statement of `run` (a statement of `document`), in order.
void for_each_statement(const ObjDocument& document, const ObjStatement& run,
                        const std::function<void(const ObjLine&)>& visit);

// Whether an `other` statement's text is a `keyword` statement: the keyword, then a blank.
bool is_statement(std::string_view statement, std::string_view keyword);

// Whether an `other` statement's text is an mtllib statement.
bool is_mtllib(std::string_view statement);

// The vertices of an `l` (a polyline) or `p` (points) statement's content, 0-based and in order: each reference's
// v (a /vt after it is not read); a negative one counted back from `defined_before` (the v statements before it),
// a positive one below `vertex_count`. Empty where a reference is malformed or names no vertex, or for another
// statement.
std::vector<Index> element_vertices(std::string_view content, std::size_t defined_before, std::size_t vertex_count);

// The library names of an mtllib statement: the whole rest of the line when that names a file in `folder`
// (exporters write one name, which may hold spaces), else its blank-separated words.
std::vector<std::string> mtllib_names(std::string_view statement, const std::string& folder);

// Parses OBJ text; path names the file in errors (IoError with the line: the first error in the file).
// threads: workers (0: all cores), each parsing a part of a large text (4 MiB or more a part); the document is
// the same for any count.
ObjDocument read_obj(std::shared_ptr<const FileContents> contents, const std::string& path,
                     const Progress& progress = {}, int threads = 1);
ObjDocument read_obj(std::string text, const std::string& path, const Progress& progress = {}, int threads = 1);

// What a document made from another format carries besides the mesh (a glTF's texture coordinates,
// objects and materials).
struct ObjExtras {
  std::string material_library;                        // the mtllib name; empty: none
  std::vector<std::array<float, 2>> corner_texcoords;  // empty, or per corner (OBJ's v upwards): the distinct
                                                       // values are written as vt lines
  struct Group {
    Index first_face;             // from this face on
    std::string object;           // `o` when it changes (empty: none)
    std::string material;         // `usemtl` when it changes (empty: none)
    std::vector<Index> segments;  // two vertices each, after the group's faces: an `l` each
    std::vector<Index> points;    // after them: a `p` each
  };
  std::vector<Group> groups;     // in face order; those after the last face written only with segments or points
  bool float_positions = false;  // the positions were floats (glTF, a float PLY): printed as the shortest float text
  std::vector<std::array<float, 3>> vertex_colours;  // empty, or per vertex in [0, 1]: written as v x y z r g b
};

// A document holding a mesh (and what `extras` gives), for writing a mesh that came from another format.
ObjDocument make_obj_document(const PolygonMesh& mesh, const ObjExtras& extras = {});

// Appends the document to out with `normals` in place of the file's own: all statements in their order,
// vn lines where the first vn stood (or before the first face), faces rewritten as v/vt/vn. Empty `normals`
// (no values, no corner_values) write the document without any normals: no vn, faces as v or v/vt. With a
// target_directory (the output's folder) other than the document's, each mtllib name is rewritten as a path
// relative to it that names the same .mtl file, so the materials stay reachable.
void write_obj(const ObjDocument& document, const NormalsAttribute& normals, std::string& out, const Drain& drain = {},
               const std::string& target_directory = {});

}  // namespace normals::io
