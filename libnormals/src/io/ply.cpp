#include "normals/io/ply.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <unordered_set>
#include <utility>

#include "huge_pages.h"
#include "normals/io/io_error.h"
#include "normals/io/normals_attribute.h"
#include "normals/io/text_scanner.h"
#include "parallel.h"

namespace normals::io {
namespace {

// What is wrong with a face's vertex index: as the file gives it (1.5 is not "1"), never cast when not whole.
std::string bad_vertex_index(std::size_t face, double index, std::size_t vertices) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", index);
  const std::string head = "face " + std::to_string(face) + ": vertex index " + text;
  if (index != std::floor(index)) return head + " is not a whole number";
  return head + " out of range (" + std::to_string(vertices) + " vertices)";
}

struct TypeInfo {
  PlyType type;
  std::string_view names[2];
  std::size_t size;
  double min, max;  // representable range; floats: their finite range
  bool integer;
};

constexpr std::array<TypeInfo, 8> type_table{{
    {PlyType::int8, {"char", "int8"}, 1, -128.0, 127.0, true},
    {PlyType::uint8, {"uchar", "uint8"}, 1, 0.0, 255.0, true},
    {PlyType::int16, {"short", "int16"}, 2, -32768.0, 32767.0, true},
    {PlyType::uint16, {"ushort", "uint16"}, 2, 0.0, 65535.0, true},
    {PlyType::int32, {"int", "int32"}, 4, -2147483648.0, 2147483647.0, true},
    {PlyType::uint32, {"uint", "uint32"}, 4, 0.0, 4294967295.0, true},
    {PlyType::float32,
     {"float", "float32"},
     4,
     -std::numeric_limits<float>::max(),
     std::numeric_limits<float>::max(),
     false},
    {PlyType::float64,
     {"double", "float64"},
     8,
     -std::numeric_limits<double>::max(),
     std::numeric_limits<double>::max(),
     false},
}};

const TypeInfo& info(PlyType type) {
  return type_table[static_cast<std::size_t>(type)];
}

std::optional<PlyType> parse_type(std::string_view name) {
  for (const TypeInfo& t : type_table)
    if (t.names[0] == name || t.names[1] == name) return t.type;
  return std::nullopt;
}

bool host_is_little_endian() {
  return std::endian::native == std::endian::little;
}

// visit(T{}) with T the C++ type that stores `type`: the one switch over the types, for loops that convert a
// whole column with the type known outside them.
template <class Visit>
decltype(auto) with_type(PlyType type, Visit&& visit) {
  switch (type) {
    case PlyType::int8: return visit(std::int8_t{});
    case PlyType::uint8: return visit(std::uint8_t{});
    case PlyType::int16: return visit(std::int16_t{});
    case PlyType::uint16: return visit(std::uint16_t{});
    case PlyType::int32: return visit(std::int32_t{});
    case PlyType::uint32: return visit(std::uint32_t{});
    case PlyType::float32: return visit(float{});
    case PlyType::float64: break;
  }
  return visit(double{});
}

template <class T>
T load(const char* data, bool swap) {
  T value;
  std::memcpy(&value, data, sizeof value);
  if (swap) {
    char bytes[sizeof value];
    std::memcpy(bytes, &value, sizeof value);
    std::reverse(bytes, bytes + sizeof value);
    std::memcpy(&value, bytes, sizeof value);
  }
  return value;
}

double load_value(PlyType type, const char* data, bool swap) {
  return with_type(type, [&](auto t) { return static_cast<double>(load<decltype(t)>(data, swap)); });
}

template <class T>
char* store(char* at, T value, bool swap) {
  std::memcpy(at, &value, sizeof value);
  if (swap) std::reverse(at, at + sizeof value);
  return at + sizeof value;
}

// Stores `value` as `type` at `at` (room for it already made); returns the byte after it.
char* store_value(char* at, PlyType type, double value, bool swap) {
  return with_type(type, [&](auto t) { return store(at, static_cast<decltype(t)>(value), swap); });
}

void append_text_value(std::string& out, PlyType type, double value) {
  if (info(type).integer)
    append_number(out, static_cast<std::int64_t>(value));
  else if (type == PlyType::float32)
    append_number(out, static_cast<float>(value));
  else
    append_number(out, value);
}

// Names a value in error messages; the text is built only when an error is reported.
struct ValueName {
  const std::string& element;
  std::size_t record;
  const std::string& property;
  const char* suffix = "";
  std::string text() const { return element + " " + std::to_string(record) + " property '" + property + "'" + suffix; }
};

// Where a record starts, for error messages: a line of ascii data or a byte offset of binary data.
struct Location {
  std::size_t line = 0;
  std::int64_t byte = -1;
};

class DataReader {
 public:
  DataReader(std::string_view bytes, std::size_t begin, std::size_t first_line, PlyEncoding encoding,
             const std::string& path)
      : bytes_(bytes),
        position_(begin),
        line_(first_line),
        encoding_(encoding),
        path_(path),
        swap_((encoding == PlyEncoding::binary_little_endian) != host_is_little_endian()) {}

  bool ascii() const { return encoding_ == PlyEncoding::ascii; }
  std::size_t remaining() const { return bytes_.size() - position_; }

  Location location() {
    if (ascii()) {
      skip_whitespace();
      return {line_, -1};
    }
    return {0, static_cast<std::int64_t>(position_)};
  }

  [[noreturn]] void fail(const Location& where, const std::string& what) const {
    throw IoError(path_, where.line, where.byte, what);
  }

  double read(PlyType type, const ValueName& name) {
    const TypeInfo& t = info(type);
    if (!ascii()) {
      if (remaining() < t.size) fail(location(), "truncated binary data while reading " + name.text());
      const double value = load_value(type, bytes_.data() + position_, swap_);
      position_ += t.size;
      return value;
    }
    const Location where = location();
    if (position_ >= bytes_.size()) fail(where, "unexpected end of file while reading " + name.text());
    TextScanner scanner(std::string_view(bytes_).substr(position_));
    double value;
    if (t.integer) {
      std::int64_t integer;
      if (!scanner.read_int(integer))
        fail(where, "expected an integer (" + std::string(t.names[0]) + ") for " + name.text() + ", got '" +
                        std::string(scanner.token()) + "'");
      if (static_cast<double>(integer) < t.min || static_cast<double>(integer) > t.max)
        fail(where, name.text() + ": " + std::to_string(integer) + " out of range of " + std::string(t.names[0]));
      value = static_cast<double>(integer);
    } else {
      if (!scanner.read_double(value))
        fail(where, "expected a number for " + name.text() + ", got '" + std::string(scanner.token()) + "'");
      // A float property holds what a float holds, whichever the encoding.
      if (type == PlyType::float32) value = static_cast<float>(value);
    }
    position_ += scanner.position();
    return value;
  }

  std::size_t position() const { return position_; }

  // Binary data only: the bytes from the current position on, and a step past n of them (the caller has
  // checked that they are there).
  const char* here() const { return bytes_.data() + position_; }
  void skip(std::size_t n) { position_ += n; }
  bool swaps() const { return swap_; }

 private:
  void skip_whitespace() {
    while (position_ < bytes_.size()) {
      const char c = bytes_[position_];
      if (c == '\n')
        ++line_;
      else if (c != ' ' && c != '\t' && c != '\r')
        break;
      ++position_;
    }
  }

  std::string_view bytes_;
  std::size_t position_;
  std::size_t line_;
  PlyEncoding encoding_;
  const std::string& path_;
  bool swap_;
};

std::string_view encoding_name(PlyEncoding encoding) {
  switch (encoding) {
    case PlyEncoding::ascii: return "ascii";
    case PlyEncoding::binary_little_endian: return "binary_little_endian";
    case PlyEncoding::binary_big_endian: return "binary_big_endian";
  }
  return "";
}

struct Header {
  PlyDocument document;
  std::size_t data_begin = 0;
  std::size_t data_line = 0;
};

Header parse_header(std::string_view bytes, const std::string& path) {
  Header header;
  PlyDocument& document = header.document;
  std::size_t position = 0;
  std::size_t line = 0;
  bool have_format = false;
  std::unordered_set<std::string> element_property_names;
  auto next_line = [&]() -> std::string_view {
    if (position >= bytes.size()) throw IoError(path, line, -1, "header ends without end_header");
    const std::size_t newline = bytes.find('\n', position);
    const std::size_t end = newline == std::string::npos ? bytes.size() : newline;
    std::string_view text = std::string_view(bytes).substr(position, end - position);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    position = newline == std::string::npos ? bytes.size() : newline + 1;
    ++line;
    return text;
  };
  if (next_line() != "ply") throw IoError(path, 1, -1, "not a PLY file (first line is not 'ply')");
  while (true) {
    const std::string_view text = next_line();
    TextScanner scanner(text);
    const std::string_view keyword = scanner.token();
    auto fail = [&](const std::string& what) -> void { throw IoError(path, line, -1, what); };
    if (keyword == "format") {
      const std::string_view name = scanner.token();
      if (name == "ascii")
        document.encoding = PlyEncoding::ascii;
      else if (name == "binary_little_endian")
        document.encoding = PlyEncoding::binary_little_endian;
      else if (name == "binary_big_endian")
        document.encoding = PlyEncoding::binary_big_endian;
      else
        fail("unknown PLY format '" + std::string(name) + "'");
      if (scanner.token() != "1.0") fail("unsupported PLY version (expected 1.0)");
      have_format = true;
    } else if (keyword == "comment" || keyword == "obj_info") {
      document.header_lines.push_back({std::string(text), document.elements.size()});
    } else if (keyword == "element") {
      PlyElement element;
      element.name = std::string(scanner.token());
      std::int64_t count = 0;
      if (element.name.empty() || !scanner.read_int(count) || count < 0 || !scanner.at_line_end())
        fail("malformed element line (expected 'element NAME COUNT')");
      element.count = static_cast<std::size_t>(count);
      document.elements.push_back(std::move(element));
      element_property_names.clear();
    } else if (keyword == "property") {
      if (document.elements.empty()) fail("property before any element");
      PlyProperty property;
      std::string_view type_name = scanner.token();
      if (type_name == "list") {
        property.is_list = true;
        const std::string_view count_name = scanner.token();
        const auto count_type = parse_type(count_name);
        if (!count_type) fail("unknown PLY type '" + std::string(count_name) + "'");
        if (!info(*count_type).integer) fail("list count type must be an integer type, not " + std::string(count_name));
        property.count_type = *count_type;
        type_name = scanner.token();
      }
      const auto type = parse_type(type_name);
      if (!type) fail("unknown PLY type '" + std::string(type_name) + "'");
      property.type = *type;
      property.name = std::string(scanner.token());
      if (property.name.empty() || !scanner.at_line_end()) fail("malformed property line");
      // A set of the element's names so far: a header of k properties costs O(k), not O(k^2).
      if (!element_property_names.insert(property.name).second) fail("property '" + property.name + "' declared twice");
      document.elements.back().properties.push_back(std::move(property));
    } else if (keyword == "end_header") {
      if (!have_format) fail("no format line before end_header");
      break;
    } else if (!keyword.empty()) {
      fail("unknown header keyword '" + std::string(keyword) + "'");
    }
  }
  header.data_begin = position;
  header.data_line = line + 1;
  return header;
}

// Record r's value of scalar property p, where its column says.
inline void store_scalar(PlyProperty& p, std::size_t r, double value, PlyDocument& document) {
  switch (p.column) {
    case PlyColumn::own: p.values.push_back(value); break;
    case PlyColumn::x: document.mesh.positions[r].x = value; break;
    case PlyColumn::y: document.mesh.positions[r].y = value; break;
    case PlyColumn::z: document.mesh.positions[r].z = value; break;
    case PlyColumn::nx: document.normals[r].x = value; break;
    case PlyColumn::ny: document.normals[r].y = value; break;
    case PlyColumn::nz: document.normals[r].z = value; break;
    case PlyColumn::vertex_indices: break;
  }
}

template <class T, class Put>
void load_column(const char* data, std::size_t stride, std::size_t count, bool swap, Put put) {
  for (std::size_t r = 0; r < count; ++r) put(r, static_cast<double>(load<T>(data + r * stride, swap)));
}

// One property's values of `count` records `stride` bytes apart, each passed to put(record, value).
template <class Put>
void load_column(PlyType type, const char* data, std::size_t stride, std::size_t count, bool swap, Put put) {
  with_type(type, [&](auto t) { load_column<decltype(t)>(data, stride, count, swap, put); });
}

// Records [begin, end) of an element of scalar properties only, read column by column, one loop per
// property's type and destination (value by value through switches was most of the time spent reading), a
// block of records at a time so that each column's pass finds the block's bytes in cache.
void load_scalar_records(const char* data, PlyElement& element, PlyDocument& document, std::size_t record_size,
                         bool swap, std::size_t begin, std::size_t end) {
  constexpr std::size_t block = 1024;
  for (std::size_t first = begin; first < end; first += block) {
    const std::size_t n = std::min(block, end - first);
    std::size_t offset = 0;
    for (PlyProperty& p : element.properties) {
      const char* column = data + offset + first * record_size;
      offset += info(p.type).size;
      double Vec3d::*const component = p.column == PlyColumn::x || p.column == PlyColumn::nx   ? &Vec3d::x
                                       : p.column == PlyColumn::y || p.column == PlyColumn::ny ? &Vec3d::y
                                                                                               : &Vec3d::z;
      if (p.column == PlyColumn::own) {
        double* values = p.values.data() + first;
        load_column(p.type, column, record_size, n, swap, [&](std::size_t r, double value) { values[r] = value; });
        continue;
      }
      Vec3d* target = (p.column == PlyColumn::x || p.column == PlyColumn::y || p.column == PlyColumn::z
                           ? document.mesh.positions.data()
                           : document.normals.data()) +
                      first;
      load_column(p.type, column, record_size, n, swap,
                  [&](std::size_t r, double value) { target[r].*component = value; });
    }
  }
}

// An element of scalar properties only (fixed-size records: the whole element's size checked once), its
// records in parts on up to `threads` workers; the first vertex with a coordinate that is not finite is the
// error, whichever part finds it.
void read_binary_scalars(DataReader& reader, PlyElement& element, PlyDocument& document, bool positions,
                         std::size_t record_size, int threads) {
  const std::span<const Vec3d> loaded = document.mesh.positions;
  for (PlyProperty& p : element.properties)
    if (p.column == PlyColumn::own) normals::detail::resize_huge(p.values, element.count);
  std::array<std::size_t, normals::detail::max_workers> first_not_finite;
  first_not_finite.fill(element.count);
  normals::detail::parallel_for(element.count, threads, normals::detail::light_items_per_worker,
                                [&](int worker, std::size_t begin, std::size_t end) {
                                  load_scalar_records(reader.here(), element, document, record_size, reader.swaps(),
                                                      begin, end);
                                  if (!positions) return;
                                  for (std::size_t r = begin; r < end; ++r)
                                    if (!is_finite(loaded[r])) {
                                      first_not_finite[worker] = r;
                                      break;
                                    }
                                });
  const std::size_t r = *std::min_element(first_not_finite.begin(), first_not_finite.end());
  if (r < element.count)
    reader.fail({0, static_cast<std::int64_t>(reader.position() + r * record_size)},
                "vertex " + std::to_string(r) + ": coordinate is not finite");
  reader.skip(element.count * record_size);
}

// A face element whose one property is its vertex index list, with an 8-bit count and 32-bit indices.
void read_binary_faces(DataReader& reader, const PlyProperty& p, std::size_t count, PlyDocument& document) {
  PolygonMesh& mesh = document.mesh;
  const bool swap = reader.swaps();
  const bool is_signed = p.type == PlyType::int32;
  const std::uint64_t vertex_count = mesh.positions.size();
  for (std::size_t r = 0; r < count; ++r) {
    const Location record = reader.location();
    const auto what = [&] {  // built only for an error
      return "truncated binary data while reading face " + std::to_string(r) + " property '" + p.name + "'";
    };
    if (reader.remaining() < 1) reader.fail(record, what() + " (list length)");
    const std::size_t items = static_cast<std::uint8_t>(*reader.here());
    if (items < 3)
      reader.fail(record, "face " + std::to_string(r) + " has " + std::to_string(items) +
                              " vertices (a face needs at least 3)");
    if (reader.remaining() < 1 + 4 * items) {
      // Where the item-by-item reader stops: at the first index that is not all there.
      const std::size_t complete = (reader.remaining() - 1) / 4;
      reader.fail({0, record.byte + static_cast<std::int64_t>(1 + 4 * complete)}, what());
    }
    const char* data = reader.here() + 1;
    const std::size_t first = mesh.face_indices.size();
    if (first + items > std::numeric_limits<Index>::max()) reader.fail(record, "more than 2^32-1 corners");
    mesh.face_indices.resize(first + items);
    Index* face = mesh.face_indices.data() + first;
    for (std::size_t i = 0; i < items; ++i) {
      const std::int64_t index = is_signed ? std::int64_t{load<std::int32_t>(data + 4 * i, swap)}
                                           : std::int64_t{load<std::uint32_t>(data + 4 * i, swap)};
      if (index < 0 || static_cast<std::uint64_t>(index) >= vertex_count)
        reader.fail(record, bad_vertex_index(r, static_cast<double>(index), mesh.positions.size()));
      face[i] = static_cast<Index>(index);
    }
    reader.skip(1 + 4 * items);
    mesh.face_offsets.push_back(static_cast<Index>(mesh.face_indices.size()));
    if (repeats_a_vertex(std::span(face, items)))
      document.warnings.push_back("face " + std::to_string(r) + " repeats a vertex (kept)");
  }
}

// A triangle's record under read_binary_faces' layout: the count byte 3 and three 32-bit indices.
constexpr std::size_t triangle_record = 1 + 3 * 4;

// Faces [begin, end) at triangle_record strides from data into the mesh's arrays; false at the first record
// that is not a triangle whose indices are in range and distinct (read_binary_faces then reads them all one by
// one, which says what is wrong or warns). Branch-free over a record, so that no index's value is guessed.
template <class I>
bool load_triangles(const char* data, std::size_t begin, std::size_t end, bool swap, std::uint64_t vertex_count,
                    PolygonMesh& mesh) {
  Index* indices = mesh.face_indices.data();
  Index* offsets = mesh.face_offsets.data();
  for (std::size_t r = begin; r < end; ++r) {
    const char* record = data + r * triangle_record;
    // A negative int32 reads as an unsigned index beyond any vertex count.
    const auto a = static_cast<std::uint32_t>(load<I>(record + 1, swap));
    const auto b = static_cast<std::uint32_t>(load<I>(record + 5, swap));
    const auto c = static_cast<std::uint32_t>(load<I>(record + 9, swap));
    const bool fits = (static_cast<std::uint8_t>(record[0]) == 3) & (a < vertex_count) & (b < vertex_count) &
                      (c < vertex_count) & (a != b) & (b != c) & (a != c);
    if (!fits) return false;
    indices[3 * r] = a;
    indices[3 * r + 1] = b;
    indices[3 * r + 2] = c;
    offsets[r + 1] = static_cast<Index>(3 * (r + 1));
  }
  return true;
}

// The face element as nothing but plain triangles (nearly every file), in parts on up to `threads` workers:
// each part's records are where they are when every record before them is a triangle, which each part checks
// of its own. False, with the arrays left empty, where some record is not (read_binary_faces reads them then).
bool read_binary_triangles(DataReader& reader, const PlyProperty& p, std::size_t count, PlyDocument& document,
                           int threads) {
  PolygonMesh& mesh = document.mesh;
  if (reader.remaining() / triangle_record < count || 3 * std::uint64_t{count} > std::numeric_limits<Index>::max())
    return false;
  normals::detail::resize_huge(mesh.face_indices, 3 * count);
  normals::detail::resize_huge(mesh.face_offsets, count + 1);
  std::array<bool, normals::detail::max_workers> loaded;
  loaded.fill(true);
  const std::uint64_t vertex_count = mesh.positions.size();
  normals::detail::parallel_for(
      count, threads, normals::detail::light_items_per_worker, [&](int worker, std::size_t begin, std::size_t end) {
        loaded[worker] =
            p.type == PlyType::int32
                ? load_triangles<std::int32_t>(reader.here(), begin, end, reader.swaps(), vertex_count, mesh)
                : load_triangles<std::uint32_t>(reader.here(), begin, end, reader.swaps(), vertex_count, mesh);
      });
  if (std::find(loaded.begin(), loaded.end(), false) != loaded.end()) {
    mesh.face_indices.clear();
    mesh.face_offsets.assign(1, 0);
    return false;
  }
  reader.skip(count * triangle_record);
  return true;
}

// The binary layouts nearly every file has, read without a per-value dispatch: an element of scalar
// properties only, and a face element whose one property is its vertex index list with an 8-bit count and
// 32-bit indices. Values go where read_element's would, with the same checks and messages. Returns false,
// having read nothing, for any other element.
bool read_binary_fast(DataReader& reader, PlyElement& element, PlyDocument& document, bool positions, bool face_list,
                      int threads) {
  if (face_list) {
    if (element.properties.size() != 1) return false;
    const PlyProperty& p = element.properties.front();
    if (p.count_type != PlyType::uint8 || (p.type != PlyType::int32 && p.type != PlyType::uint32)) return false;
    if (!read_binary_triangles(reader, p, element.count, document, threads))
      read_binary_faces(reader, p, element.count, document);
    return true;
  }
  std::size_t record_size = 0;
  for (const PlyProperty& p : element.properties) {
    if (p.is_list) return false;
    record_size += info(p.type).size;
  }
  if (element.count > 0 && reader.remaining() / record_size < element.count) return false;  // the slow path says where
  read_binary_scalars(reader, element, document, positions, record_size, threads);
  return true;
}

// Reads an element's records. The mesh's properties go straight into `document`'s mesh and normals, checked
// as they are read (so that no per-record locations need keeping): the vertex element's x, y, z (finite) and
// nx, ny, nz, and the face element's vertex index list (at least 3 items, each an index below the vertex
// count) once the vertex element has been read; a face element before the vertex element keeps its own
// values, to be checked when the vertices are known.
void read_element(DataReader& reader, PlyElement& element, PlyDocument& document, bool vertices_known,
                  const Progress& progress, std::size_t total, int threads) {
  // Reject counts the remaining bytes cannot hold before allocating anything for them.
  std::size_t min_record = 0;
  for (const PlyProperty& p : element.properties)
    min_record += reader.ascii() ? 2 : info(p.is_list ? p.count_type : p.type).size;
  if (element.count > 0 && element.properties.empty())
    reader.fail(reader.location(), "element '" + element.name + "' declares records but no properties");
  if (min_record > 0 && element.count > reader.remaining() / min_record)
    reader.fail(reader.location(), "element '" + element.name + "' declares " + std::to_string(element.count) +
                                       " records, more than the file's remaining " +
                                       std::to_string(reader.remaining()) + " bytes can hold");
  // The first element of each name is the mesh's (as document.find gives it); a repeated one keeps its own.
  const bool is_vertex = &element == document.find("vertex");
  const bool is_face = &element == document.find("face");
  PolygonMesh& mesh = document.mesh;
  for (PlyProperty& p : element.properties) {
    p.values.clear();
    p.list_offsets.clear();
    p.column = PlyColumn::own;
    if (is_vertex && !p.is_list) {
      static constexpr std::pair<std::string_view, PlyColumn> names[] = {{"x", PlyColumn::x},   {"y", PlyColumn::y},
                                                                         {"z", PlyColumn::z},   {"nx", PlyColumn::nx},
                                                                         {"ny", PlyColumn::ny}, {"nz", PlyColumn::nz}};
      for (const auto& [name, column] : names)
        if (p.name == name) p.column = column;
    }
    if (is_face && vertices_known && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index") &&
        std::none_of(element.properties.begin(), element.properties.end(),
                     [&](const PlyProperty& q) { return q.column == PlyColumn::vertex_indices; }))
      p.column = PlyColumn::vertex_indices;
    if (p.column != PlyColumn::own) continue;
    normals::detail::reserve_huge(p.values, p.is_list ? element.count * 3 : element.count);
    if (p.is_list) {
      p.list_offsets.assign(1, 0);
      normals::detail::reserve_huge(p.list_offsets, element.count + 1);
    }
  }
  const auto has = [&](PlyColumn column) {
    return std::any_of(element.properties.begin(), element.properties.end(),
                       [&](const PlyProperty& p) { return p.column == column; });
  };
  const bool positions = is_vertex && has(PlyColumn::x) && has(PlyColumn::y) && has(PlyColumn::z);
  const bool normals = is_vertex && has(PlyColumn::nx) && has(PlyColumn::ny) && has(PlyColumn::nz);
  if (is_vertex && !positions)
    for (PlyProperty& p : element.properties)
      if (p.column != PlyColumn::own && p.column != PlyColumn::nx && p.column != PlyColumn::ny &&
          p.column != PlyColumn::nz)
        p.column = PlyColumn::own, normals::detail::reserve_huge(p.values, element.count);
  if (is_vertex && !normals)
    for (PlyProperty& p : element.properties)
      if (p.column == PlyColumn::nx || p.column == PlyColumn::ny || p.column == PlyColumn::nz)
        p.column = PlyColumn::own, normals::detail::reserve_huge(p.values, element.count);
  if (positions) normals::detail::resize_huge(mesh.positions, element.count);
  if (normals) normals::detail::resize_huge(document.normals, element.count);
  const bool face_list = is_face && has(PlyColumn::vertex_indices);
  if (face_list) {
    mesh.face_offsets.assign(1, 0);
    normals::detail::reserve_huge(mesh.face_offsets, element.count + 1);
    mesh.face_indices.clear();
    normals::detail::reserve_huge(mesh.face_indices, element.count * 3);
  }
  const double vertex_count = static_cast<double>(mesh.positions.size());

  if (!reader.ascii() && read_binary_fast(reader, element, document, positions, face_list, threads)) return;
  for (std::size_t r = 0; r < element.count; ++r) {
    if (progress && (r & 0xffff) == 0) progress(reader.position(), total);
    const Location record = reader.location();
    for (PlyProperty& p : element.properties) {
      const ValueName name{element.name, r, p.name};
      if (!p.is_list) {
        const double value = reader.read(p.type, name);
        store_scalar(p, r, value, document);
        continue;
      }
      const Location where = reader.location();
      const double length = reader.read(p.count_type, {element.name, r, p.name, " (list length)"});
      if (length < 0) reader.fail(where, name.text() + ": negative list length");
      const std::size_t item_bytes = reader.ascii() ? 2 : info(p.type).size;
      if (length > static_cast<double>(reader.remaining() / item_bytes + 1))
        reader.fail(where, name.text() + ": list length " + std::to_string(static_cast<std::int64_t>(length)) +
                               " exceeds the file");
      const auto items = static_cast<std::size_t>(length);
      if (p.column == PlyColumn::vertex_indices) {
        if (items < 3)
          reader.fail(record, "face " + std::to_string(r) + " has " + std::to_string(items) +
                                  " vertices (a face needs at least 3)");
        for (std::size_t i = 0; i < items; ++i) {
          const double index = reader.read(p.type, name);
          if (!(index >= 0) || index >= vertex_count || index != std::floor(index))
            reader.fail(record, bad_vertex_index(r, index, mesh.positions.size()));
          mesh.face_indices.push_back(static_cast<Index>(index));
        }
        if (mesh.face_indices.size() > std::numeric_limits<Index>::max())
          reader.fail(where, "more than 2^32-1 corners");
        mesh.face_offsets.push_back(static_cast<Index>(mesh.face_indices.size()));
        if (repeats_a_vertex(std::span(mesh.face_indices).last(items)))
          document.warnings.push_back("face " + std::to_string(r) + " repeats a vertex (kept)");
        continue;
      }
      for (std::size_t i = 0; i < items; ++i) p.values.push_back(reader.read(p.type, name));
      if (p.values.size() > std::numeric_limits<Index>::max()) reader.fail(where, "more than 2^32-1 list items");
      p.list_offsets.push_back(static_cast<Index>(p.values.size()));
    }
    if (positions && !is_finite(mesh.positions[r]))
      reader.fail(record, "vertex " + std::to_string(r) + ": coordinate is not finite");
  }
}

// The location of record `record` of `target`, found by reading the data again: for errors found only after
// reading, in the rare files whose faces come before their vertices.
Location locate_record(std::string_view bytes, std::size_t data_begin, std::size_t data_line, const std::string& path,
                       const PlyDocument& document, const PlyElement& target, std::size_t record) {
  DataReader reader(bytes, data_begin, data_line, document.encoding, path);
  for (const PlyElement& element : document.elements) {
    const std::size_t rows = &element == &target ? record : element.count;
    for (std::size_t r = 0; r < rows; ++r)
      for (const PlyProperty& p : element.properties) {
        const ValueName name{element.name, r, p.name};
        const auto items = p.is_list ? static_cast<std::size_t>(reader.read(p.count_type, name)) : 1;
        for (std::size_t i = 0; i < items; ++i) reader.read(p.type, name);
      }
    if (&element == &target) return reader.location();
  }
  return {};
}

// A face element read before the vertex element kept its index lists as values: check them now and move
// them into the mesh.
void import_face_lists(std::string_view bytes, std::size_t data_begin, std::size_t data_line, const std::string& path,
                       const PlyElement& face, PlyProperty& indices, PlyDocument& document) {
  PolygonMesh& mesh = document.mesh;
  const auto fail = [&](std::size_t f, const std::string& what) {
    const Location where = locate_record(bytes, data_begin, data_line, path, document, face, f);
    throw IoError(path, where.line, where.byte, what);
  };
  mesh.face_indices.clear();
  normals::detail::reserve_huge(mesh.face_indices, indices.values.size());
  mesh.face_offsets.assign(1, 0);
  normals::detail::reserve_huge(mesh.face_offsets, face.count + 1);
  for (std::size_t f = 0; f < face.count; ++f) {
    const Index begin = indices.list_offsets[f];
    const Index end = indices.list_offsets[f + 1];
    if (end - begin < 3)
      fail(f,
           "face " + std::to_string(f) + " has " + std::to_string(end - begin) + " vertices (a face needs at least 3)");
    for (Index i = begin; i < end; ++i) {
      const double index = indices.values[i];
      if (!(index >= 0) || index >= static_cast<double>(mesh.positions.size()) || index != std::floor(index))
        fail(f, bad_vertex_index(f, index, mesh.positions.size()));
      mesh.face_indices.push_back(static_cast<Index>(index));
    }
    mesh.face_offsets.push_back(static_cast<Index>(mesh.face_indices.size()));
    if (repeats_a_vertex(std::span(mesh.face_indices).last(end - begin)))
      document.warnings.push_back("face " + std::to_string(f) + " repeats a vertex (kept)");
  }
  indices.values = {};
  indices.list_offsets = {};
  indices.column = PlyColumn::vertex_indices;
}

const PlyProperty* face_index_property(const PlyElement& face) {
  const PlyProperty* p = face.find("vertex_indices");
  if (!p) p = face.find("vertex_index");
  return p && p->is_list ? p : nullptr;
}

}  // namespace

PlyProperty* PlyElement::find(std::string_view property_name) {
  for (PlyProperty& p : properties)
    if (p.name == property_name) return &p;
  return nullptr;
}
const PlyProperty* PlyElement::find(std::string_view property_name) const {
  return const_cast<PlyElement*>(this)->find(property_name);
}
PlyElement* PlyDocument::find(std::string_view element_name) {
  for (PlyElement& e : elements)
    if (e.name == element_name) return &e;
  return nullptr;
}
const PlyElement* PlyDocument::find(std::string_view element_name) const {
  return const_cast<PlyDocument*>(this)->find(element_name);
}

std::string_view to_string(PlyType type) {
  return info(type).names[0];
}

PlyDocument read_ply(std::string_view bytes, const std::string& path, const Progress& progress, int threads) {
  Header header = parse_header(bytes, path);
  PlyDocument& document = header.document;
  DataReader reader(bytes, header.data_begin, header.data_line, document.encoding, path);
  bool vertices_known = false;
  for (PlyElement& element : document.elements) {
    read_element(reader, element, document, vertices_known, progress, bytes.size(), threads);
    vertices_known = vertices_known || element.name == "vertex";
  }

  if (progress) progress(bytes.size(), bytes.size());
  const PlyElement* vertex = document.find("vertex");
  if (!vertex) throw IoError(path, 0, -1, "no vertex element");
  if (!vertex->find("x") || vertex->find("x")->column != PlyColumn::x)
    throw IoError(path, 0, -1, "the vertex element has no scalar x, y, z properties");

  PlyElement* face = document.find("face");
  if (face) {
    PlyProperty* indices = face->find("vertex_indices");
    if (!indices || !indices->is_list) indices = face->find("vertex_index");
    if (!indices || !indices->is_list) throw IoError(path, 0, -1, "the face element has no vertex_indices list");
    if (indices->column == PlyColumn::own)
      import_face_lists(bytes, header.data_begin, header.data_line, path, *face, *indices, document);
  }
  return std::move(document);  // a member of header: without the move, a copy of the whole mesh
}

PlyDocument make_ply_document(const PolygonMesh& mesh) {
  PlyDocument document;
  document.mesh = mesh;
  bool exact_in_float = true;
  for (const Vec3d& p : mesh.positions)
    for (int i = 0; i < 3; ++i)
      exact_in_float = exact_in_float && static_cast<double>(static_cast<float>(p[i])) == p[i];
  PlyElement vertex{"vertex", mesh.vertex_count(), {}};
  for (int i = 0; i < 3; ++i)
    vertex.properties.push_back({std::string(1, "xyz"[i]),
                                 exact_in_float ? PlyType::float32 : PlyType::float64,
                                 false,
                                 PlyType::uint8,
                                 {},
                                 {},
                                 static_cast<PlyColumn>(static_cast<int>(PlyColumn::x) + i)});
  document.elements.push_back(std::move(vertex));
  Index largest_face = 0;
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    largest_face = std::max(largest_face, mesh.face_offsets[f + 1] - mesh.face_offsets[f]);
  PlyProperty indices{"vertex_indices",
                      mesh.vertex_count() <= INT32_MAX ? PlyType::int32 : PlyType::uint32,
                      true,
                      largest_face <= 255 ? PlyType::uint8 : PlyType::uint32,
                      {},
                      {},
                      PlyColumn::vertex_indices};
  PlyElement face{"face", mesh.face_count(), {}};
  face.properties.push_back(std::move(indices));
  document.elements.push_back(std::move(face));
  return document;
}

namespace {

// A column of the vertex element as written: one of the document's properties, or one the normals add.
struct WrittenColumn {
  const PlyProperty* property;  // null for an added normal component or the error
  std::string name;
  PlyType type;
  int normal_component;  // -1: from the property; 0-2: x, y, z of the normal; 3: the normal error
};
constexpr int error_column = 3;

// The document's vertex properties, with nx, ny, nz taken from the normals (added when missing) and a
// normal_error column when errors are written.
std::vector<WrittenColumn> vertex_columns_written(const PlyElement& vertex, bool writes_normals, bool writes_errors) {
  const PlyProperty* x = vertex.find("x");
  const PlyType normal_type = x && x->type == PlyType::float64 ? PlyType::float64 : PlyType::float32;
  std::vector<WrittenColumn> columns;
  bool has_normals[3] = {}, has_error = false;
  for (const PlyProperty& p : vertex.properties) {
    if (writes_errors && p.name == "normal_error") {  // replaced (a list of that name too): one column
      columns.push_back({nullptr, p.name, PlyType::float32, error_column});
      has_error = true;
      continue;
    }
    const int component = p.is_list || !writes_normals ? -1
                                                       : (p.name == "nx"   ? 0
                                                          : p.name == "ny" ? 1
                                                          : p.name == "nz" ? 2
                                                                           : -1);
    if (component >= 0) has_normals[component] = true;
    columns.push_back({&p, p.name,
                       component >= 0 && !info(p.type).integer ? p.type : (component >= 0 ? normal_type : p.type),
                       component});
  }
  for (int i = 0; i < 3; ++i)
    if (writes_normals && !has_normals[i]) columns.push_back({nullptr, std::string("n") + "xyz"[i], normal_type, i});
  if (writes_errors && !has_error) columns.push_back({nullptr, "normal_error", PlyType::float32, error_column});
  return columns;
}

// Where the rows written come from: the document's properties, the vertex split, the new normals and errors.
struct PlyRows {
  const PlyDocument& document;
  const PlyElement& vertex;
  const PlyProperty* face_indices;  // the face element's vertex lists, rewritten to the copies when split
  const NormalsAttribute& normals;
  const VertexSplit& split;
  std::span<const float> normal_errors;
  std::vector<WrittenColumn> vertex_columns;

  std::size_t row_count(const PlyElement& element) const {
    return &element == &vertex && normals.per_corner() ? split.source_vertex.size() : element.count;
  }
  std::vector<WrittenColumn> columns(const PlyElement& element) const {
    if (&element == &vertex) return vertex_columns;
    std::vector<WrittenColumn> own;
    for (const PlyProperty& p : element.properties) own.push_back({&p, p.name, p.type, -1});
    return own;
  }
  // The document's record that output row r of element copies (split vertices copy their source).
  std::size_t source_row(const PlyElement& element, std::size_t r) const {
    return &element == &vertex && normals.per_corner() ? split.source_vertex[r] : r;
  }
  Vec3d normal_of_row(std::size_t r) const {
    if (!normals.per_corner()) return normals.values[r];
    return split.normal[r] < normals.values.size() ? normals.values[split.normal[r]] : Vec3d{};
  }
  double scalar(const PlyProperty& p, std::size_t record) const {
    const PolygonMesh& mesh = document.mesh;
    switch (p.column) {
      case PlyColumn::own: break;
      case PlyColumn::x: return mesh.positions[record].x;
      case PlyColumn::y: return mesh.positions[record].y;
      case PlyColumn::z: return mesh.positions[record].z;
      case PlyColumn::nx: return document.normals[record].x;
      case PlyColumn::ny: return document.normals[record].y;
      case PlyColumn::nz: return document.normals[record].z;
      case PlyColumn::vertex_indices: break;
    }
    return p.values[record];
  }
  // A scalar column's value in output row r.
  double value(const PlyElement& element, const WrittenColumn& c, std::size_t r) const {
    if (c.normal_component == error_column) return normal_errors[source_row(element, r)];
    if (c.normal_component >= 0) return normal_of_row(r)[c.normal_component];
    return scalar(*c.property, source_row(element, r));
  }
  // A list column's items in output row r: [begin, end) of items().
  std::pair<Index, Index> list_range(const PlyElement& element, const PlyProperty& p, std::size_t r) const {
    const std::size_t record = source_row(element, r);
    const std::vector<Index>& offsets =
        p.column == PlyColumn::vertex_indices ? document.mesh.face_offsets : p.list_offsets;
    return {offsets[record], offsets[record + 1]};
  }
  bool items_remapped(const PlyProperty& p) const { return &p == face_indices && normals.per_corner(); }
  double item(const PlyProperty& p, Index i) const {
    if (items_remapped(p)) return split.corner_vertex[i];
    return p.column == PlyColumn::vertex_indices ? document.mesh.face_indices[i] : p.values[i];
  }
};

constexpr std::size_t block_rows = 4096;

void write_ascii_rows(const PlyRows& rows, std::string& out, const Drain& drain) {
  for (const PlyElement& element : rows.document.elements) {
    const std::vector<WrittenColumn> columns = rows.columns(element);
    const std::size_t count = rows.row_count(element);
    for (std::size_t r = 0; r < count; ++r) {
      bool first = true;
      const auto put = [&](PlyType type, double value) {
        if (!first) out += ' ';
        first = false;
        append_text_value(out, type, value);
      };
      for (const WrittenColumn& c : columns) {
        if (!c.property || !c.property->is_list) {
          put(c.type, rows.value(element, c, r));
          continue;
        }
        const auto [begin, end] = rows.list_range(element, *c.property, r);
        put(c.property->count_type, end - begin);
        for (Index i = begin; i < end; ++i) put(c.type, rows.item(*c.property, i));
      }
      out += '\n';
      if (r % block_rows == block_rows - 1) maybe_drain(out, drain);
    }
    maybe_drain(out, drain);
  }
}

template <class T>
void store_scalar_column(std::span<char*> cursors, const double* values, bool swap) {
  for (std::size_t i = 0; i < cursors.size(); ++i) cursors[i] = store(cursors[i], static_cast<T>(values[i]), swap);
}

void store_scalar_column(PlyType type, std::span<char*> cursors, const double* values, bool swap) {
  with_type(type, [&](auto t) { store_scalar_column<decltype(t)>(cursors, values, swap); });
}

// Calls visit(value_of) with value_of(i), the scalar column's value in output row begin + i, one function for
// each source (so that the loops visit makes are free of the choice of source).
template <class Visit>
void with_scalar_source(const PlyRows& rows, const PlyElement& element, const WrittenColumn& c, std::size_t begin,
                        const Visit& visit) {
  const PolygonMesh& mesh = rows.document.mesh;
  const auto from_records = [&](auto value_of_record) {
    if (&element == &rows.vertex && rows.normals.per_corner()) {
      const Index* source = rows.split.source_vertex.data() + begin;
      visit([&](std::size_t i) { return value_of_record(source[i]); });
    } else {
      visit([&](std::size_t i) { return value_of_record(begin + i); });
    }
  };
  if (c.normal_component == error_column) return from_records([&](std::size_t v) { return rows.normal_errors[v]; });
  if (c.normal_component >= 0) {
    const int k = c.normal_component;
    if (!rows.normals.per_corner()) return visit([&](std::size_t i) { return rows.normals.values[begin + i][k]; });
    return visit([&](std::size_t i) { return rows.normal_of_row(begin + i)[k]; });
  }
  switch (c.property->column) {
    case PlyColumn::x: return from_records([&](std::size_t v) { return mesh.positions[v].x; });
    case PlyColumn::y: return from_records([&](std::size_t v) { return mesh.positions[v].y; });
    case PlyColumn::z: return from_records([&](std::size_t v) { return mesh.positions[v].z; });
    default: return from_records([&](std::size_t v) { return rows.scalar(*c.property, v); });
  }
}

// A scalar column's values for output rows [begin, begin + values.size()).
void gather_scalar_column(const PlyRows& rows, const PlyElement& element, const WrittenColumn& c, std::size_t begin,
                          std::span<double> values) {
  with_scalar_source(rows, element, c, begin, [&](const auto& value_of) {
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = value_of(i);
  });
}

template <class T, class Item>
void store_list_items(char*& cursor, const Item* items, Index begin, Index end, bool swap) {
  for (Index i = begin; i < end; ++i) cursor = store(cursor, static_cast<T>(items[i]), swap);
}

template <class Item>
void store_list_items(PlyType type, char*& cursor, const Item* items, Index begin, Index end, bool swap) {
  with_type(type, [&](auto t) { store_list_items<decltype(t)>(cursor, items, begin, end, swap); });
}

void store_list_column(const PlyRows& rows, const PlyElement& element, const WrittenColumn& c, std::size_t begin,
                       std::span<char*> cursors, bool swap) {
  const PlyProperty& p = *c.property;
  const Index* indices = rows.items_remapped(p)                  ? rows.split.corner_vertex.data()
                         : p.column == PlyColumn::vertex_indices ? rows.document.mesh.face_indices.data()
                                                                 : nullptr;
  for (std::size_t i = 0; i < cursors.size(); ++i) {
    const auto [first, end] = rows.list_range(element, p, begin + i);
    cursors[i] = store_value(cursors[i], p.count_type, end - first, swap);
    if (indices)
      store_list_items(c.type, cursors[i], indices, first, end, swap);
    else
      store_list_items(c.type, cursors[i], p.values.data(), first, end, swap);
  }
}

std::size_t binary_row_bytes(const PlyRows& rows, const PlyElement& element, std::span<const WrittenColumn> columns,
                             std::size_t r) {
  std::size_t bytes = 0;
  for (const WrittenColumn& c : columns) {
    if (!c.property || !c.property->is_list) {
      bytes += info(c.type).size;
      continue;
    }
    const auto [begin, end] = rows.list_range(element, *c.property, r);
    bytes += info(c.property->count_type).size + std::size_t(end - begin) * info(c.type).size;
  }
  return bytes;
}

// The size of every row of a block when they are all one size (scalars only, or lists all of one length in the
// block, one after another in their items: a mesh of triangles), else 0.
std::size_t fixed_row_bytes(const PlyRows& rows, const PlyElement& element, std::span<const WrittenColumn> columns,
                            std::size_t begin, std::size_t n) {
  const std::size_t bytes = binary_row_bytes(rows, element, columns, begin);
  for (const WrittenColumn& c : columns) {
    if (!c.property || !c.property->is_list) continue;
    const auto [first, end] = rows.list_range(element, *c.property, begin);
    const std::size_t length = end - first;
    for (std::size_t i = 1; i < n; ++i) {
      const auto [row_first, row_end] = rows.list_range(element, *c.property, begin + i);
      if (row_end - row_first != length || row_first != first + i * length) return 0;
    }
  }
  return bytes;
}

// value_of(i) as T at at + i * stride for i < n; the byte order decided once, outside the loop.
template <class T, class Value>
void store_strided(char* at, std::size_t stride, std::size_t n, bool swap, const Value& value_of) {
  if (swap) {
    for (std::size_t i = 0; i < n; ++i) store(at + i * stride, static_cast<T>(value_of(i)), true);
  } else {
    for (std::size_t i = 0; i < n; ++i) store(at + i * stride, static_cast<T>(value_of(i)), false);
  }
}

// Lists of `length` items (3 or 4: triangles, quads) at `at` and each stride after, count and items of integer
// types made in registers and stored as one piece per row, where a pass per item stored four times per row.
template <class Count, class Item, Index length, bool swap>
void store_short_lists(char* at, std::size_t stride, std::size_t n, const Index* items) {
  for (std::size_t i = 0; i < n; ++i) {
    char row[sizeof(Count) + length * sizeof(Item)];
    char* cursor = store(row, static_cast<Count>(length), swap);
    for (Index j = 0; j < length; ++j) cursor = store(cursor, static_cast<Item>(items[i * length + j]), swap);
    std::memcpy(at + i * stride, row, sizeof row);
  }
}

template <class Count, class Item, Index length>
void store_short_lists(char* at, std::size_t stride, std::size_t n, const Index* items, bool swap) {
  if (swap)
    store_short_lists<Count, Item, length, true>(at, stride, n, items);
  else
    store_short_lists<Count, Item, length, false>(at, stride, n, items);
}

void store_short_lists(char* at, std::size_t stride, std::size_t n, PlyType count_type, PlyType item_type,
                       const Index* items, Index length, bool swap) {
  with_type(count_type, [&](auto c) {
    with_type(item_type, [&](auto t) {
      using Count = decltype(c);
      using Item = decltype(t);
      if constexpr (std::is_integral_v<Count> && std::is_integral_v<Item>) {
        if (length == 3) store_short_lists<Count, Item, 3>(at, stride, n, items, swap);
        if (length == 4) store_short_lists<Count, Item, 4>(at, stride, n, items, swap);
      }
    });
  });
}

// A block of rows of one size `stride` at `base`: each column at its offset in every row, by one loop for its
// source and type, with no per-row cursor (the cursors' loads and stores were most of a triangle mesh's write).
void store_fixed_rows(const PlyRows& rows, const PlyElement& element, std::span<const WrittenColumn> columns,
                      std::size_t begin, std::size_t n, char* base, std::size_t stride, bool swap) {
  std::size_t offset = 0;
  for (const WrittenColumn& c : columns) {
    if (!c.property || !c.property->is_list) {
      with_type(c.type, [&](auto t) {
        with_scalar_source(rows, element, c, begin, [&](const auto& value_of) {
          store_strided<decltype(t)>(base + offset, stride, n, swap, value_of);
        });
      });
      offset += info(c.type).size;
      continue;
    }
    const PlyProperty& p = *c.property;
    const std::pair<Index, Index> range = rows.list_range(element, p, begin);  // the rows' lists follow one another
    const Index first = range.first, length = range.second - range.first;      // not a binding: lambdas capture them
    const Index* indices = rows.items_remapped(p)                  ? rows.split.corner_vertex.data()
                           : p.column == PlyColumn::vertex_indices ? rows.document.mesh.face_indices.data()
                                                                   : nullptr;
    char* at = base + offset;
    offset += info(p.count_type).size + std::size_t(length) * info(c.type).size;
    if (indices && (length == 3 || length == 4) && info(c.type).integer && info(p.count_type).integer) {
      store_short_lists(at, stride, n, p.count_type, c.type, indices + first, length, swap);
      continue;
    }
    with_type(p.count_type,
              [&](auto t) { store_strided<decltype(t)>(at, stride, n, swap, [&](std::size_t) { return length; }); });
    at += info(p.count_type).size;
    with_type(c.type, [&](auto t) {
      using T = decltype(t);
      for (Index j = 0; j < length; ++j) {
        const std::size_t item = first + j;
        if (indices)
          store_strided<T>(at + j * sizeof(T), stride, n, swap,
                           [&](std::size_t i) { return indices[item + i * length]; });
        else
          store_strided<T>(at + j * sizeof(T), stride, n, swap,
                           [&](std::size_t i) { return p.values[item + i * length]; });
      }
    });
  }
}

// Binary rows a block at a time, column by column: each column's values gathered and converted by one loop for
// its source and type (value by value through switches was most of the time spent writing). Rows of one size
// are placed by their stride; otherwise a cursor per row places each column after the row's earlier ones, so
// lists, of any length, need no other layout.
void write_binary_rows(const PlyRows& rows, bool swap, std::string& out, const Drain& drain) {
  std::vector<char*> cursors(block_rows);
  std::vector<std::size_t> row_offsets(block_rows);  // in the block's bytes, until out has grown to hold them
  std::vector<double> values(block_rows);
  for (const PlyElement& element : rows.document.elements) {
    const std::vector<WrittenColumn> columns = rows.columns(element);
    const std::size_t count = rows.row_count(element);
    for (std::size_t begin = 0; begin < count; begin += block_rows) {
      const std::size_t n = std::min(count - begin, block_rows);
      const std::size_t at = out.size();
      if (const std::size_t stride = fixed_row_bytes(rows, element, columns, begin, n)) {
        out.resize(at + n * stride);
        store_fixed_rows(rows, element, columns, begin, n, out.data() + at, stride, swap);
        maybe_drain(out, drain);
        continue;
      }
      std::size_t bytes = 0;
      for (std::size_t i = 0; i < n; ++i) {
        row_offsets[i] = bytes;
        bytes += binary_row_bytes(rows, element, columns, begin + i);
      }
      out.resize(at + bytes);
      for (std::size_t i = 0; i < n; ++i) cursors[i] = out.data() + at + row_offsets[i];
      const std::span<char*> block(cursors.data(), n);
      for (const WrittenColumn& c : columns) {
        if (c.property && c.property->is_list) {
          store_list_column(rows, element, c, begin, block, swap);
          continue;
        }
        gather_scalar_column(rows, element, c, begin, std::span(values.data(), n));
        store_scalar_column(c.type, block, values.data(), swap);
      }
      maybe_drain(out, drain);
    }
  }
}

void write_header(const PlyRows& rows, PlyEncoding encoding, std::string& out) {
  const PlyDocument& document = rows.document;
  out += "ply\nformat ";
  out += encoding_name(encoding);
  out += " 1.0\n";
  auto header_lines_before = [&](std::size_t element) {
    for (const PlyHeaderLine& line : document.header_lines)
      if (line.before_element == element) out += line.text + "\n";
  };
  for (std::size_t e = 0; e < document.elements.size(); ++e) {
    header_lines_before(e);
    const PlyElement& element = document.elements[e];
    out += "element " + element.name + " " + std::to_string(rows.row_count(element)) + "\n";
    for (const WrittenColumn& c : rows.columns(element)) {
      out += "property ";
      if (c.property && c.property->is_list) out += "list " + std::string(to_string(c.property->count_type)) + " ";
      out += std::string(to_string(c.type)) + " " + c.name + "\n";
    }
  }
  header_lines_before(document.elements.size());
  out += "end_header\n";
}

}  // namespace

void write_ply(const PlyDocument& document, const NormalsAttribute& normals, std::string& out,
               std::optional<PlyEncoding> requested_encoding, const Drain& drain,
               std::span<const float> normal_errors) {
  const PlyEncoding encoding = requested_encoding.value_or(document.encoding);
  const PlyElement* vertex = document.find("vertex");
  const PlyElement* face = document.find("face");
  if (!vertex) throw std::invalid_argument("write_ply: no vertex element");
  // No normals at all: the document's vertex properties as they are.
  const bool writes_normals = normals.per_corner() || !normals.values.empty();
  if (writes_normals && !normals.per_corner() && normals.values.size() != vertex->count)
    throw std::invalid_argument("write_ply: one normal per vertex expected");
  if (!normal_errors.empty() && normal_errors.size() != vertex->count)
    throw std::invalid_argument("write_ply: one normal error per vertex expected");
  // Per-corner normals: vertices split where their corners disagree, face lists rewritten to the copies.
  const VertexSplit split =
      normals.per_corner() ? split_vertices_by_corner_normals(document.mesh, normals.corner_values) : VertexSplit{};
  const PlyRows rows{document,
                     *vertex,
                     face ? face_index_property(*face) : nullptr,
                     normals,
                     split,
                     normal_errors,
                     vertex_columns_written(*vertex, writes_normals, !normal_errors.empty())};
  write_header(rows, encoding, out);
  if (encoding == PlyEncoding::ascii)
    write_ascii_rows(rows, out, drain);
  else
    write_binary_rows(rows, (encoding == PlyEncoding::binary_little_endian) != host_is_little_endian(), out, drain);
}

}  // namespace normals::io
