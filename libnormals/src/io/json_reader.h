// The one way this project reads its own JSON files (scenes, implicit shapes): parsed with a depth limit, then
// read field by field with every error naming the file and the field ("FILE: lights[0].position: expected an
// array of 4 numbers"), and unknown fields refused (a misspelt one would otherwise be silently ignored).
// Internal to the libraries (normals_io, normals_shading): no installed header exposes nlohmann::json.
#pragma once

#include <array>
#include <initializer_list>
#include <set>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "normals/io/io_error.h"
#include "normals/vec3.h"

namespace normals::io::detail {

using nlohmann::json;

// Deeper nesting than any scene or shape needs; a file nested deeper is refused before it costs anything.
inline constexpr int json_depth_limit = 200;

// Parses text (comments allowed) from `file`. Throws IoError("FILE: not JSON: ...") or, past the depth
// limit, IoError("FILE: nested deeper than 200 levels").
json parse_json(const std::string& text, const std::string& file);

// Reads the fields of one JSON object. Throws IoError(file, 0, -1, "path.to.field: what").
class JsonReader {
 public:
  JsonReader(const std::string& file, const json& value, std::string path);
  // Refuses the fields nobody asked for: call it once every field is read. (Not the destructor's job: a
  // destructor that throws while a function returns leaks the returned value with GCC 12 and clang 14.)
  void done() const;
  JsonReader(const JsonReader&) = delete;
  JsonReader& operator=(const JsonReader&) = delete;

  [[noreturn]] void fail(const std::string& path, const std::string& what) const;
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  // The field, or nullptr; either way it counts as known.
  const json* find(const std::string& key);

  // Each reads the field into `out` when present (out keeps its value otherwise), checking its type and range.
  void number(const std::string& key, double& out, double low, double high);
  void positive(const std::string& key, double& out);  // > 0 and finite
  void integer(const std::string& key, int& out, int low, int high);
  void boolean(const std::string& key, bool& out);
  void text(const std::string& key, std::string& out);
  template <std::size_t n>
  void numbers(const std::string& key, std::array<double, n>& out, std::size_t at_least = n);
  void vector(const std::string& key, Vec3d& out);
  void color(const std::string& key, std::array<double, 4>& out);  // 3 or 4 non-negative numbers
  template <class Enum>
  void choice(const std::string& key, Enum& out, std::initializer_list<std::pair<const char*, Enum>> options);

  const json& value() const { return value_; }
  const std::string& file() const { return file_; }

 private:
  void read_numbers(const std::string& key, double* out, std::size_t at_least, std::size_t at_most);

  const std::string& file_;
  const json& value_;
  std::string path_;
  std::set<std::string> seen_;
};

template <std::size_t n>
void JsonReader::numbers(const std::string& key, std::array<double, n>& out, std::size_t at_least) {
  read_numbers(key, out.data(), at_least, n);
}

template <class Enum>
void JsonReader::choice(const std::string& key, Enum& out,
                        std::initializer_list<std::pair<const char*, Enum>> options) {
  const json* v = find(key);
  if (!v) return;
  std::string names;
  for (const auto& [name, value] : options) {
    names += (names.empty() ? "" : ", ") + std::string(name);
    if (v->is_string() && v->get<std::string>() == name) {
      out = value;
      return;
    }
  }
  fail(field(key), "expected one of " + names);
}

}  // namespace normals::io::detail
