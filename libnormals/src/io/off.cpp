#include "normals/io/off.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "normals/io/io_error.h"
#include "normals/io/text_scanner.h"

namespace normals::io {
namespace {

// Walks the text a line at a time, skipping blank and comment lines, keeping the line number for errors.
class OffLines {
 public:
  OffLines(std::string_view text, const std::string& path) : scanner_(text), path_(path) {}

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
  std::size_t position() const { return scanner_.position(); }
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

// Colours as read: 3 or 4 channels per row, integers 0-255 or floats 0-1 (Geomview's convention). All values
// integral and some above 1 means integers; anything else, floats.
struct Colours {
  std::vector<double> values;
  std::size_t channels = 0;
  bool consistent = true;
  bool all_integral = true;
  double largest = 0;

  void add(std::span<const double> channel_values) {
    if (values.empty() && channels == 0) channels = channel_values.size();
    if (channel_values.size() != channels) consistent = false;
    for (const double c : channel_values) {
      values.push_back(c);
      all_integral = all_integral && c == std::floor(c) && c >= 0 && c <= 255;
      largest = std::max(largest, c);
    }
  }
  bool integers() const { return all_integral && largest > 1; }
  bool usable(std::size_t rows) const {
    return consistent && (channels == 3 || channels == 4) && values.size() == rows * channels;
  }
};

// Reads every number left on the line.
void read_rest(TextScanner& line, std::vector<double>& numbers) {
  numbers.clear();
  double value;
  while (line.read_double(value)) numbers.push_back(value);
}

void add_colour_properties(PlyElement& element, const Colours& colours) {
  static constexpr const char* names[] = {"red", "green", "blue", "alpha"};
  for (std::size_t channel = 0; channel < colours.channels; ++channel) {
    PlyProperty p{
        names[channel], colours.integers() ? PlyType::uint8 : PlyType::float32, false, PlyType::uint8, {}, {}};
    p.values.reserve(element.count);
    for (std::size_t r = 0; r < element.count; ++r) p.values.push_back(colours.values[r * colours.channels + channel]);
    element.properties.push_back(std::move(p));
  }
}

}  // namespace

PlyDocument read_off(std::string_view text, const std::string& path, const Progress& progress) {
  OffLines lines(text, path);
  lines.require_next("the OFF header");
  const std::string_view keyword = lines.line().token();
  if (keyword.size() < 3 || keyword.substr(keyword.size() - 3) != "OFF")
    lines.fail("not an OFF file (expected OFF, COFF, NOFF or CNOFF, got '" + std::string(keyword) + "')");
  if (keyword.find('4') != std::string_view::npos || keyword.find('n') != std::string_view::npos ||
      keyword.find("ST") != std::string_view::npos)
    lines.fail("the " + std::string(keyword) + " variant is not supported (OFF, COFF, NOFF, CNOFF are)");
  const bool has_normals = keyword.find('N') != std::string_view::npos;
  const bool has_colours = keyword.find('C') != std::string_view::npos;
  if (lines.line().at_line_end()) lines.require_next("the vertex and face counts");
  // Each vertex takes at least 6 bytes ("0 0 0\n"), each face 8: counts beyond that are lies.
  const std::size_t vertex_count = read_count(lines, "vertex count", text.size() / 6);
  const std::size_t face_count = read_count(lines, "face count", text.size() / 8);

  PlyDocument document;
  document.encoding = PlyEncoding::binary_little_endian;
  PolygonMesh& mesh = document.mesh;
  mesh.positions.reserve(vertex_count);
  std::vector<double> numbers;
  Colours vertex_colours, face_colours;
  for (std::size_t v = 0; v < vertex_count; ++v) {
    if (progress && (v & 0xffff) == 0) progress(lines.position(), text.size());
    lines.require_next("a vertex line");
    read_rest(lines.line(), numbers);
    const std::size_t needed = has_normals ? 6 : 3;
    if (numbers.size() < needed || !lines.line().at_line_end())
      lines.fail("vertex " + std::to_string(v) + ": expected " + std::to_string(needed) + " numbers");
    const Vec3d p{numbers[0], numbers[1], numbers[2]};
    if (!is_finite(p)) lines.fail("vertex " + std::to_string(v) + ": coordinate is not finite");
    mesh.positions.push_back(p);
    if (has_normals) document.normals.push_back({numbers[3], numbers[4], numbers[5]});
    if (has_colours) vertex_colours.add(std::span(numbers).subspan(needed));
  }
  std::vector<Index> face;
  mesh.face_offsets.reserve(face_count + 1);
  for (std::size_t f = 0; f < face_count; ++f) {
    if (progress && (f & 0xffff) == 0) progress(lines.position(), text.size());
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
    read_rest(lines.line(), numbers);
    if (!lines.line().at_line_end()) lines.fail("face " + std::to_string(f) + ": non-numeric token after the indices");
    face_colours.add(numbers);
    mesh.add_face(face);
  }

  if (progress) progress(text.size(), text.size());
  PlyElement vertex = make_ply_document(PolygonMesh{mesh.positions, {0}, {}}).elements.front();
  if (has_normals) {
    for (int i = 0; i < 3; ++i) {
      PlyProperty n{std::string("n") + "xyz"[i], PlyType::float32, false, PlyType::uint8, {}, {}};
      for (const Vec3d& normal : document.normals) n.values.push_back(normal[i]);
      vertex.properties.push_back(std::move(n));
    }
  }
  if (has_colours && vertex_colours.usable(vertex_count))
    add_colour_properties(vertex, vertex_colours);
  else if (has_colours)
    document.warnings.push_back("vertex colours are not 3 or 4 numbers on every vertex: dropped");
  PlyElement faces = make_ply_document(mesh).elements.back();
  if (face_colours.usable(face_count))
    add_colour_properties(faces, face_colours);
  else if (!face_colours.values.empty())
    document.warnings.push_back("face colours are not 3 or 4 numbers on every face: dropped");
  document.elements = {std::move(vertex), std::move(faces)};
  return document;
}

}  // namespace normals::io
