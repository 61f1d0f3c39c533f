#include "normals/io/obj.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "normals/io/io_error.h"
#include "normals/io/text_scanner.h"
#include "relative_reference.h"

namespace normals::io {
namespace {

// Statements of the OBJ specification that are kept verbatim without a warning.
using namespace std::string_view_literals;
constexpr std::array known_other_keywords{
    "vp"sv,       "l"sv,    "p"sv,          "o"sv,         "g"sv,     "usemtl"sv, "mtllib"sv, "cstype"sv,
    "deg"sv,      "bmat"sv, "step"sv,       "curv"sv,      "curv2"sv, "surf"sv,   "parm"sv,   "trim"sv,
    "hole"sv,     "scrv"sv, "sp"sv,         "end"sv,       "con"sv,   "mg"sv,     "bevel"sv,  "c_interp"sv,
    "d_interp"sv, "lod"sv,  "shadow_obj"sv, "trace_obj"sv, "ctech"sv, "stech"sv,  "maplib"sv, "usemap"sv};

struct ParseContext {
  const std::string& path;
  std::uint32_t line;
  [[noreturn]] void fail(const std::string& what) const { throw IoError(path, line, -1, what); }
};

// Reads `count` finite coordinates; more numbers may follow (w, or a vertex colour) but nothing else.
template <std::size_t count>
std::array<double, count> read_coordinates(TextScanner& scanner, const ParseContext& context, std::string_view keyword,
                                           std::size_t required) {
  std::array<double, count> values{};
  std::size_t i = 0;
  double value;
  while (scanner.read_double(value)) {
    if (!std::isfinite(value)) context.fail(std::string(keyword) + ": coordinate is not finite");
    if (i < count) values[i] = value;
    ++i;
  }
  if (!scanner.at_line_end())
    context.fail(std::string(keyword) + ": non-numeric token '" + std::string(scanner.token()) + "'");
  if (i < required)
    context.fail(std::string(keyword) + ": expected " + std::to_string(required) + " coordinates, got " +
                 std::to_string(i));
  return values;
}

// Resolves a 1-based or negative (relative) OBJ index against the count defined so far.
Index resolve_index(std::int64_t index, std::size_t defined, const ParseContext& context, const char* what) {
  if (index == 0) context.fail(std::string("face: ") + what + " index 0 (OBJ indices start at 1)");
  const std::int64_t resolved = index > 0 ? index - 1 : static_cast<std::int64_t>(defined) + index;
  if (resolved < 0)
    context.fail(std::string("face: relative ") + what + " index " + std::to_string(index) +
                 " points before the first one");
  if (resolved >= static_cast<std::int64_t>(no_index)) context.fail(std::string("face: ") + what + " index too large");
  return static_cast<Index>(resolved);
}

// Joins continuation lines (ending in a backslash) into one logical statement.
struct LogicalLine {
  std::size_t raw_begin, raw_end, next;
  std::uint32_t physical_lines;
  std::string_view content;  // what to parse: the raw text itself, or `joined`
};

LogicalLine next_logical_line(std::string_view text, std::size_t position, std::string& joined) {
  LogicalLine result{position, position, position, 0, {}};
  bool continued = false;
  joined.clear();
  while (true) {
    std::size_t newline = text.find('\n', position);
    const std::size_t line_end = newline == std::string_view::npos ? text.size() : newline;
    std::size_t content_end = line_end;
    if (content_end > position && text[content_end - 1] == '\r') --content_end;
    std::size_t trimmed = content_end;
    // Stray carriage returns count as blanks, so that a line means the same after its ending is normalized.
    while (trimmed > position && (text[trimmed - 1] == ' ' || text[trimmed - 1] == '\t' || text[trimmed - 1] == '\r'))
      --trimmed;
    ++result.physical_lines;
    result.raw_end = content_end;
    result.next = newline == std::string_view::npos ? text.size() : newline + 1;
    const bool continues = trimmed > position && text[trimmed - 1] == '\\' && result.next < text.size();
    if (!continues && !continued) {
      result.content = text.substr(position, content_end - position);
      return result;
    }
    continued = true;
    joined.append(text.substr(position, (continues ? trimmed - 1 : content_end) - position));
    if (!continues) {
      result.content = joined;
      return result;
    }
    joined.push_back(' ');
    position = result.next;
  }
}

// "v x y z" or "vn x y z", shortest round-trip numbers of type T (double, or float for values that were floats:
// the shortest text that reads back to the same float), no line end; made in a buffer and appended once.
template <class T>
void append_coordinates(std::string& out, std::string_view keyword, Vec3d p) {
  char buffer[8 + 3 * 32];  // a keyword and three shortest doubles (at most 24 characters each) with spaces
  char* at = std::copy(keyword.begin(), keyword.end(), buffer);
  char* const end = buffer + sizeof buffer;
  for (int i = 0; i < 3; ++i) {
    if (i > 0) *at++ = ' ';
    at = std::to_chars(at, end, static_cast<T>(p[i])).ptr;
  }
  out.append(buffer, at);
}

void append_statement(std::string& out, const char* keyword, Vec3d p) {
  append_coordinates<double>(out, keyword, p);
}

void append_float_statement(std::string& out, const char* keyword, Vec3d p) {
  append_coordinates<float>(out, keyword, p);
}

// Room for what the text will add, estimated from 64 samples of 16 KiB spread over it (v, vn, f at the start of
// a line; three corners a face) and 5% more, so that the arrays do not grow by doubling: each doubling copies the
// array and keeps both alive, which for a large file was the reader's peak and a tenth of its time. Counting
// every line was itself a tenth; room reserved and not used is never touched, so costs no memory. Only a
// reservation: a file the samples misjudge just grows as before.
void reserve_for(std::string_view text, ObjDocument& document, std::vector<std::uint32_t>& face_lines) {
  constexpr std::size_t samples = 64, sample_bytes = 16 * 1024;
  const std::size_t stride = std::max(sample_bytes, text.size() / samples);
  std::size_t lines = 0, vertices = 0, normals = 0, faces = 0, sampled = 0;
  for (std::size_t begin = 0; begin < text.size(); begin += stride) {
    const std::size_t end = std::min(text.size(), begin + sample_bytes);
    // The lines that start inside the sample: the first after the newline before it (the text's first at 0).
    std::size_t at = begin == 0 ? 0 : text.find('\n', begin - 1);
    if (at == std::string_view::npos) break;
    if (begin > 0) ++at;
    while (at < end) {
      const std::string_view start = text.substr(at, 3);
      ++lines;
      vertices += start.starts_with("v ");
      normals += start.starts_with("vn ");
      faces += start.starts_with("f ");
      const std::size_t newline = text.find('\n', at);
      if (newline == std::string_view::npos) break;
      at = newline + 1;
    }
    sampled += end - begin;
  }
  const double scale = sampled == 0 ? 0.0 : 1.05 * static_cast<double>(text.size()) / static_cast<double>(sampled);
  const auto estimate = [&](std::size_t count) {
    return static_cast<std::size_t>(static_cast<double>(count) * scale) + 16;
  };
  document.statements.reserve(estimate(lines));
  document.mesh.positions.reserve(estimate(vertices));
  document.normals.reserve(estimate(normals));
  document.mesh.face_offsets.reserve(estimate(faces) + 1);
  document.mesh.face_indices.reserve(3 * estimate(faces));
  document.corner_texcoords.reserve(3 * estimate(faces));
  document.corner_normals.reserve(3 * estimate(faces));
  document.face_smoothing_groups.reserve(estimate(faces));
  face_lines.reserve(estimate(faces));
}

}  // namespace

ObjDocument read_obj(std::string text, const std::string& path, const Progress& progress) {
  return read_obj(FileContents::hold(std::move(text)), path, progress);
}

ObjDocument read_obj(std::shared_ptr<const FileContents> contents, const std::string& path, const Progress& progress) {
  ObjDocument document;
  document.storage = std::move(contents);
  const std::filesystem::path folder = std::filesystem::path(path == "-" ? "" : path).parent_path();
  document.directory = (folder.empty() ? std::filesystem::path(".") : folder).string();
  document.text = document.storage->view();
  const std::string_view all = document.text;
  std::vector<std::uint32_t> face_lines;  // to name the line of a face whose index turns out out of range
  reserve_for(all, document, face_lines);
  std::uint32_t smoothing_group = 0;
  std::uint32_t line = 1;
  std::string joined;
  std::vector<Index> face;
  std::size_t next_hash = all.find('#');
  for (std::size_t position = 0; position < all.size();) {
    const LogicalLine logical = next_logical_line(all, position, joined);
    const ParseContext context{path, line};
    std::string_view content = logical.content;
    // The next '#' in the whole text, found again only once passed: one search per line was a tenth of reading.
    if (next_hash < position) next_hash = all.find('#', position);
    if (next_hash < logical.next)
      if (const std::size_t hash = content.find('#'); hash != std::string_view::npos) content = content.substr(0, hash);
    TextScanner scanner(content);
    const std::string_view keyword = scanner.token();
    ObjStatementKind kind = ObjStatementKind::other;

    if (keyword == "v") {
      kind = ObjStatementKind::vertex;
      const auto p = read_coordinates<3>(scanner, context, keyword, 3);
      document.mesh.positions.push_back({p[0], p[1], p[2]});
    } else if (keyword == "vn") {
      kind = ObjStatementKind::normal;
      const auto n = read_coordinates<3>(scanner, context, keyword, 3);
      document.normals.push_back({n[0], n[1], n[2]});
    } else if (keyword == "vt") {
      kind = ObjStatementKind::texcoord;
      read_coordinates<3>(scanner, context, keyword, 1);
      ++document.texcoord_count;
    } else if (keyword == "f") {
      kind = ObjStatementKind::face;
      face.clear();
      while (!scanner.at_line_end()) {
        std::int64_t v, vt = 0, vn = 0;
        if (!scanner.read_int(v)) context.fail("face: non-numeric token '" + std::string(scanner.token()) + "'");
        const std::string_view rest = scanner.text().substr(scanner.position());
        if (!rest.empty() && rest[0] == '/') {
          scanner.seek(scanner.position() + 1);
          if (scanner.text().substr(scanner.position(), 1) != "/") {
            if (!scanner.read_int(vt)) context.fail("face: malformed texture coordinate reference");
          }
          if (scanner.text().substr(scanner.position(), 1) == "/") {
            scanner.seek(scanner.position() + 1);
            if (!scanner.read_int(vn)) context.fail("face: malformed normal reference");
          }
        }
        face.push_back(resolve_index(v, document.mesh.positions.size(), context, "vertex"));
        document.corner_texcoords.push_back(
            vt ? resolve_index(vt, document.texcoord_count, context, "texture coordinate") : no_index);
        document.corner_normals.push_back(vn ? resolve_index(vn, document.normals.size(), context, "normal")
                                             : no_index);
      }
      if (face.size() < 3)
        context.fail("face with " + std::to_string(face.size()) + " vertices (a face needs at least 3)");
      if (repeats_a_vertex(face)) document.warnings.push_back(std::to_string(line) + ": face repeats a vertex (kept)");
      document.mesh.add_face(face);
      document.face_smoothing_groups.push_back(smoothing_group);
      face_lines.push_back(line);
    } else if (keyword == "s") {
      kind = ObjStatementKind::smoothing;
      const std::string_view value = scanner.token();
      std::int64_t group = 0;
      TextScanner number(value);
      if (value == "off") {
        smoothing_group = 0;
      } else if (number.read_int(group) && group >= 0 && group <= UINT32_MAX) {
        smoothing_group = static_cast<std::uint32_t>(group);
      } else {
        context.fail("s: expected a smoothing group number or 'off', got '" + std::string(value) + "'");
      }
    } else if (!keyword.empty() && std::find(known_other_keywords.begin(), known_other_keywords.end(), keyword) ==
                                       known_other_keywords.end()) {
      document.warnings.push_back(std::to_string(line) + ": unknown statement '" + std::string(keyword) + "' (kept)");
    }
    document.statements.push_back({kind, line, logical.raw_begin, logical.raw_end});
    line += logical.physical_lines;
    position = logical.next;
    if (progress && (document.statements.size() & 0xffff) == 0) progress(position, all.size());
  }

  if (progress) progress(all.size(), all.size());
  // Forward references are legal in practice, so ranges are checked once everything is defined.
  const auto& mesh = document.mesh;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
      const ParseContext context{path, face_lines[f]};
      if (mesh.face_indices[c] >= mesh.positions.size())
        context.fail("face: vertex index " + std::to_string(mesh.face_indices[c] + 1) + " out of range (" +
                     std::to_string(mesh.positions.size()) + " vertices)");
      if (document.corner_texcoords[c] != no_index && document.corner_texcoords[c] >= document.texcoord_count)
        context.fail("face: texture coordinate index " + std::to_string(document.corner_texcoords[c] + 1) +
                     " out of range (" + std::to_string(document.texcoord_count) + " defined)");
      if (document.corner_normals[c] != no_index && document.corner_normals[c] >= document.normals.size())
        context.fail("face: normal index " + std::to_string(document.corner_normals[c] + 1) + " out of range (" +
                     std::to_string(document.normals.size()) + " defined)");
    }
  }
  return document;
}

ObjDocument make_obj_document(const PolygonMesh& mesh, const ObjExtras& extras) {
  ObjDocument document;
  document.mesh = mesh;
  std::string text;
  std::uint32_t line = 1;
  const auto statement = [&](ObjStatementKind kind, const std::string& words) {
    const std::size_t begin = text.size();
    text += words;
    document.statements.push_back({kind, line++, begin, text.size()});
  };
  if (!extras.material_library.empty()) statement(ObjStatementKind::other, "mtllib " + extras.material_library);
  for (const Vec3d& p : mesh.positions) {
    const std::size_t begin = text.size();
    if (extras.float_positions)
      append_float_statement(text, "v ", p);
    else
      append_statement(text, "v ", p);
    document.statements.push_back({ObjStatementKind::vertex, line++, begin, text.size()});
  }
  std::map<std::array<float, 2>, Index> vt;  // each distinct value once
  for (const std::array<float, 2>& uv : extras.corner_texcoords) {
    const auto [it, added] = vt.try_emplace(uv, static_cast<Index>(vt.size()));
    document.corner_texcoords.push_back(it->second);
    if (!added) continue;
    const std::size_t begin = text.size();
    text += "vt ";
    append_number(text, uv[0]);
    text += ' ';
    append_number(text, uv[1]);
    document.statements.push_back({ObjStatementKind::texcoord, line++, begin, text.size()});
  }
  std::string object, material;
  auto group = extras.groups.begin();
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    for (; group != extras.groups.end() && group->first_face == f; ++group) {
      if (!group->object.empty() && group->object != object) statement(ObjStatementKind::other, "o " + group->object);
      if (!group->material.empty() && group->material != material)
        statement(ObjStatementKind::other, "usemtl " + group->material);
      object = group->object;
      material = group->material;
    }
    document.statements.push_back({ObjStatementKind::face, line++, text.size(), text.size()});
  }
  document.storage = FileContents::hold(std::move(text));
  document.text = document.storage->view();
  document.texcoord_count = vt.size();
  if (document.corner_texcoords.empty()) document.corner_texcoords.assign(mesh.corner_count(), no_index);
  document.corner_normals.assign(mesh.corner_count(), no_index);
  document.face_smoothing_groups.assign(mesh.face_count(), 0);
  return document;
}

namespace {

bool is_mtllib(std::string_view statement) {
  return statement.starts_with("mtllib") && statement.size() > 6 && (statement[6] == ' ' || statement[6] == '\t');
}

// "mtllib NAMES" with each name relative to `to` instead of `from`. The names are the whole rest of the line
// when that names a file (exporters write one name, which may hold spaces), else its blank-separated words.
std::string rebased_mtllib(std::string_view statement, const std::string& from, const std::string& to) {
  std::string rest(statement.substr(7));
  while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.erase(rest.begin());
  while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\t')) rest.pop_back();
  std::vector<std::string> names;
  std::error_code ec;
  if (std::filesystem::is_regular_file(std::filesystem::path(from) / rest, ec)) {
    names.push_back(rest);
  } else {
    std::istringstream words(rest);
    for (std::string word; words >> word;) names.push_back(word);
  }
  std::string line = "mtllib";
  for (const std::string& name : names) {
    line += ' ';
    line += detail::rebased_reference(name, from, to);
  }
  return line;
}

}  // namespace

namespace {

// One `f` line, corner by corner as v, v/vt, v//vn or v/vt/vn (1-based), made in a buffer of its own and
// appended once: appending piece by piece (a capacity check and a call per number) was half the writer's time.
void append_face(const PolygonMesh& mesh, std::span<const Index> corner_texcoords, const NormalsAttribute& normals,
                 bool writes_normals, std::size_t face, std::string& out) {
  constexpr std::size_t corner_chars = 3 * 11;  // three 1-based 32-bit indices with their separators
  char buffer[16 * corner_chars + 2];
  const Index first = mesh.face_offsets[face], last = mesh.face_offsets[face + 1];
  char* at = buffer;
  char* const end = buffer + sizeof buffer;
  *at++ = 'f';
  for (Index c = first; c < last; ++c) {
    if (end - at < static_cast<std::ptrdiff_t>(corner_chars + 1)) {  // a polygon of many corners: in pieces
      out.append(buffer, at);
      at = buffer;
    }
    const auto number = [&](Index value) { at = std::to_chars(at, end, std::uint64_t{value} + 1).ptr; };
    *at++ = ' ';
    number(mesh.face_indices[c]);
    const bool texcoord = corner_texcoords[c] != no_index;
    if (texcoord || writes_normals) *at++ = '/';
    if (texcoord) number(corner_texcoords[c]);
    if (!writes_normals) continue;
    *at++ = '/';
    number(normals.per_corner() ? normals.corner_values[c] : mesh.face_indices[c]);
  }
  *at++ = '\n';
  out.append(buffer, at);
}

}  // namespace

void write_obj(const ObjDocument& document, const NormalsAttribute& normals, std::string& out, const Drain& drain,
               const std::string& target_directory) {
  const auto& statements = document.statements;
  auto first_of = [&](ObjStatementKind kind) {
    return std::find_if(statements.begin(), statements.end(), [kind](const ObjStatement& s) { return s.kind == kind; });
  };
  auto insert_at = first_of(ObjStatementKind::normal);
  if (insert_at == statements.end()) insert_at = first_of(ObjStatementKind::face);

  if (!drain)
    out.reserve(out.size() + document.text.size() + normals.values.size() * 40 + document.mesh.corner_count() * 12);
  const PolygonMesh& mesh = document.mesh;
  const bool writes_normals = normals.per_corner() || !normals.values.empty();
  std::size_t face = 0;
  for (auto it = statements.begin(); it != statements.end(); ++it) {
    if (it == insert_at) {
      for (const Vec3d& n : normals.values) {
        append_statement(out, "vn ", n);
        out += '\n';
        maybe_drain(out, drain);
      }
    }
    switch (it->kind) {
      case ObjStatementKind::normal: break;  // replaced by the new normals
      case ObjStatementKind::face: {
        append_face(mesh, document.corner_texcoords, normals, writes_normals, face, out);
        ++face;
        break;
      }
      default: {
        const std::string_view text = document.text.substr(it->begin, it->end - it->begin);
        if (!target_directory.empty() && is_mtllib(text))
          out += rebased_mtllib(text, document.directory, target_directory);
        else
          out.append(text);
        out += '\n';
      }
    }
    maybe_drain(out, drain);
  }
}

}  // namespace normals::io
