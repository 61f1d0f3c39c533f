#include "json_reader.h"

#include <cmath>
#include <cstdio>

namespace normals::io::detail {
namespace {

std::string format(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

}  // namespace

json parse_json(const std::string& text, const std::string& file) {
  // The callback sees every value as it opens: deep nesting is refused at the first level too many, before
  // the parser's stack or the document grows with it.
  const json::parser_callback_t limit_depth = [&](int depth, json::parse_event_t event, json&) {
    if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) &&
        depth >= json_depth_limit)
      throw IoError(file, 0, -1, "nested deeper than " + std::to_string(json_depth_limit) + " levels");
    return true;
  };
  // A UTF-8 byte-order mark is not JSON's, but some editors write one.
  const std::string_view body =
      std::string_view(text).starts_with("\xEF\xBB\xBF") ? std::string_view(text).substr(3) : std::string_view(text);
  try {
    return json::parse(body, limit_depth, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const json::exception& e) {
    // nlohmann's text begins with its exception's class ("[json.exception.parse_error.101] "): keep the words.
    std::string what = e.what();
    if (const std::size_t end = what.find("] "); what.starts_with("[json.exception.") && end != std::string::npos)
      what = what.substr(end + 2);
    throw IoError(file, 0, -1, "not JSON: " + what);
  }
}

JsonReader::JsonReader(const std::string& file, const json& value, std::string path)
    : file_(file), value_(value), path_(std::move(path)) {
  if (!value.is_object()) fail(path_.empty() ? "document" : path_, "expected an object");
}

void JsonReader::done() const {
  for (const auto& [key, _] : value_.items())
    if (!seen_.count(key)) fail(field(key), "unknown field");
}

void JsonReader::fail(const std::string& path, const std::string& what) const {
  throw IoError(file_, 0, -1, path + ": " + what);
}

const json* JsonReader::find(const std::string& key) {
  seen_.insert(key);
  const auto it = value_.find(key);
  return it == value_.end() ? nullptr : &*it;
}

void JsonReader::number(const std::string& key, double& out, double low, double high) {
  const json* v = find(key);
  if (!v) return;
  if (!v->is_number()) fail(field(key), "expected a number");
  const double x = v->get<double>();
  if (!(x >= low && x <= high)) fail(field(key), "must lie in [" + format(low) + ", " + format(high) + "]");
  out = x;
}

void JsonReader::positive(const std::string& key, double& out) {
  const json* v = find(key);
  if (!v) return;
  if (!v->is_number()) fail(field(key), "expected a number");
  const double x = v->get<double>();
  if (!(x > 0)) fail(field(key), "must be positive");
  if (!std::isfinite(x)) fail(field(key), "must be finite");
  out = x;
}

void JsonReader::integer(const std::string& key, int& out, int low, int high) {
  const json* v = find(key);
  if (!v) return;
  if (!v->is_number_integer()) fail(field(key), "expected a whole number");
  const auto x = v->get<long long>();
  if (x < low || x > high) fail(field(key), "must lie in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
  out = static_cast<int>(x);
}

void JsonReader::boolean(const std::string& key, bool& out) {
  const json* v = find(key);
  if (!v) return;
  if (!v->is_boolean()) fail(field(key), "expected true or false");
  out = v->get<bool>();
}

void JsonReader::text(const std::string& key, std::string& out) {
  const json* v = find(key);
  if (!v) return;
  if (!v->is_string()) fail(field(key), "expected a string");
  out = v->get<std::string>();
}

void JsonReader::read_numbers(const std::string& key, double* out, std::size_t at_least, std::size_t at_most) {
  const json* v = find(key);
  if (!v) return;
  if (!v->is_array() || v->size() < at_least || v->size() > at_most)
    fail(field(key), at_least == at_most ? "expected an array of " + std::to_string(at_most) + " numbers"
                                         : "expected an array of " + std::to_string(at_least) + " to " +
                                               std::to_string(at_most) + " numbers");
  for (std::size_t i = 0; i < v->size(); ++i) {
    const std::string element = field(key) + "[" + std::to_string(i) + "]";
    if (!(*v)[i].is_number()) fail(element, "expected a number");
    out[i] = (*v)[i].get<double>();
    if (!std::isfinite(out[i])) fail(element, "must be finite");
  }
}

void JsonReader::vector(const std::string& key, Vec3d& out) {
  std::array<double, 3> a{out.x, out.y, out.z};
  numbers(key, a);
  out = {a[0], a[1], a[2]};
}

void JsonReader::color(const std::string& key, std::array<double, 4>& out) {
  numbers(key, out, 3);
  for (std::size_t i = 0; i < 4; ++i)
    if (out[i] < 0) fail(field(key) + "[" + std::to_string(i) + "]", "colours cannot be negative");
}

}  // namespace normals::io::detail
