#include "normals/io/obj.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "huge_pages.h"
#include "normals/io/io_error.h"
#include "normals/io/text_scanner.h"
#include "parallel.h"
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

// Reads `count` coordinates, finite unless `any_value`; more numbers may follow (w, or a vertex colour) but
// nothing else.
template <std::size_t count>
std::array<double, count> read_coordinates(TextScanner& scanner, const ParseContext& context, std::string_view keyword,
                                           std::size_t required, bool any_value = false) {
  std::array<double, count> values{};
  std::size_t i = 0;
  double value;
  while (scanner.read_double(value)) {
    if (!any_value && !std::isfinite(value)) context.fail(std::string(keyword) + ": coordinate is not finite");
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

// The kind of a statement by its keyword: by length and letters, as this runs once per line.
inline ObjStatementKind statement_kind(std::string_view keyword) {
  if (keyword.size() == 1) {
    if (keyword[0] == 'v') return ObjStatementKind::vertex;
    if (keyword[0] == 'f') return ObjStatementKind::face;
    if (keyword[0] == 's') return ObjStatementKind::smoothing;
  } else if (keyword.size() == 2 && keyword[0] == 'v') {
    if (keyword[1] == 'n') return ObjStatementKind::normal;
    if (keyword[1] == 't') return ObjStatementKind::texcoord;
  }
  return ObjStatementKind::other;
}

// Whether statements of this kind are kept as runs (ObjStatement): those a large file holds millions of.
bool kept_as_runs(ObjStatementKind kind) {
  return kind == ObjStatementKind::vertex || kind == ObjStatementKind::texcoord || kind == ObjStatementKind::normal ||
         kind == ObjStatementKind::face;
}

// Appends a statement of `count` logical lines at [begin, end) (the next after the last one), extending the last
// run where it is of the same kind.
void add_statement(std::vector<ObjStatement>& statements, ObjStatementKind kind, std::uint32_t line, std::size_t begin,
                   std::size_t end, std::uint32_t count = 1) {
  if (!statements.empty() && statements.back().kind == kind && kept_as_runs(kind) &&
      statements.back().count <= std::numeric_limits<std::uint32_t>::max() - count) {
    statements.back().end = end;
    statements.back().count += count;
    return;
  }
  statements.push_back({kind, line, count, begin, end});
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
void reserve_for(std::string_view text, ObjDocument& document) {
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
  using normals::detail::reserve_huge;
  reserve_huge(document.mesh.positions, estimate(vertices));
  reserve_huge(document.normals, estimate(normals));
  reserve_huge(document.mesh.face_offsets, estimate(faces) + 1);
  reserve_huge(document.mesh.face_indices, 3 * estimate(faces));
  reserve_huge(document.corner_texcoords, 3 * estimate(faces));
  reserve_huge(document.corner_normals, 3 * estimate(faces));
  reserve_huge(document.face_smoothing_groups, estimate(faces));
}

// A relative (negative) index in a part after the first: what it resolves against is known only once the
// parts before it are counted.
enum class Attribute : std::uint8_t { vertex, texcoord, normal };
struct RelativeIndex {
  std::size_t corner;   // in the part
  std::int64_t index;   // as written
  std::size_t defined;  // defined before it in the part
  std::uint32_t line;   // in the part
  Attribute attribute;
};

// One part of the text parsed on its own, into `out` (the document itself for the first part). Lines count from
// the part's first (1); relative indices, the smoothing group the first faces inherit and the check for repeated
// vertices in faces with relative indices wait for the parts before (`first` parts resolve everything at once).
struct ObjPart {
  std::size_t begin = 0, end = 0;  // [begin, end) of the text: whole logical lines
  bool first = true;
  ObjDocument* out = nullptr;
  std::vector<RelativeIndex> relative;
  std::vector<std::pair<std::uint32_t, std::string>> warnings;        // line in the part, what
  bool non_finite_normal = false;                                     // a vn with NaN or infinity seen (warned)
  std::vector<std::pair<std::size_t, std::uint32_t>> faces_to_check;  // face, line: relative indices, checked later
  std::uint32_t lines = 0;                                            // physical lines in the part
  std::size_t faces_before_smoothing = 0;                             // faces before the part's first `s`
  std::optional<std::uint32_t> last_group;                            // the group after the part's last `s`
  std::exception_ptr error;                                           // the part's first error (lines in the part)
};

const char* attribute_name(Attribute attribute) {
  return attribute == Attribute::vertex ? "vertex" : attribute == Attribute::texcoord ? "texture coordinate" : "normal";
}

// The index of one corner reference: resolved now where it can be, else recorded in part.relative and held as
// no_index until then.
Index corner_index(std::int64_t index, std::size_t defined, Attribute attribute, const ParseContext& context,
                   ObjPart& part, std::size_t corner) {
  if (index < 0 && !part.first) {
    part.relative.push_back({corner, index, defined, context.line, attribute});
    return no_index;
  }
  return resolve_index(index, defined, context, attribute_name(attribute));
}

void parse_face(TextScanner& scanner, const ParseContext& context, ObjPart& part, std::vector<Index>& face) {
  ObjDocument& document = *part.out;
  face.clear();
  const std::size_t relative_before = part.relative.size();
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
    const std::size_t corner = document.corner_normals.size();
    face.push_back(corner_index(v, document.mesh.positions.size(), Attribute::vertex, context, part, corner));
    if (vt || !document.corner_texcoords.empty()) {
      document.corner_texcoords.resize(corner, no_index);  // at the first reference: the corners before it
      document.corner_texcoords.push_back(
          vt ? corner_index(vt, document.texcoord_count, Attribute::texcoord, context, part, corner) : no_index);
    }
    document.corner_normals.push_back(
        vn ? corner_index(vn, document.normals.size(), Attribute::normal, context, part, corner) : no_index);
  }
  if (face.size() < 3) context.fail("face with " + std::to_string(face.size()) + " vertices (a face needs at least 3)");
  if (part.relative.size() != relative_before)
    part.faces_to_check.emplace_back(document.mesh.face_count(), context.line);
  else if (repeats_a_vertex(face))
    part.warnings.emplace_back(context.line, "face repeats a vertex (kept)");
  document.mesh.add_face(face);
  document.face_smoothing_groups.push_back(part.last_group.value_or(0));
  if (!part.last_group) ++part.faces_before_smoothing;
}

// Bytes of a mapped file mapped ahead in one call, and read before their pages are released.
constexpr std::size_t release_stride = std::size_t{4} << 20;

// Parses the part's statements into part.out, stopping at the first error (rethrown unless the part records it).
// The pages of `file` the part reads are mapped a stride ahead and released once read: the document's runs
// point into the text, but a large file read once need not be resident whole (the writer maps what it copies
// again).
void parse_part(std::string_view all, const FileContents& file, const std::string& path, ObjPart& part,
                const Progress* progress) {
  ObjDocument& document = *part.out;
  if (part.first) part.last_group = 0;  // the file starts with smoothing off
  const std::string_view text = all.substr(0, part.end);
  std::uint32_t line = 1;
  std::string joined;
  std::vector<Index> face;
  std::size_t statements = 0;
  std::size_t released = part.begin;
  // No '#' in [position, next_hash): searched a stride at a time (a search to the part's end would map all of
  // a file without comments).
  const auto hash_from = [&](std::size_t from) {
    const std::size_t limit = std::min(part.end, from + release_stride);
    const std::size_t hash = text.substr(0, limit).find('#', from);
    return hash == std::string_view::npos ? limit : hash;
  };
  std::size_t next_hash = hash_from(part.begin);
  file.map_ahead(text.substr(part.begin, std::min(release_stride, part.end - part.begin)));
  for (std::size_t position = part.begin; position < part.end;) {
    if (position - released >= release_stride) {
      file.release(text.substr(released, position - released));
      released = position;
      file.map_ahead(text.substr(position, std::min(release_stride, part.end - position)));
    }
    const LogicalLine logical = next_logical_line(text, position, joined);
    const ParseContext context{path, line};
    std::string_view content = logical.content;
    // The next '#' in the part, found again only once passed: one search per line was a tenth of reading.
    if (next_hash < position) next_hash = hash_from(position);
    if (next_hash < logical.next)
      if (const std::size_t hash = content.find('#'); hash != std::string_view::npos) content = content.substr(0, hash);
    TextScanner scanner(content);
    const std::string_view keyword = scanner.token();
    const ObjStatementKind kind = statement_kind(keyword);

    if (kind == ObjStatementKind::vertex) {
      const auto p = read_coordinates<3>(scanner, context, keyword, 3);
      document.mesh.positions.push_back({p[0], p[1], p[2]});
    } else if (kind == ObjStatementKind::normal) {
      // A non-finite normal (exporters write `vn nan nan nan` for degenerate faces) is one the file lacks, as
      // in a PLY: its corners get computed ones, and the first in each part is named.
      const auto n = read_coordinates<3>(scanner, context, keyword, 3, true);
      document.normals.push_back({n[0], n[1], n[2]});
      if (!is_finite(document.normals.back()) && !part.non_finite_normal) {
        part.non_finite_normal = true;
        part.warnings.emplace_back(context.line, "vn: not finite (taken as missing: computed where used)");
      }
    } else if (kind == ObjStatementKind::texcoord) {
      read_coordinates<3>(scanner, context, keyword, 1);
      ++document.texcoord_count;
    } else if (kind == ObjStatementKind::face) {
      parse_face(scanner, context, part, face);
    } else if (kind == ObjStatementKind::smoothing) {
      const std::string_view value = scanner.token();
      std::int64_t group = 0;
      TextScanner number(value);
      if (value == "off") {
        part.last_group = 0;
      } else if (number.read_int(group) && group >= 0 && group <= UINT32_MAX) {
        part.last_group = static_cast<std::uint32_t>(group);
      } else {
        context.fail("s: expected a smoothing group number or 'off', got '" + std::string(value) + "'");
      }
    } else if (!keyword.empty() && std::find(known_other_keywords.begin(), known_other_keywords.end(), keyword) ==
                                       known_other_keywords.end()) {
      part.warnings.emplace_back(line, "unknown statement '" + std::string(keyword) + "' (kept)");
    }
    add_statement(document.statements, kind, line, logical.raw_begin, logical.raw_end);
    line += logical.physical_lines;
    position = logical.next;
    // A part after the first reports nothing; the first its share scaled to the whole text.
    if (progress && *progress && (++statements & 0xffff) == 0)
      (*progress)(
          static_cast<std::size_t>(static_cast<double>(position - part.begin) /
                                   static_cast<double>(part.end - part.begin) * static_cast<double>(all.size())),
          all.size());
  }
  part.lines = line - 1;
  file.release(text.substr(released, part.end - released));
}

enum class LineKind : std::uint8_t { vertex_data, face, other };

// The kind of the physical line that holds `position`, by its keyword (a guess for a continued line's tail,
// which only choosing a cut asks for).
LineKind line_kind(std::string_view all, std::size_t position) {
  const std::size_t newline = position == 0 ? std::string_view::npos : all.rfind('\n', position - 1);
  const std::string_view start = all.substr(newline == std::string_view::npos ? 0 : newline + 1, 16);
  TextScanner scanner(start.substr(0, start.find('\n')));
  switch (statement_kind(scanner.token())) {
    case ObjStatementKind::vertex:
    case ObjStatementKind::normal:
    case ObjStatementKind::texcoord: return LineKind::vertex_data;
    case ObjStatementKind::face: return LineKind::face;
    case ObjStatementKind::smoothing:
    case ObjStatementKind::other: break;
  }
  return LineKind::other;
}

// For two parts: the start of the line where the text turns from vertex data (v, vt, vn) to faces, where it does
// in the middle third, found by bisection on the kinds of single lines; npos otherwise. Exporters write all
// their vertex data before their faces, and cut there the first part holds no faces and the second no vertex
// data, so that joining them moves arrays instead of copying them (append below): the copy and the second
// part's arrays beside the document were the OBJ reader's peak.
std::size_t vertex_data_to_faces(std::string_view all) {
  std::size_t low = all.size() / 3, high = 2 * all.size() / 3;
  if (line_kind(all, low) != LineKind::vertex_data || line_kind(all, high) != LineKind::face)
    return std::string_view::npos;
  while (high - low > 4096) {
    std::size_t probe = low + (high - low) / 2;
    LineKind kind = line_kind(all, probe);
    // A comment, a group or a material says nothing of the layout: the next lines, up to 16, before high.
    for (int k = 0; kind == LineKind::other && k < 16; ++k) {
      const std::size_t newline = all.find('\n', probe);
      if (newline == std::string_view::npos || newline + 1 >= high) break;
      probe = newline + 1;
      kind = line_kind(all, probe);
    }
    if (kind == LineKind::other) return std::string_view::npos;  // no plain layout to rely on
    (kind == LineKind::vertex_data ? low : high) = probe;
  }
  // The first face line from low's line on: at the latest high's own.
  const std::size_t newline = all.rfind('\n', low);
  for (std::size_t at = newline == std::string_view::npos ? 0 : newline + 1; at <= high;) {
    if (line_kind(all, at) == LineKind::face) return at;
    const std::size_t next = all.find('\n', at);
    if (next == std::string_view::npos) break;
    at = next + 1;
  }
  return std::string_view::npos;
}

// Where to cut the text into `count` parts of about equal size: after a newline that ends a logical line (the
// line before does not continue with a backslash); for two parts where vertex data turns to faces, if it does
// near the middle. Fewer parts where the text is small or has few lines.
std::vector<std::size_t> part_boundaries(std::string_view all, int count) {
  std::vector<std::size_t> cuts{0};
  const std::size_t turn = count == 2 ? vertex_data_to_faces(all) : std::string_view::npos;
  for (int k = 1; k < count; ++k) {
    // At the turn: the newline just before it is where the search for a cut starts.
    std::size_t at = turn != std::string_view::npos ? turn - 1 : std::max(cuts.back(), all.size() / count * k);
    while (true) {
      const std::size_t newline = all.find('\n', at);
      if (newline == std::string_view::npos || newline + 1 >= all.size()) {
        at = all.size();
        break;
      }
      std::size_t trimmed = newline;
      while (trimmed > 0 && (all[trimmed - 1] == ' ' || all[trimmed - 1] == '\t' || all[trimmed - 1] == '\r'))
        --trimmed;
      if (trimmed == 0 || all[trimmed - 1] != '\\') {
        at = newline + 1;
        break;
      }
      at = newline + 1;  // a continued line: the cut moves past its continuation
    }
    if (at >= all.size()) break;
    cuts.push_back(at);
  }
  cuts.push_back(all.size());
  return cuts;
}

// Moves from's values to the end of `to` and frees from's memory at once, so that a part's arrays are not all
// held beside their copies until the whole part is appended; where `to` is empty (the parts before held none
// of these), takes from's array itself.
template <class V>
void append(std::vector<V>& to, std::vector<V>& from) {
  if (to.empty())
    to.swap(from);
  else
    to.insert(to.end(), from.begin(), from.end());
  std::vector<V>().swap(from);
}

// Appends a later part (parsed into its own document) to the document, which holds every part before it:
// lines, face offsets and relative indices shifted by what those define, the first faces' smoothing group
// inherited. Throws the part's error, or one of its relative indices', whichever comes first in the file.
void append_part(ObjDocument& document, std::vector<std::pair<std::uint32_t, std::string>>& warnings,
                 std::uint32_t lines_before, std::uint32_t& group, const ObjPart& part, const std::string& path,
                 int threads) {
  ObjDocument& from = *part.out;
  const std::size_t corners_before = document.mesh.corner_count(), faces_before = document.mesh.face_count();
  const std::size_t vertices_before = document.mesh.positions.size(), normals_before = document.normals.size();
  const std::size_t texcoords_before = document.texcoord_count;
  // The first error in the file: a relative index that points before the file (every one recorded was read
  // before the part's own error, if any), else the part's error, its line counted from the file's start.
  std::vector<std::pair<std::size_t, Index>> resolved;  // corner, index
  resolved.reserve(part.relative.size());
  for (const RelativeIndex& r : part.relative) {
    const std::size_t base = r.attribute == Attribute::vertex     ? vertices_before
                             : r.attribute == Attribute::texcoord ? texcoords_before
                                                                  : normals_before;
    const ParseContext context{path, lines_before + r.line};
    resolved.emplace_back(r.corner, resolve_index(r.index, base + r.defined, context, attribute_name(r.attribute)));
  }
  if (part.error) try {
      std::rethrow_exception(part.error);
    } catch (const IoError& e) {
      throw IoError(path, lines_before + e.line(), -1, e.description());
    }  // anything else (memory) leaves as it is

  if (corners_before + from.mesh.corner_count() > std::numeric_limits<Index>::max())
    throw std::length_error("PolygonMesh::add_face: more than 2^32-1 corners");  // what one pass would throw
  // The copies in two groups of about equal bytes, on two workers where there are: per vertex and per face,
  // and per corner.
  const auto statements_vertices_and_faces = [&] {
    for (const ObjStatement& s : from.statements)
      add_statement(document.statements, s.kind, lines_before + s.line, s.begin, s.end, s.count);
    append(document.mesh.positions, from.mesh.positions);
    append(document.normals, from.normals);
    if (faces_before == 0 && !from.mesh.face_offsets.empty())  // both start at corner 0
      document.mesh.face_offsets.swap(from.mesh.face_offsets);
    else
      for (std::size_t f = 1; f < from.mesh.face_offsets.size(); ++f)
        document.mesh.face_offsets.push_back(static_cast<Index>(corners_before + from.mesh.face_offsets[f]));
    std::vector<Index>().swap(from.mesh.face_offsets);
    append(document.face_smoothing_groups, from.face_smoothing_groups);
    std::fill_n(document.face_smoothing_groups.begin() + faces_before, part.faces_before_smoothing, group);
  };
  const auto corners = [&] {
    append(document.mesh.face_indices, from.mesh.face_indices);
    if (!document.corner_texcoords.empty() || !from.corner_texcoords.empty()) {
      document.corner_texcoords.resize(corners_before, no_index);
      from.corner_texcoords.resize(from.corner_normals.size(), no_index);
      append(document.corner_texcoords, from.corner_texcoords);
    }
    append(document.corner_normals, from.corner_normals);
    for (std::size_t k = 0; k < part.relative.size(); ++k) {
      const std::size_t corner = corners_before + resolved[k].first;
      const Index index = resolved[k].second;
      switch (part.relative[k].attribute) {
        case Attribute::vertex: document.mesh.face_indices[corner] = index; break;
        case Attribute::texcoord: document.corner_texcoords[corner] = index; break;
        case Attribute::normal: document.corner_normals[corner] = index; break;
      }
    }
  };
  normals::detail::parallel_for(2, threads, 1, [&](int, std::size_t begin, std::size_t end) {
    for (std::size_t task = begin; task < end; ++task) task == 0 ? statements_vertices_and_faces() : corners();
  });
  document.texcoord_count += from.texcoord_count;
  if (part.last_group) group = *part.last_group;
  for (const auto& [line, what] : part.warnings) warnings.emplace_back(lines_before + line, what);
  for (const auto& [f, line] : part.faces_to_check) {
    const Index first = document.mesh.face_offsets[faces_before + f];
    const Index last = document.mesh.face_offsets[faces_before + f + 1];
    if (repeats_a_vertex(std::span(document.mesh.face_indices).subspan(first, last - first)))
      warnings.emplace_back(lines_before + line, "face repeats a vertex (kept)");
  }
}

// The first physical line of statement k (from 0) of a run.
std::uint32_t line_in_run(const ObjDocument& document, const ObjStatement& run, std::uint32_t k) {
  std::uint32_t line = run.line, seen = 0;
  for_each_statement(document, run, [&](const ObjLine& statement) {
    if (seen++ == k) line = statement.line;
  });
  return line;
}

// What is wrong with a corner's references once everything is defined, if anything (no string is made for a
// corner in range: this runs for every corner).
std::optional<std::string> corner_range_error(const ObjDocument& document, Index c) {
  const PolygonMesh& mesh = document.mesh;
  if (mesh.face_indices[c] >= mesh.positions.size())
    return "face: vertex index " + std::to_string(mesh.face_indices[c] + 1) + " out of range (" +
           std::to_string(mesh.positions.size()) + " vertices)";
  if (!document.corner_texcoords.empty() && document.corner_texcoords[c] != no_index &&
      document.corner_texcoords[c] >= document.texcoord_count)
    return "face: texture coordinate index " + std::to_string(document.corner_texcoords[c] + 1) + " out of range (" +
           std::to_string(document.texcoord_count) + " defined)";
  if (document.corner_normals[c] != no_index && document.corner_normals[c] >= document.normals.size())
    return "face: normal index " + std::to_string(document.corner_normals[c] + 1) + " out of range (" +
           std::to_string(document.normals.size()) + " defined)";
  return std::nullopt;
}

// Forward references are legal in practice, so ranges are checked once everything is defined, face by face
// along the face runs; the line of an offending face is found by walking its run.
void check_ranges(const ObjDocument& document, const std::string& path) {
  const PolygonMesh& mesh = document.mesh;
  std::size_t f = 0;
  for (const ObjStatement& run : document.statements) {
    if (run.kind != ObjStatementKind::face) continue;
    for (std::uint32_t k = 0; k < run.count; ++k, ++f)
      for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c)
        if (const std::optional<std::string> error = corner_range_error(document, c))
          ParseContext{path, line_in_run(document, run, k)}.fail(*error);
  }
}

// Bytes of text per part below which another thread costs more than it saves.
constexpr std::size_t bytes_per_part = std::size_t{4} << 20;

// What a document need not hold, freed once read: corner references to vn that only repeat the corner's vertex
// (a normal per vertex, written f v//v: 15.7M corners, 60 MiB, of a 2.6M-vertex OBJ), and the smoothing groups
// of a file with no `s` statement (all 0, unread).
void drop_implied(ObjDocument& document) {
  const std::vector<Index>& vertices = document.mesh.face_indices;
  if (document.normals.size() == document.mesh.vertex_count() && document.corner_normals.size() == vertices.size() &&
      std::equal(vertices.begin(), vertices.end(), document.corner_normals.begin())) {
    std::vector<Index>().swap(document.corner_normals);
    document.normals_by_vertex = true;
  }
  const bool grouped = std::any_of(document.statements.begin(), document.statements.end(),
                                   [](const ObjStatement& s) { return s.kind == ObjStatementKind::smoothing; });
  if (!grouped) std::vector<std::uint32_t>().swap(document.face_smoothing_groups);
}

}  // namespace

ObjDocument read_obj(std::string text, const std::string& path, const Progress& progress, int threads) {
  return read_obj(FileContents::hold(std::move(text)), path, progress, threads);
}

ObjDocument read_obj(std::shared_ptr<const FileContents> contents, const std::string& path, const Progress& progress,
                     int threads) {
  ObjDocument document;
  document.storage = std::move(contents);
  const std::filesystem::path folder = std::filesystem::path(path == "-" ? "" : path).parent_path();
  document.directory = (folder.empty() ? std::filesystem::path(".") : folder).string();
  document.text = document.storage->view();
  const std::string_view all = document.text;

  const std::vector<std::size_t> cuts =
      part_boundaries(all, normals::detail::resolve_thread_count(threads, all.size(), bytes_per_part));
  std::vector<ObjPart> parts(cuts.size() - 1);
  std::vector<ObjDocument> later(parts.size() - 1);  // what the parts after the first are parsed into
  for (std::size_t k = 0; k < parts.size(); ++k) {
    parts[k].begin = cuts[k];
    parts[k].end = cuts[k + 1];
    parts[k].first = k == 0;
    parts[k].out = k == 0 ? &document : &later[k - 1];
  }
  reserve_for(all, document);
  for (std::size_t k = 1; k < parts.size(); ++k) reserve_for(all.substr(cuts[k], cuts[k + 1] - cuts[k]), later[k - 1]);
  if (parts.size() == 1) {
    parse_part(all, *document.storage, path, parts[0], &progress);
  } else {
    normals::detail::parallel_for(
        parts.size(), static_cast<int>(parts.size()), 1, [&](int, std::size_t begin, std::size_t end) {
          for (std::size_t k = begin; k < end; ++k) try {
              parse_part(all, *document.storage, path, parts[k], k == 0 ? &progress : nullptr);
            } catch (...) {
              parts[k].error = std::current_exception();
            }
        });
    if (parts[0].error) std::rethrow_exception(parts[0].error);
  }
  std::vector<std::pair<std::uint32_t, std::string>> warnings = std::move(parts[0].warnings);
  std::uint32_t lines = parts[0].lines;
  std::uint32_t group = *parts[0].last_group;
  for (std::size_t k = 1; k < parts.size(); ++k) {
    append_part(document, warnings, lines, group, parts[k], path, static_cast<int>(parts.size()));
    lines += parts[k].lines;
    later[k - 1] = {};  // its memory, before the next part's copy
  }
  std::stable_sort(warnings.begin(), warnings.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [line, what] : warnings) document.warnings.push_back(std::to_string(line) + ": " + what);
  if (progress) progress(all.size(), all.size());

  check_ranges(document, path);
  drop_implied(document);
  return document;
}

namespace {

// Appends a blank and the 1-based OBJ index of 0-based `v`.
void append_index(std::string& out, Index v) {
  out += ' ';
  append_number(out, std::int64_t{v} + 1);
}

}  // namespace

ObjDocument make_obj_document(const PolygonMesh& mesh, const ObjExtras& extras) {
  ObjDocument document;
  document.mesh = mesh;
  std::string text;
  std::uint32_t line = 1;
  const auto statement = [&](ObjStatementKind kind, const std::string& words) {
    const std::size_t begin = text.size();
    text += words;
    add_statement(document.statements, kind, line++, begin, text.size());
    text += '\n';
  };
  if (!extras.material_library.empty()) statement(ObjStatementKind::other, "mtllib " + extras.material_library);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const std::size_t begin = text.size();
    if (extras.float_positions)
      append_float_statement(text, "v ", mesh.positions[v]);
    else
      append_statement(text, "v ", mesh.positions[v]);
    if (!extras.vertex_colours.empty())
      for (const float c : extras.vertex_colours[v]) {
        text += ' ';
        append_number(text, c);
      }
    add_statement(document.statements, ObjStatementKind::vertex, line++, begin, text.size());
    text += '\n';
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
    add_statement(document.statements, ObjStatementKind::texcoord, line++, begin, text.size());
    text += '\n';
  }
  std::string object, material;
  const ObjExtras::Group* open = nullptr;  // the group whose faces are being written: its loose elements follow
  const auto close = [&] {
    if (!open) return;
    // A line a segment: Blender 3.4 reads only the first segment of a longer one.
    for (std::size_t k = 0; k + 1 < open->segments.size(); k += 2) {
      std::string l = "l";
      append_index(l, open->segments[k]);
      append_index(l, open->segments[k + 1]);
      statement(ObjStatementKind::other, l);
    }
    for (const Index v : open->points) {
      std::string p = "p";
      append_index(p, v);
      statement(ObjStatementKind::other, p);
    }
  };
  const auto open_group = [&](const ObjExtras::Group& group) {
    close();
    if (!group.object.empty() && group.object != object) statement(ObjStatementKind::other, "o " + group.object);
    if (!group.material.empty() && group.material != material)
      statement(ObjStatementKind::other, "usemtl " + group.material);
    object = group.object;
    material = group.material;
    open = &group;
  };
  auto group = extras.groups.begin();
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    for (; group != extras.groups.end() && group->first_face == f; ++group) open_group(*group);
    add_statement(document.statements, ObjStatementKind::face, line++, text.size(), text.size());
    text += '\n';
  }
  for (; group != extras.groups.end(); ++group)
    if (!group->segments.empty() || !group->points.empty()) open_group(*group);
  close();
  document.storage = FileContents::hold(std::move(text));
  document.text = document.storage->view();
  document.texcoord_count = vt.size();
  document.corner_normals.assign(mesh.corner_count(), no_index);
  return document;  // no `s` statement: no smoothing groups
}

bool is_statement(std::string_view statement, std::string_view keyword) {
  return statement.size() > keyword.size() && statement.starts_with(keyword) &&
         (statement[keyword.size()] == ' ' || statement[keyword.size()] == '\t');
}

bool is_mtllib(std::string_view statement) {
  return is_statement(statement, "mtllib");
}

std::vector<Index> element_vertices(std::string_view content, std::size_t defined_before, std::size_t vertex_count) {
  TextScanner scan(content);
  const std::string_view keyword = scan.token();
  if (keyword != "l" && keyword != "p") return {};
  std::vector<Index> vertices;
  for (std::string_view token = scan.token(); !token.empty(); token = scan.token()) {
    const std::string_view v = token.substr(0, token.find('/'));
    std::int64_t index = 0;
    const auto [end, error] = std::from_chars(v.data(), v.data() + v.size(), index);
    if (error != std::errc() || end != v.data() + v.size() || index == 0) return {};
    const std::int64_t resolved = index > 0 ? index - 1 : static_cast<std::int64_t>(defined_before) + index;
    if (resolved < 0 || resolved >= static_cast<std::int64_t>(vertex_count)) return {};
    vertices.push_back(static_cast<Index>(resolved));
  }
  return vertices;
}

std::vector<std::string> mtllib_names(std::string_view statement, const std::string& folder) {
  std::string rest(statement.substr(7));
  while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.erase(rest.begin());
  while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\t')) rest.pop_back();
  std::error_code ec;
  if (std::filesystem::is_regular_file(std::filesystem::path(folder) / rest, ec)) return {rest};
  std::vector<std::string> names;
  std::istringstream words(rest);
  for (std::string word; words >> word;) names.push_back(word);
  return names;
}

namespace {

// "mtllib NAMES" with each name relative to `to` instead of `from`.
std::string rebased_mtllib(std::string_view statement, const std::string& from, const std::string& to) {
  std::string line = "mtllib";
  for (const std::string& name : mtllib_names(statement, from)) {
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
    const bool texcoord = !corner_texcoords.empty() && corner_texcoords[c] != no_index;
    if (texcoord || writes_normals) *at++ = '/';
    if (texcoord) number(corner_texcoords[c]);
    if (!writes_normals) continue;
    *at++ = '/';
    number(normals.per_corner() ? normals.corner_values[c] : mesh.face_indices[c]);
  }
  *at++ = '\n';
  out.append(buffer, at);
}

// The pieces of the mapped text that the writer reads at once: mapped again in one call (the reader released
// them), and released once read, so that a large run is never resident whole.
constexpr std::size_t text_piece = std::size_t{1} << 20;

// Whether `text` (of the document's) holds a carriage return, read piece by piece: a search of a whole run at
// once maps all of it (measured: 90 MB more resident while writing a 2.6M-vertex OBJ).
bool has_carriage_return(const ObjDocument& document, std::string_view text) {
  for (std::size_t at = 0; at < text.size(); at += text_piece) {
    const std::string_view bytes = text.substr(at, std::min(text_piece, text.size() - at));
    if (document.storage) document.storage->map_ahead(bytes);
    const bool found = bytes.find('\r') != std::string_view::npos;
    if (document.storage) document.storage->release(bytes);
    if (found) return true;
  }
  return false;
}

// A run of statements kept verbatim, each followed by '\n'. Where the run has no carriage return, its text is
// exactly that already (a run is consecutive logical lines, each raw text ending where its '\n' starts), so it is
// copied piece by piece; otherwise statement by statement, as its line ends are normalized.
void append_run(const ObjDocument& document, const ObjStatement& run, std::string& out, const Drain& drain) {
  const std::string_view text = document.text.substr(run.begin, run.end - run.begin);
  if (has_carriage_return(document, text)) {
    for_each_statement(document, run, [&](const ObjLine& line) {
      out.append(line.raw);
      out += '\n';
      maybe_drain(out, drain);
    });
    return;
  }
  for (std::size_t at = 0; at < text.size(); at += text_piece) {
    const std::string_view bytes = text.substr(at, std::min(text_piece, text.size() - at));
    if (document.storage) document.storage->map_ahead(bytes);
    out.append(bytes);
    if (document.storage) document.storage->release(bytes);
    maybe_drain(out, drain);
  }
  out += '\n';
}

}  // namespace

void for_each_statement(const ObjDocument& document, const ObjStatement& run,
                        const std::function<void(const ObjLine&)>& visit) {
  std::string joined;
  std::uint32_t line = run.line;
  std::size_t position = run.begin;
  for (std::uint32_t k = 0; k < run.count; ++k) {
    const LogicalLine logical = next_logical_line(document.text, position, joined);
    visit({document.text.substr(logical.raw_begin, logical.raw_end - logical.raw_begin), logical.content, line});
    line += logical.physical_lines;
    position = logical.next;
  }
}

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
        for (std::uint32_t k = 0; k < it->count; ++k, ++face) {
          append_face(mesh, document.corner_texcoords, normals, writes_normals, face, out);
          maybe_drain(out, drain);
        }
        break;
      }
      case ObjStatementKind::vertex:
      case ObjStatementKind::texcoord: append_run(document, *it, out, drain); break;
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
