#include "normals/io/mtl.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "confined_file.h"
#include "normals/io/text_scanner.h"
#include "relative_reference.h"

namespace normals::io {
namespace {

// Blender's OBJ importer's reading of the specular exponent as a roughness (Ns 0 .. 1000 -> 1 .. 0), and back.
double roughness_of_exponent(double ns) {
  return 1 - std::sqrt(std::clamp(ns, 0.0, 1000.0) / 1000);
}
double exponent_of_roughness(double roughness) {
  return 1000 * (1 - roughness) * (1 - roughness);
}

// `text` without blanks at its end (a carriage return too: one before a line feed ends the line anyway).
std::string without_trailing_blanks(std::string_view text) {
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) text.remove_suffix(1);
  return std::string(text);
}

// map_Kd's options and how many numbers each takes at most (-o, -s and -t take one to three).
int option_arguments(std::string_view option) {
  for (const std::string_view one :
       {"-blendu", "-blendv", "-bm", "-boost", "-cc", "-clamp", "-imfchan", "-texres", "-type"})
    if (option == one) return 1;
  if (option == "-mm") return 2;
  if (option == "-o" || option == "-s" || option == "-t") return 3;
  return -1;
}

// The file name of a map statement's arguments, after its options: the rest of the line, which may hold spaces.
std::string map_file(std::string_view arguments) {
  TextScanner scan(arguments);
  for (;;) {
    scan.skip_blanks();
    const std::size_t at = scan.position();
    const std::string_view word = scan.token();
    const int count = option_arguments(word);
    if (count < 0) {
      scan.seek(at);
      break;
    }
    double number = 0;
    if (count == 3) {
      for (int i = 0; i < 3 && scan.read_double(number); ++i) {
      }
    } else {
      for (int i = 0; i < count; ++i) scan.token();
    }
  }
  std::string file = without_trailing_blanks(scan.rest_of_line());
  std::replace(file.begin(), file.end(), '\\', '/');
  if (file.starts_with("./-")) file.erase(0, 2);  // how mtl_text writes a name that would read as an option
  return file;
}

// Reads `count` finite numbers; false when there are fewer (an optional second and third take the first's
// value, as the .mtl format allows for colours: "Kd 0.5" is grey).
bool read_numbers(TextScanner& scan, double* out, int count) {
  int got = 0;
  while (got < count && scan.read_double(out[got]) && std::isfinite(out[got])) ++got;
  if (got == 0 || (got < count && !scan.at_line_end())) return false;
  for (int i = got; i < count; ++i) out[i] = out[0];
  return scan.at_line_end();
}

struct Statement {
  std::string_view keyword;
  std::string_view arguments;
};

// Applies one statement to `m`; false when its arguments are not what it takes.
bool apply(const Statement& s, Material& m, bool& roughness_given) {
  TextScanner scan(s.arguments);
  double v[3] = {0, 0, 0};
  const auto unit = [](double x) { return std::clamp(x, 0.0, 1.0); };
  if (s.keyword == "Kd" || s.keyword == "Ke") {
    if (!read_numbers(scan, v, 3)) return false;
    double* target = s.keyword == "Kd" ? m.base_color.data() : m.emissive.data();
    for (int i = 0; i < 3; ++i) target[i] = unit(v[i]);
  } else if (s.keyword == "d" || s.keyword == "Tr") {
    // "d -halo f" dissolves by angle: its f is still the opacity facing the viewer.
    scan.skip_blanks();
    const std::size_t at = scan.position();
    if (scan.token() != "-halo") scan.seek(at);
    if (!read_numbers(scan, v, 1)) return false;
    m.base_color[3] = s.keyword == "d" ? unit(v[0]) : 1 - unit(v[0]);
  } else if (s.keyword == "Ns") {
    if (!read_numbers(scan, v, 1)) return false;
    if (!roughness_given) m.roughness = roughness_of_exponent(v[0]);
  } else if (s.keyword == "Pr" || s.keyword == "Pm") {
    if (!read_numbers(scan, v, 1)) return false;
    (s.keyword == "Pr" ? m.roughness : m.metallic) = unit(v[0]);
    roughness_given = roughness_given || s.keyword == "Pr";
  } else if (s.keyword == "map_Kd") {
    m.base_color_texture = map_file(s.arguments);
    if (m.base_color_texture.empty()) return false;
  }
  return true;
}

bool is_read(std::string_view keyword) {
  for (const std::string_view k : {"newmtl", "Kd", "Ke", "d", "Tr", "Ns", "Pr", "Pm", "map_Kd"})
    if (keyword == k) return true;
  return false;
}

}  // namespace

Material mtl_default_material(std::string name) {
  Material m;
  m.name = std::move(name);
  m.base_color = {0.8, 0.8, 0.8, 1};
  m.metallic = 0;
  m.roughness = roughness_of_exponent(0);
  return m;
}

MaterialLibrary parse_mtl(std::string_view text, const std::string& name) {
  MaterialLibrary library;
  std::set<std::string> ignored, defined;
  std::optional<Material> current;  // the material being defined; none before the first newmtl
  bool roughness_given = false;
  bool keep = false;  // not a repeat of a name defined before
  const auto finish = [&] {
    if (current && keep) library.materials.push_back(std::move(*current));
    current.reset();
  };
  TextScanner scan(text);
  for (std::uint32_t line = 1; !scan.at_end(); ++line) {
    const std::string_view content = scan.rest_of_line();
    TextScanner words(content);
    words.skip_blanks();
    const std::string_view keyword = words.token();
    if (keyword.empty() || keyword.front() == '#') continue;
    words.skip_blanks();
    const std::string_view arguments = content.substr(words.position());
    if (keyword == "newmtl") {
      finish();
      std::string material = without_trailing_blanks(arguments);
      keep = defined.insert(material).second;
      current = mtl_default_material(std::move(material));
      roughness_given = false;
    } else if (!is_read(keyword)) {
      ignored.insert(std::string(keyword));
    } else if (!current || !apply({keyword, arguments}, *current, roughness_given)) {
      library.problems.push_back(name + " line " + std::to_string(line) + ": " + std::string(keyword) +
                                 (current ? " without the values it takes" : " before any newmtl"));
    }
  }
  finish();
  library.ignored.assign(ignored.begin(), ignored.end());
  return library;
}

MaterialLibrary read_obj_materials(const ObjDocument& obj) {
  namespace fs = std::filesystem;
  MaterialLibrary all;
  std::set<std::string> ignored, names;
  std::set<fs::path> read_already;
  std::error_code ec;
  const fs::path folder = fs::weakly_canonical(fs::absolute(obj.directory.empty() ? "." : obj.directory, ec), ec);
  for (const ObjStatement& s : obj.statements) {
    const std::string_view text = obj.text.substr(s.begin, s.end - s.begin);
    if (s.kind != ObjStatementKind::other || !is_mtllib(text)) continue;
    for (const std::string& library : mtllib_names(text, obj.directory)) {
      const std::optional<fs::path> path = detail::file_inside(folder, folder / library);
      if (path && !read_already.insert(*path).second) continue;  // a file named again: read once, however often
      const std::optional<std::vector<unsigned char>> bytes = path ? detail::regular_file_content(*path) : std::nullopt;
      if (!bytes) {
        all.problems.push_back(library + " (OBJ line " + std::to_string(s.line) +
                               "): " + (path ? "unreadable" : "not a file in the OBJ's folder"));
        continue;
      }
      MaterialLibrary read =
          parse_mtl(std::string_view(reinterpret_cast<const char*>(bytes->data()), bytes->size()), library);
      const std::string library_folder = fs::path(library).parent_path().string();
      for (Material& m : read.materials) {
        if (!names.insert(m.name).second) continue;  // the first library's definition, as in one library
        if (!m.base_color_texture.empty() && !library_folder.empty())
          m.base_color_texture = (fs::path(library_folder) / m.base_color_texture).lexically_normal().string();
        all.materials.push_back(std::move(m));
      }
      ignored.insert(read.ignored.begin(), read.ignored.end());
      all.problems.insert(all.problems.end(), read.problems.begin(), read.problems.end());
    }
  }
  all.ignored.assign(ignored.begin(), ignored.end());
  return all;
}

std::string mtl_text(std::span<const Material> materials) {
  std::string text;
  const auto numbers = [&](const char* keyword, std::span<const double> values) {
    text += keyword;
    for (const double x : values) {
      text += ' ';
      append_number(text, x);
    }
    text += '\n';
  };
  for (const Material& m : materials) {
    text += "newmtl " + m.name + "\n";
    numbers("Kd", std::span(m.base_color).first(3));
    numbers("d", std::span(m.base_color).subspan(3));
    const double ns = exponent_of_roughness(m.roughness);
    numbers("Ns", std::span(&ns, 1));
    numbers("Pr", std::span(&m.roughness, 1));
    numbers("Pm", std::span(&m.metallic, 1));
    if (m.emissive != std::array<double, 3>{0, 0, 0}) numbers("Ke", m.emissive);
    if (!m.base_color_texture.empty())
      text += "map_Kd " + std::string(m.base_color_texture.starts_with('-') ? "./" : "") + m.base_color_texture + "\n";
  }
  return text;
}

}  // namespace normals::io
