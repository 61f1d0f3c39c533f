#include "normals/io/off.h"

#include <cmath>
#include <limits>

#include "normals/io/io_error.h"
#include "normals/io/text_scanner.h"

namespace normals::io {
namespace {

// Walks the text a line at a time, skipping blank and comment lines, keeping the line number for errors.
class OffLines {
 public:
  OffLines(const std::string& text, const std::string& path) : scanner_(text), path_(path) {}

  // Positions the scanner on the next line with content; false at the end.
  bool next() {
    while (!scanner_.at_end()) {
      ++line_;
      const std::string_view content = scanner_.rest_of_line();
      const std::size_t hash = content.find('#');
      const std::string_view useful = content.substr(0, hash);
      if (useful.find_first_not_of(" \t\r") == std::string_view::npos) continue;
      current_ = TextScanner(useful);
      return true;
    }
    return false;
  }
  TextScanner& line() { return current_; }
  [[noreturn]] void fail(const std::string& what) const { throw IoError(path_, line_, -1, what); }
  void require_next(const char* what) {
    if (!next()) fail(std::string("unexpected end of file: expected ") + what);
  }

 private:
  TextScanner scanner_;
  TextScanner current_{std::string_view()};
  const std::string& path_;
  std::size_t line_ = 0;
};

std::size_t read_count(OffLines& lines, const char* what, std::size_t limit) {
  std::int64_t value;
  if (!lines.line().read_int(value)) lines.fail(std::string("expected the ") + what);
  if (value < 0 || static_cast<std::uint64_t>(value) > limit)
    lines.fail(std::string(what) + " " + std::to_string(value) + " is impossible for a file of this size");
  return static_cast<std::size_t>(value);
}

}  // namespace

PolygonMesh read_off(const std::string& text, const std::string& path) {
  OffLines lines(text, path);
  lines.require_next("the OFF header");
  const std::string_view keyword = lines.line().token();
  if (keyword.size() < 3 || keyword.substr(keyword.size() - 3) != "OFF")
    lines.fail("not an OFF file (expected OFF, COFF, NOFF or CNOFF, got '" + std::string(keyword) + "')");
  if (keyword.find('4') != std::string_view::npos || keyword.find('n') != std::string_view::npos)
    lines.fail("4D and nOFF variants are not supported");
  if (lines.line().at_line_end()) lines.require_next("the vertex and face counts");
  // Each vertex takes at least 6 bytes ("0 0 0\n"), each face 8: counts beyond that are lies.
  const std::size_t vertex_count = read_count(lines, "vertex count", text.size() / 6);
  const std::size_t face_count = read_count(lines, "face count", text.size() / 8);

  PolygonMesh mesh;
  mesh.positions.reserve(vertex_count);
  for (std::size_t v = 0; v < vertex_count; ++v) {
    lines.require_next("a vertex line");
    Vec3d p;
    for (int i = 0; i < 3; ++i) {
      if (!lines.line().read_double(p[i])) lines.fail("vertex " + std::to_string(v) + ": expected 3 coordinates");
      if (!std::isfinite(p[i])) lines.fail("vertex " + std::to_string(v) + ": coordinate is not finite");
    }
    mesh.positions.push_back(p);
  }
  std::vector<Index> face;
  mesh.face_offsets.reserve(face_count + 1);
  for (std::size_t f = 0; f < face_count; ++f) {
    lines.require_next("a face line");
    const std::size_t size = read_count(lines, "face size", text.size() / 2);
    if (size < 3)
      lines.fail("face " + std::to_string(f) + " has " + std::to_string(size) + " vertices (a face needs at least 3)");
    face.clear();
    for (std::size_t i = 0; i < size; ++i) {
      std::int64_t index;
      if (!lines.line().read_int(index))
        lines.fail("face " + std::to_string(f) + ": expected " + std::to_string(size) + " vertex indices");
      if (index < 0 || static_cast<std::size_t>(index) >= vertex_count)
        lines.fail("face " + std::to_string(f) + ": vertex index " + std::to_string(index) + " out of range (" +
                   std::to_string(vertex_count) + " vertices)");
      face.push_back(static_cast<Index>(index));
    }
    mesh.add_face(face);
  }
  return mesh;
}

}  // namespace normals::io
