#include "normals/io/mesh_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "gltf_obj.h"
#include "normals/io/file_io.h"
#include "normals/io/io_error.h"
#include "normals/io/mtl.h"
#include "normals/io/off.h"
#include "normals/io/stl.h"
#include "normals/io/text_scanner.h"
#include "normals/orientation.h"
#include "relative_reference.h"

namespace normals::io {
namespace {

std::optional<FileFormat> format_from_content(std::string_view bytes) {
  if (bytes.starts_with("ply\n") || bytes.starts_with("ply\r\n")) return FileFormat::ply;
  if (bytes.starts_with("glTF")) return FileFormat::glb;
  const std::size_t start = bytes.find_first_not_of(" \t\r\n");
  if (start != std::string_view::npos) {
    const std::string_view head = bytes.substr(start, 6);
    if (head.starts_with("OFF") || head.starts_with("COFF") || head.starts_with("NOFF") || head.starts_with("CNOFF"))
      return FileFormat::off;
    if (head.starts_with("solid")) return FileFormat::stl;
    if (head.starts_with("{")) return FileFormat::gltf;  // JSON: the only text format here that starts so
  }
  return std::nullopt;
}

}  // namespace

std::string_view to_string(FileFormat format) {
  switch (format) {
    case FileFormat::obj: return "obj";
    case FileFormat::ply: return "ply";
    case FileFormat::off: return "off";
    case FileFormat::stl: return "stl";
    case FileFormat::gltf: return "gltf";
    case FileFormat::glb: return "glb";
  }
  return "";
}

std::span<const FileFormat> all_file_formats() {
  static constexpr FileFormat formats[] = {FileFormat::obj, FileFormat::ply,  FileFormat::off,
                                           FileFormat::stl, FileFormat::gltf, FileFormat::glb};
  return formats;
}

std::optional<FileFormat> parse_file_format(std::string_view name) {
  for (const FileFormat f : all_file_formats())
    if (to_string(f) == name) return f;
  return std::nullopt;
}

std::string formats_help() {
  std::string read, write;
  for (const FileFormat f : all_file_formats()) {
    read += (read.empty() ? "" : ", ") + std::string(to_string(f));
    if (can_write_normals(f)) write += (write.empty() ? "" : ", ") + std::string(to_string(f));
  }
  return "Reads " + read + " (by extension, else by content). Writes " + write +
         "; off and stl cannot carry vertex normals.";
}

std::string cannot_write_normals_message(FileFormat format) {
  std::vector<std::string_view> writable;
  for (const FileFormat f : all_file_formats())
    if (can_write_normals(f)) writable.push_back(to_string(f));
  std::string message(to_string(format));
  message += " cannot carry vertex normals: write ";
  for (std::size_t i = 0; i < writable.size(); ++i) {  // piece by piece: GCC 12 warns falsely on "." + string
    message += i == 0 ? "." : i + 1 == writable.size() ? " or ." : ", .";
    message += writable[i];
  }
  return message;
}

std::optional<FileFormat> format_from_extension(std::string_view path) {
  const std::size_t dot = path.rfind('.');
  if (dot == std::string_view::npos || path.find('/', dot) != std::string_view::npos) return std::nullopt;
  std::string extension(path.substr(dot + 1));
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return parse_file_format(extension);
}

bool can_write_normals(FileFormat format) {
  return format == FileFormat::obj || format == FileFormat::ply || format == FileFormat::gltf ||
         format == FileFormat::glb;
}

bool can_write_normal_errors(FileFormat format) {
  return format == FileFormat::ply || format == FileFormat::gltf || format == FileFormat::glb;
}

const PolygonMesh& MeshFile::mesh() const {
  if (const auto* obj = std::get_if<ObjDocument>(&document)) return obj->mesh;
  if (const auto* ply = std::get_if<PlyDocument>(&document)) return ply->mesh;
  if (const auto* gltf = std::get_if<GltfDocument>(&document)) return gltf->mesh;
  return std::get<PolygonMesh>(document);
}

MeshFile read_mesh_file(const std::string& path, std::optional<FileFormat> format, const Progress& progress,
                        int threads) {
  if (!format && path != "-") format = format_from_extension(path);
  // The OBJ reader maps its text ahead and releases it as it parses: a file known to be OBJ is not mapped whole
  // first (that made the file's size the reader's peak).
  std::shared_ptr<const FileContents> contents = FileContents::open(path, format != FileFormat::obj);
  // A UTF-8 byte-order mark (some Windows tools write one) is no statement: the text starts after it. A
  // binary STL's 80-byte header may begin with anything, so there only before "solid".
  const std::string_view head = contents->view();
  if (head.starts_with("\xEF\xBB\xBF") && (format != FileFormat::stl || head.substr(3).starts_with("solid")))
    contents = FileContents::hold(std::string(head.substr(3)));
  const std::string_view bytes = contents->view();
  if (!format) format = format_from_content(bytes);
  if (!format) format = FileFormat::obj;  // OBJ has no signature; its parser reports what it cannot read

  MeshFile file;
  file.format = *format;
  const auto take = [&file](auto document) {
    file.warnings = document.warnings;
    file.document = std::move(document);
  };
  switch (*format) {
    case FileFormat::obj: take(read_obj(contents, path, progress, threads)); break;
    case FileFormat::ply: take(read_ply(bytes, path, progress, threads)); break;
    case FileFormat::off: take(read_off(bytes, path, progress)); break;
    case FileFormat::stl: {
      StlMesh stl = read_stl(bytes, path, progress);
      if (stl.welded_vertices > 0)
        file.notes.push_back("welded " + std::to_string(stl.corners_read) + " STL corners into " +
                             std::to_string(stl.mesh.vertex_count()) + " vertices by exact position");
      file.document = std::move(stl.mesh);
      break;
    }
    case FileFormat::gltf:
    case FileFormat::glb: take(read_gltf(bytes, path, *format == FileFormat::glb)); break;
  }
  if (contents->changed()) throw IoError(path, 0, -1, "the file shrank while it was being read");
  if (file.mesh().face_count() == 0)
    throw IoError(path, 0, -1, "has no faces (a point cloud?): normals are computed from faces");
  return file;
}

MeshFile make_mesh_file(const PolygonMesh& mesh, FileFormat format) {
  MeshFile file;
  file.format = format;
  if (format == FileFormat::obj)
    file.document = make_obj_document(mesh);
  else if (format == FileFormat::ply)
    file.document = make_ply_document(mesh);
  else
    throw IoError("", 0, -1, "a mesh made in memory is written as OBJ or PLY, not " + std::string(to_string(format)));
  return file;
}

std::optional<NormalsAttribute> file_normals(const MeshFile& file) {
  if (const auto* obj = std::get_if<ObjDocument>(&file.document)) {
    if (obj->normals.empty()) return std::nullopt;
    if (obj->normals_by_vertex) return NormalsAttribute{obj->normals, obj->mesh.face_indices};  // as written
    return NormalsAttribute{obj->normals, obj->corner_normals};
  }
  const std::vector<Vec3d>* own = nullptr;
  if (const auto* ply = std::get_if<PlyDocument>(&file.document)) own = &ply->normals;
  if (const auto* gltf = std::get_if<GltfDocument>(&file.document)) own = &gltf->normals;
  if (!own || own->empty()) return std::nullopt;
  return NormalsAttribute{*own, {}};
}

bool has_file_normals(const MeshFile& file) {
  if (const auto* obj = std::get_if<ObjDocument>(&file.document)) return !obj->normals.empty();
  if (const auto* ply = std::get_if<PlyDocument>(&file.document)) return !ply->normals.empty();
  if (const auto* gltf = std::get_if<GltfDocument>(&file.document)) return !gltf->normals.empty();
  return false;
}

bool stores_normals_as_float(const MeshFile& file) {
  if (std::holds_alternative<GltfDocument>(file.document)) return true;
  if (const auto* ply = std::get_if<PlyDocument>(&file.document)) {
    const PlyElement* vertex = ply->find("vertex");
    const PlyProperty* nx = vertex ? vertex->find("nx") : nullptr;
    return nx && nx->type == PlyType::float32;
  }
  return false;
}

KeptNormals keep_existing_normals(const MeshFile& file, const NormalsAttribute& computed) {
  KeptNormals result;
  const PolygonMesh& mesh = file.mesh();
  // The computed normal of corner c, as an index into computed.values.
  const auto computed_index = [&](std::size_t c) {
    return computed.per_corner() ? computed.corner_values[c] : mesh.face_indices[c];
  };
  // Per corner: the kept normal's index into `kept_values`, or no_index to take the computed one.
  std::vector<Index> kept(mesh.corner_count(), no_index);
  std::vector<Vec3d> kept_values;
  const auto* obj = std::get_if<ObjDocument>(&file.document);
  const auto* ply = std::get_if<PlyDocument>(&file.document);
  const auto* gltf = std::get_if<GltfDocument>(&file.document);
  const auto usable = [](Vec3d n) { return is_finite(n) && n != Vec3d{}; };
  if (obj) {
    // The usable vn values, in their order (a non-finite one is not written back); a corner keeps its own
    // where it refers to one of them.
    std::vector<Index> slot(obj->normals.size(), no_index);
    for (std::size_t i = 0; i < obj->normals.size(); ++i)
      if (usable(obj->normals[i])) {
        slot[i] = static_cast<Index>(kept_values.size());
        kept_values.push_back(obj->normals[i]);
      }
    if (obj->normals_by_vertex)
      for (std::size_t c = 0; c < kept.size(); ++c) kept[c] = slot[mesh.face_indices[c]];
    for (std::size_t c = 0; c < obj->corner_normals.size() && c < kept.size(); ++c)
      if (const Index i = obj->corner_normals[c]; i != no_index) kept[c] = slot[i];
  } else if (const std::vector<Vec3d>* own = ply ? &ply->normals : (gltf ? &gltf->normals : nullptr);
             own && !own->empty()) {
    kept_values = *own;
    for (std::size_t c = 0; c < mesh.corner_count(); ++c) {
      const Index v = mesh.face_indices[c];
      if (usable((*own)[v])) kept[c] = v;
    }
  }
  if (!obj && !computed.per_corner()) {
    // Per vertex in and out: a vertex keeps its own normal when it has a usable one.
    result.normals.values = computed.values;
    std::vector<bool> keeps(mesh.vertex_count(), false);
    for (std::size_t c = 0; c < mesh.corner_count(); ++c)
      if (kept[c] != no_index) keeps[mesh.face_indices[c]] = true;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      if (keeps[v]) result.normals.values[v] = kept_values[v];
      ++(keeps[v] ? result.kept : result.computed);
    }
    return result;
  }
  // Per corner out: the kept normals, followed by the computed ones that some corner needs.
  result.normals.values = kept_values;
  result.normals.corner_values.resize(mesh.corner_count());
  std::vector<Index> slot_of_computed(computed.values.size(), no_index);
  for (std::size_t c = 0; c < mesh.corner_count(); ++c) {
    if (kept[c] != no_index) {
      result.normals.corner_values[c] = kept[c];
      ++result.kept;
      continue;
    }
    const Index i = computed_index(c);
    if (slot_of_computed[i] == no_index) {
      slot_of_computed[i] = static_cast<Index>(result.normals.values.size());
      result.normals.values.push_back(computed.values[i]);
    }
    result.normals.corner_values[c] = slot_of_computed[i];
    ++result.computed;
  }
  return result;
}

void flip_faces(MeshFile& file, const std::vector<std::uint8_t>& flipped) {
  if (auto* obj = std::get_if<ObjDocument>(&file.document)) {
    flip_corner_values(obj->mesh.face_offsets, flipped, obj->corner_texcoords);
    flip_corner_values(obj->mesh.face_offsets, flipped, obj->corner_normals);
    flip_corner_values(obj->mesh.face_offsets, flipped, obj->mesh.face_indices);
  } else if (auto* ply = std::get_if<PlyDocument>(&file.document)) {
    if (PlyElement* face = ply->find("face")) {
      PlyProperty* indices = face->find("vertex_indices");
      if (!indices) indices = face->find("vertex_index");
      if (indices && indices->column == PlyColumn::own)
        flip_corner_values(ply->mesh.face_offsets, flipped, indices->values);
    }
    flip_corner_values(ply->mesh.face_offsets, flipped, ply->mesh.face_indices);
  } else if (auto* gltf = std::get_if<GltfDocument>(&file.document)) {
    // Its indices live in shared buffers: the writer gives the primitives new index lists from the mesh.
    flip_corner_values(gltf->mesh.face_offsets, flipped, gltf->mesh.face_indices);
    gltf->faces_rewritten = true;
  } else {
    auto& mesh = std::get<PolygonMesh>(file.document);
    flip_corner_values(mesh.face_offsets, flipped, mesh.face_indices);
  }
}

namespace {

// The colour of a `v x y z r g b` line (exactly six numbers), in whatever range it has.
std::optional<std::array<double, 3>> vertex_line_colour(const ObjLine& line) {
  TextScanner scan(line.content.substr(1));
  double value[7];
  int numbers = 0;
  while (numbers < 7 && scan.read_double(value[numbers])) ++numbers;
  if (numbers != 6) return std::nullopt;
  return std::array<double, 3>{value[3], value[4], value[5]};
}

// An OBJ's vertex colours (v x y z r g b), one per vertex: empty unless every vertex has one, each component
// in [0, 1] (what glTF's COLOR_0 and a PLY's 8-bit red green blue can carry).
std::vector<std::array<float, 3>> obj_vertex_colours(const ObjDocument& obj) {
  std::vector<std::array<float, 3>> colours;
  bool every = true;
  for (const ObjStatement& s : obj.statements) {
    if (s.kind != ObjStatementKind::vertex || !every) continue;
    for_each_statement(obj, s, [&](const ObjLine& line) {
      if (!every) return;
      const std::optional<std::array<double, 3>> c = vertex_line_colour(line);
      every = c && std::all_of(c->begin(), c->end(), [](double x) { return x >= 0 && x <= 1; });
      if (every)
        colours.push_back({static_cast<float>((*c)[0]), static_cast<float>((*c)[1]), static_cast<float>((*c)[2])});
    });
  }
  if (!every || colours.size() != obj.mesh.vertex_count()) colours.clear();
  return colours;
}

// The name an `o` or `usemtl` statement gives: the rest of the line after its keyword, without blanks around.
std::string statement_name(std::string_view statement) {
  std::string_view name = statement.substr(std::min(statement.find_first_of(" \t"), statement.size()));
  while (!name.empty() && (name.front() == ' ' || name.front() == '\t')) name.remove_prefix(1);
  while (!name.empty() && (name.back() == ' ' || name.back() == '\t' || name.back() == '\r')) name.remove_suffix(1);
  return std::string(name);
}

// No objects: every element in one glTF mesh.
void clear_objects(MeshAttributes& a) {
  a.object_names.clear();
  a.face_objects.clear();
  a.segments.objects.clear();
  a.points.objects.clear();
}

// An `l` (its polyline as segments) or `p` statement's elements added to `a`, of the current material and
// object, coloured where the vertices are; false where it names no vertex (element_vertices).
bool add_loose_elements(const ObjDocument& obj, const ObjStatement& s, bool segments, std::size_t defined_before,
                        const std::vector<std::array<float, 3>>& colours, std::uint32_t material, std::uint32_t object,
                        MeshAttributes& a) {
  std::vector<Index> vertices;
  for_each_statement(obj, s, [&](const ObjLine& line) {
    vertices = element_vertices(line.content, defined_before, obj.mesh.vertex_count());
  });
  if (vertices.empty()) return false;
  LooseElements& elements = segments ? a.segments : a.points;
  const auto add = [&](std::initializer_list<Index> element) {
    for (const Index v : element) {
      elements.vertices.push_back(v);
      if (!colours.empty()) elements.colors.push_back({colours[v][0], colours[v][1], colours[v][2], 1});
    }
    elements.materials.push_back(material);
    elements.objects.push_back(object);
  };
  if (segments)
    for (std::size_t k = 0; k + 1 < vertices.size(); ++k) add({vertices[k], vertices[k + 1]});
  else
    for (const Index v : vertices) add({v});
  return true;
}

// OBJ: vt values per corner, vertex colours per corner, and per face the material of the last `usemtl` before
// it (one primitive each) and the object of the last `o` (one glTF mesh each, as Blender imports them); `l` and
// `p` as loose elements, the lines of those that name no vertex in `unread_elements`.
MeshAttributes obj_attributes(const ObjDocument& obj, std::vector<std::string>* unread_elements = nullptr) {
  MeshAttributes a;
  const std::vector<std::array<float, 3>> colours = obj_vertex_colours(obj);
  if (!colours.empty())
    for (const Index v : obj.mesh.face_indices) a.colors.push_back({colours[v][0], colours[v][1], colours[v][2], 1});
  std::vector<std::array<float, 2>> vt;
  std::map<std::string, std::uint32_t> material_index;
  std::uint32_t current = 0, current_object = 0;
  std::size_t defined = 0;  // v statements so far: what a negative index counts back from
  bool any_material = false;
  for (const ObjStatement& s : obj.statements) {
    const std::string_view text = obj.text.substr(s.begin, s.end - s.begin);
    if (s.kind == ObjStatementKind::vertex) {
      defined += s.count;
    } else if (s.kind == ObjStatementKind::other && (is_statement(text, "l") || is_statement(text, "p"))) {
      if (!add_loose_elements(obj, s, is_statement(text, "l"), defined, colours, current, current_object, a) &&
          unread_elements)
        unread_elements->push_back(std::to_string(s.line));
    } else if (s.kind == ObjStatementKind::texcoord) {
      for_each_statement(obj, s, [&](const ObjLine& line) {
        TextScanner scan(line.content.substr(2));
        double u = 0, v = 0;
        scan.read_double(u);
        scan.read_double(v);
        vt.push_back({static_cast<float>(u), static_cast<float>(v)});
      });
    } else if (s.kind == ObjStatementKind::other && is_statement(text, "usemtl")) {
      const std::string name = statement_name(text);
      const auto [it, added] = material_index.try_emplace(name, static_cast<std::uint32_t>(a.materials.size() + 1));
      if (added) {
        a.materials.emplace_back();
        a.materials.back().name = name;
      }
      current = it->second;
      any_material = true;
    } else if (s.kind == ObjStatementKind::other && is_statement(text, "o")) {
      a.object_names.push_back(statement_name(text));
      current_object = static_cast<std::uint32_t>(a.object_names.size());
    } else if (s.kind == ObjStatementKind::face) {
      a.face_materials.insert(a.face_materials.end(), s.count, current);
      a.face_objects.insert(a.face_objects.end(), s.count, current_object);
    }
  }
  if (a.object_names.empty()) {
    clear_objects(a);
  } else {
    a.object_names.insert(a.object_names.begin(), std::string());  // faces before any `o`: unnamed
  }
  if (any_material) {
    a.materials.emplace(a.materials.begin());
    a.materials.front().name = "default";  // faces before any usemtl
  } else {
    a.face_materials.clear();
    a.segments.materials.clear();
    a.points.materials.clear();
  }
  // Every corner with one, each finite as a float (glTF's type).
  const bool all_have_texcoords = std::all_of(obj.corner_texcoords.begin(), obj.corner_texcoords.end(), [&](Index t) {
    return t < vt.size() && std::isfinite(vt[t][0]) && std::isfinite(vt[t][1]);
  });
  if (!vt.empty() && !obj.corner_texcoords.empty() && all_have_texcoords)
    for (const Index t : obj.corner_texcoords) a.texcoords.push_back(vt[t]);
  return a;
}

// The vertex element's columns a conversion takes: texture coordinates (u v, s t, texture_u texture_v) and
// colours (red green blue [alpha], or r g b [a]); null where there is none.
struct PlyColumns {
  const PlyProperty *u = nullptr, *v = nullptr, *red = nullptr, *green = nullptr, *blue = nullptr, *alpha = nullptr;
};

PlyColumns ply_columns(const PlyDocument& ply) {
  const PlyElement* vertex = ply.find("vertex");
  if (!vertex) return {};
  const auto column = [&](std::initializer_list<const char*> names) -> const PlyProperty* {
    for (const char* name : names)
      if (const PlyProperty* p = vertex->find(name); p && !p->is_list && p->values.size() == vertex->count) return p;
    return nullptr;
  };
  return {column({"u", "s", "texture_u"}), column({"v", "t", "texture_v"}), column({"red", "r"}),
          column({"green", "g"}),          column({"blue", "b"}),           column({"alpha", "a"})};
}

// A PLY colour channel's value at vertex i in [0, 1]: 8- and 16-bit ones scaled, floats as they are.
float unit_colour(const PlyProperty* p, std::size_t i) {
  const double x = p->values[i];
  return static_cast<float>(p->type == PlyType::uint8 ? x / 255 : p->type == PlyType::uint16 ? x / 65535 : x);
}

// A PLY's red, green and blue per vertex, for an OBJ's v x y z r g b: empty unless every vertex has them in
// [0, 1].
std::vector<std::array<float, 3>> ply_vertex_colours(const PlyDocument& ply) {
  const PlyColumns c = ply_columns(ply);
  std::vector<std::array<float, 3>> colours;
  if (!c.red || !c.green || !c.blue) return colours;
  for (std::size_t i = 0; i < c.red->values.size(); ++i) {
    const std::array<float, 3> rgb{unit_colour(c.red, i), unit_colour(c.green, i), unit_colour(c.blue, i)};
    if (!std::all_of(rgb.begin(), rgb.end(), [](float x) { return x >= 0 && x <= 1; })) return {};
    colours.push_back(rgb);
  }
  return colours;
}

// PLY: texture coordinates and colours (8-bit, 16-bit or float) of the vertex element, per corner; each only
// where every corner has a finite one.
MeshAttributes ply_attributes(const PlyDocument& ply) {
  MeshAttributes a;
  const PlyColumns c = ply_columns(ply);
  const PlyElement* vertex = ply.find("vertex");
  if (!vertex) return a;
  for (const Index i : ply.mesh.face_indices) {
    if (i >= vertex->count) break;
    if (c.u && c.v) a.texcoords.push_back({static_cast<float>(c.u->values[i]), static_cast<float>(c.v->values[i])});
    if (c.red && c.green && c.blue)
      a.colors.push_back({unit_colour(c.red, i), unit_colour(c.green, i), unit_colour(c.blue, i),
                          c.alpha ? unit_colour(c.alpha, i) : 1});
  }
  const auto finite = [](const auto& values) {
    return std::all_of(values.begin(), values.end(), [](const auto& value) {
      return std::all_of(value.begin(), value.end(), [](float x) { return std::isfinite(x); });
    });
  };
  if (a.texcoords.size() != ply.mesh.corner_count() || !finite(a.texcoords)) a.texcoords.clear();
  if (a.colors.size() != ply.mesh.corner_count() || !finite(a.colors)) a.colors.clear();
  return a;
}

MeshAttributes attributes_of(const MeshFile& file) {
  if (const auto* obj = std::get_if<ObjDocument>(&file.document)) return obj_attributes(*obj);
  if (const auto* ply = std::get_if<PlyDocument>(&file.document)) return ply_attributes(*ply);
  return {};
}

}  // namespace

namespace {

// `items` joined by `separator`, the first eight only and a count of the rest: a warning stays one readable
// line however many there are (a PLY of Gaussian splats has some sixty properties, a hostile one millions).
std::string shortened_list(const std::vector<std::string>& items, const char* separator) {
  constexpr std::size_t shown = 8;
  std::string text;
  for (std::size_t i = 0; i < std::min(items.size(), shown); ++i) text += (i ? separator : "") + items[i];
  if (items.size() > shown) text += separator + std::string("and ") + std::to_string(items.size() - shown) + " more";
  return text;
}

// A line for WriteOptions::not_carried: "not converted to TARGET: the SOURCE's a, b".
void report_lacking(const WriteOptions& options, FileFormat target, FileFormat source, const std::string& lacking) {
  if (!options.not_carried || lacking.empty()) return;
  const auto shown = [](FileFormat f) {  // as the formats' own documents write their names
    constexpr const char* names[] = {"OBJ", "PLY", "OFF", "STL", "glTF", "GLB"};
    return std::string(names[static_cast<int>(f)]);
  };
  options.not_carried->push_back("not converted to " + shown(target) + ": the " + shown(source) + "'s " + lacking);
}

// What a conversion took of a PLY's vertex columns (ply_columns'): the texture coordinates, red green blue,
// alpha.
struct PlyTaken {
  bool texcoords = false, colours = false, alpha = false;
};

// The vertex properties and elements of a PLY beyond what a conversion keeps: positions, normals, face
// indices, and the columns it took.
std::string ply_extras_lost(const PlyDocument& ply, PlyTaken taken) {
  const PlyColumns c = ply_columns(ply);
  const auto taken_column = [&](const PlyProperty* p) {
    return (taken.texcoords && (p == c.u || p == c.v)) ||
           (taken.colours && (p == c.red || p == c.green || p == c.blue || (taken.alpha && p == c.alpha)));
  };
  std::vector<std::string> lost;
  for (const PlyElement& e : ply.elements)
    for (const PlyProperty& p : e.properties) {
      const bool kept = (e.name == "vertex" && (p.name == "x" || p.name == "y" || p.name == "z" || p.name == "nx" ||
                                                p.name == "ny" || p.name == "nz" || taken_column(&p))) ||
                        (e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index"));
      if (!kept) lost.push_back(e.name + " " + p.name);
    }
  return shortened_list(lost, ", ");
}

// What an OBJ carries that a PLY or glTF made from it does not: vertex colours where the conversion did not
// take them (`colours_taken`: not on every vertex, or outside [0, 1]; seen on the first line of each run of
// v), groups, and objects, lines and points where the conversion did not take them (`to_gltf`: it does).
std::string obj_extras_lost(const ObjDocument& obj, bool colours_taken, bool to_gltf) {
  bool colours = false, lines = false, points = false, groups = false, objects = false;
  for (const ObjStatement& s : obj.statements) {
    const std::string_view text = obj.text.substr(s.begin, s.end - s.begin);
    if (s.kind == ObjStatementKind::vertex && !colours) {
      for_each_statement(obj, s, [&](const ObjLine& line) {
        if (line.line == s.line) colours = vertex_line_colour(line).has_value();  // the run's first only
      });
    } else if (s.kind == ObjStatementKind::other) {
      lines = lines || is_statement(text, "l");
      points = points || is_statement(text, "p");
      groups = groups || is_statement(text, "g");
      objects = objects || is_statement(text, "o");
    }
  }
  std::string lost;
  const auto lose = [&](bool present, const char* what) {
    if (present) lost += (lost.empty() ? "" : ", ") + std::string(what);
  };
  lose(colours && !colours_taken, "vertex colours (not on every vertex, or outside [0, 1])");
  lose(lines && !to_gltf, "lines");
  lose(points && !to_gltf, "points");
  lose(objects && groups && !to_gltf, "objects and groups");
  lose(objects && !groups && !to_gltf, "objects");
  lose(groups && (!objects || to_gltf), "groups");
  return lost;
}

// Where a texture an .mtl names cannot go into a glTF: "" when it can.
std::string texture_problem(const std::string& path, const ObjDocument& obj, const MeshAttributes& a) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(std::filesystem::path(obj.directory) / path, ec)) return ": not found";
  if (gltf_image_mime_type(path).empty()) return ": glTF's core takes PNG and JPEG";
  if (a.texcoords.empty()) return ": the faces have no texture coordinates";
  return "";
}

// The properties of `a`'s materials (named by the OBJ's usemtl) from the OBJ's libraries, their textures'
// paths rebased to `target_directory`; returns what of the materials does not reach a glTF: statements not
// read, materials no library defines (as Blender does, they get the defaults of a newmtl), libraries not
// read, textures left out.
std::string add_material_properties(const ObjDocument& obj, MeshAttributes& a, const std::string& target_directory) {
  if (a.materials.empty()) return {};
  const MaterialLibrary library = read_obj_materials(obj);
  std::map<std::string_view, const Material*> defined;
  for (const Material& m : library.materials) defined.emplace(m.name, &m);
  std::vector<std::string> undefined, textures;
  for (std::size_t m = 0; m < a.materials.size(); ++m) {
    const std::string name = a.materials[m].name;
    const auto found = defined.find(name);
    if (found == defined.end() && m > 0) undefined.push_back(name);  // 0: faces before any usemtl
    a.materials[m] = found == defined.end() ? mtl_default_material(name) : *found->second;
    std::string& texture = a.materials[m].base_color_texture;
    if (texture.empty()) continue;
    if (const std::string problem = texture_problem(texture, obj, a); !problem.empty()) {
      textures.push_back(texture + problem);
      texture.clear();
    } else if (!target_directory.empty()) {
      texture = detail::rebased_reference(texture, obj.directory, target_directory);
    }
  }
  std::string lost;
  const auto list = [&](const char* what, const std::vector<std::string>& items, const char* separator) {
    if (items.empty()) return;
    lost += (lost.empty() ? "" : ", ") + std::string(what) + " (" + shortened_list(items, separator) + ")";
  };
  list("material statements", library.ignored, " ");
  list("definitions of materials", undefined, ", ");
  list("base colour textures", textures, "; ");
  list("material libraries", library.problems, "; ");
  return lost;
}

// The objects of `a` merged into one mesh where keeping them apart would make more primitives than a new glTF
// holds (max_new_gltf_primitives); returns what that leaves out, or empty.
std::string merge_objects_beyond_budget(MeshAttributes& a, std::size_t faces) {
  if (a.object_names.empty() || new_gltf_primitive_count(a, faces) <= max_new_gltf_primitives) return {};
  clear_objects(a);
  return "objects (more objects and materials than a glTF written here holds, " +
         std::to_string(max_new_gltf_primitives) + " primitives: one mesh)";
}

void write_as_obj(const MeshFile& file, const NormalsAttribute& normals, const WriteOptions& options, std::string& out,
                  const Drain& drain) {
  if (const auto* obj = std::get_if<ObjDocument>(&file.document))
    return write_obj(*obj, normals, out, drain, options.target_directory);
  if (const auto* gltf = std::get_if<GltfDocument>(&file.document)) {
    const detail::GltfAsObj converted = detail::gltf_as_obj(*gltf, normals, options.material_library);
    std::string lost = gltf_features_lost(*gltf);
    lost += (lost.empty() || converted.colours_lost.empty() ? "" : ", ") + converted.colours_lost;
    report_lacking(options, FileFormat::obj, file.format, lost);
    return write_obj(converted.document, converted.normals, out, drain);
  }
  ObjExtras extras;
  if (const auto* ply = std::get_if<PlyDocument>(&file.document)) {
    // A PLY's float x y z are printed as the floats they are: "0.2", not "0.20000000298023224" (the same
    // float, in half the bytes); double ones as doubles, which they may need.
    const PlyElement* vertex = ply->find("vertex");
    const PlyProperty* x = vertex ? vertex->find("x") : nullptr;
    extras.float_positions = x && x->type == PlyType::float32;
    extras.corner_texcoords = ply_attributes(*ply).texcoords;
    extras.vertex_colours = ply_vertex_colours(*ply);
    report_lacking(options, FileFormat::obj, file.format,
                   ply_extras_lost(*ply, {!extras.corner_texcoords.empty(), !extras.vertex_colours.empty()}));
  }
  return write_obj(make_obj_document(file.mesh(), extras), normals, out, drain);
}

// Per-vertex colours as the vertex element's 8-bit red, green and blue (as scanners and MeshLab write them),
// and alpha where one is below 1; nothing for none. Clamped to [0, 1] first.
void add_colours(PlyDocument& document, const std::vector<std::array<double, 4>>& colours) {
  if (colours.empty()) return;
  const bool alpha = std::any_of(colours.begin(), colours.end(), [](const auto& c) { return c[3] < 1; });
  PlyElement* vertex = document.find("vertex");
  for (std::size_t k = 0; k < (alpha ? 4u : 3u); ++k) {
    PlyProperty channel;
    channel.name = std::array{"red", "green", "blue", "alpha"}[k];
    channel.type = PlyType::uint8;
    channel.values.reserve(colours.size());
    for (const auto& c : colours) channel.values.push_back(std::round(std::clamp(c[k], 0.0, 1.0) * 255.0));
    vertex->properties.push_back(std::move(channel));
  }
}

// glTF's per-vertex TEXCOORD_0 as the vertex element's float s and t (as Blender writes them), v flipped to
// upwards as a PLY's run.
void add_texcoords(PlyDocument& document, const std::vector<std::array<double, 2>>& texcoords) {
  if (texcoords.empty()) return;
  PlyElement* vertex = document.find("vertex");
  for (std::size_t k = 0; k < 2; ++k) {
    PlyProperty channel;
    channel.name = k == 0 ? "s" : "t";
    channel.type = PlyType::float32;
    channel.values.reserve(texcoords.size());
    for (const auto& uv : texcoords)
      channel.values.push_back(static_cast<double>(static_cast<float>(k == 0 ? uv[0] : 1 - uv[1])));
    vertex->properties.push_back(std::move(channel));
  }
}

void write_as_ply(const MeshFile& file, const NormalsAttribute& normals, const WriteOptions& options, std::string& out,
                  const Drain& drain) {
  if (const auto* ply = std::get_if<PlyDocument>(&file.document))
    return write_ply(*ply, normals, out, options.ply_encoding, drain, options.normal_errors);
  const MeshAttributes a = attributes_of(file);
  std::string lacking;
  const auto lack = [&](bool present, const char* what) {
    if (present) lacking += (lacking.empty() ? "" : ", ") + std::string(what);
  };
  lack(!a.texcoords.empty(), "texture coordinates");
  lack(!a.materials.empty(), "materials");
  PlyDocument document = make_ply_document(file.mesh());
  if (const auto* obj = std::get_if<ObjDocument>(&file.document)) {
    const std::vector<std::array<float, 3>> colours = obj_vertex_colours(*obj);
    std::vector<std::array<double, 4>> opaque;
    for (const auto& c : colours) opaque.push_back({c[0], c[1], c[2], 1});
    add_colours(document, opaque);
    const std::string lost = obj_extras_lost(*obj, !colours.empty(), false);
    lack(!lost.empty(), lost.c_str());
  }
  if (const auto* gltf = std::get_if<GltfDocument>(&file.document)) {
    add_colours(document, gltf->colours);
    add_texcoords(document, gltf->texcoords);  // a glTF vertex has one: no split needed, unlike OBJ's vt
    const std::string lost = gltf_features_lost(*gltf);
    lack(!lost.empty(), lost.c_str());
    lack(!gltf->loose.empty(), "points and lines");
    lack(!gltf->materials.empty(), "materials");
  }
  report_lacking(options, FileFormat::ply, file.format, lacking);
  return write_ply(document, normals, out, options.ply_encoding, drain, options.normal_errors);
}

// A glTF made from an OBJ or PLY, with what of the source it does not carry reported.
void write_as_new_gltf(const MeshFile& file, FileFormat format, const NormalsAttribute& normals,
                       const WriteOptions& options, std::string& out) {
  std::vector<std::string> unread_elements;  // lines of `l` and `p` statements naming no vertex
  const auto* obj = std::get_if<ObjDocument>(&file.document);
  MeshAttributes attributes = obj ? obj_attributes(*obj, &unread_elements) : attributes_of(file);
  if (const auto* ply = std::get_if<PlyDocument>(&file.document))
    report_lacking(options, format, file.format,
                   ply_extras_lost(*ply, {!attributes.texcoords.empty(), !attributes.colors.empty(), true}));
  if (obj) {
    std::vector<std::string> lost{obj_extras_lost(*obj, !attributes.colors.empty(), true)};
    if (!unread_elements.empty())
      lost.push_back("lines and points naming no vertex (lines " + shortened_list(unread_elements, ", ") + ")");
    lost.push_back(add_material_properties(*obj, attributes, options.target_directory));
    lost.push_back(merge_objects_beyond_budget(attributes, file.mesh().face_count()));
    std::erase(lost, std::string());
    report_lacking(options, format, file.format, shortened_list(lost, ", "));  // four at most
  }
  write_new_gltf(file.mesh(), normals, attributes, format == FileFormat::glb, out, options.normal_errors);
}

}  // namespace

void write_mesh(const MeshFile& file, FileFormat format, const NormalsAttribute& normals, const WriteOptions& options,
                std::string& out, const Drain& drain) {
  if (!options.normal_errors.empty() && !can_write_normal_errors(format))
    throw IoError("", 0, -1,
                  std::string(to_string(format)) +
                      " cannot carry a value per vertex beside the normal: write the error estimates to .ply "
                      "(normal_error) or .gltf/.glb (_NORMAL_ERROR)");
  switch (format) {
    case FileFormat::obj: return write_as_obj(file, normals, options, out, drain);
    case FileFormat::ply: return write_as_ply(file, normals, options, out, drain);
    case FileFormat::gltf:
    case FileFormat::glb:
      if (const auto* gltf = std::get_if<GltfDocument>(&file.document))
        return write_gltf(*gltf, normals, {format == FileFormat::glb, options.target_directory, options.normal_errors},
                          out);
      return write_as_new_gltf(file, format, normals, options, out);
    case FileFormat::off:
    case FileFormat::stl: break;
  }
  throw IoError("", 0, -1, cannot_write_normals_message(format));
}

void write_mesh_file(const std::string& path, const MeshFile& file, FileFormat format, const NormalsAttribute& normals,
                     const WriteOptions& options) {
  if (!can_write_normals(format)) throw IoError(path, 0, -1, cannot_write_normals_message(format));
  WriteOptions here = options;
  const std::filesystem::path output(path);
  if (here.target_directory.empty() && path != "-") {
    const std::filesystem::path folder = output.parent_path();
    here.target_directory = (folder.empty() ? std::filesystem::path(".") : folder).string();
  }
  // An OBJ from a glTF: its materials in a library beside it, named after it.
  const auto* gltf = std::get_if<GltfDocument>(&file.document);
  const bool library = format == FileFormat::obj && gltf && !gltf->materials.empty() && path != "-";
  if (library && here.material_library.empty()) here.material_library = output.stem().string() + ".mtl";
  try {
    if (library)
      write_file_atomically(
          (output.parent_path() / here.material_library).string(),
          [&](std::string& out, const Drain&) { out += detail::gltf_material_library(*gltf, here.target_directory); });
    write_file_atomically(
        path, [&](std::string& out, const Drain& drain) { write_mesh(file, format, normals, here, out, drain); });
  } catch (const IoError& e) {
    if (!e.path().empty()) throw;
    throw IoError(path, 0, -1, e.description());  // a writer's error: it names the output
  } catch (const GltfWriteError& e) {
    throw IoError(path, 0, -1, e.what());
  }
}

}  // namespace normals::io
