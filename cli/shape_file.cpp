#include "shape_file.h"

#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "normals/io/file_io.h"

namespace normals::cli {
namespace {

using implicit::ImplicitNode;
using implicit::NodeKind;
using nlohmann::json;

struct Parser {
  std::string file;

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw std::invalid_argument(file + ": " + path + ": " + what);
  }

  double number(const json& object, const std::string& key, const std::string& path, std::optional<double> fallback) {
    const auto it = object.find(key);
    if (it == object.end()) {
      if (!fallback) fail(path, "needs '" + key + "'");
      return *fallback;
    }
    if (!it->is_number() || !std::isfinite(it->get<double>())) fail(path + "." + key, "expected a finite number");
    return it->get<double>();
  }

  Vec3d vector(const json& object, const std::string& key, const std::string& path, Vec3d fallback) {
    const auto it = object.find(key);
    if (it == object.end()) return fallback;
    if (!it->is_array() || it->size() != 3) fail(path + "." + key, "expected an array of 3 numbers");
    Vec3d v;
    for (int i = 0; i < 3; ++i) {
      if (!(*it)[i].is_number()) fail(path + "." + key, "expected an array of 3 numbers");
      v[i] = (*it)[i].get<double>();
    }
    return v;
  }

  double positive(const json& object, const std::string& key, const std::string& path, std::optional<double> fallback) {
    const double v = number(object, key, path, fallback);
    if (!(v > 0)) fail(path + "." + key, "must be positive");
    return v;
  }

  ImplicitNode node(const json& value, const std::string& path) {
    if (!value.is_object() || value.size() != 1) fail(path, "expected an object with one key: the shape's kind");
    const std::string kind = value.begin().key();
    const json& body = value.begin().value();
    const std::string here = path + "." + kind;
    static const std::map<std::string, NodeKind> operations = {{"union", NodeKind::unite},
                                                               {"intersection", NodeKind::intersect},
                                                               {"difference", NodeKind::subtract},
                                                               {"smooth_union", NodeKind::smooth_unite},
                                                               {"smooth_intersection", NodeKind::smooth_intersect},
                                                               {"smooth_difference", NodeKind::smooth_subtract}};
    if (const auto op = operations.find(kind); op != operations.end()) {
      const bool smooth = kind.starts_with("smooth_");
      ImplicitNode n{op->second, {}, {}};
      const json* shapes = &body;
      if (smooth) {
        if (!body.is_object()) fail(here, "expected {\"k\": radius, \"shapes\": [...]}");
        n.parameters = {positive(body, "k", here, std::nullopt)};
        if (!body.contains("shapes")) fail(here, "needs 'shapes'");
        shapes = &body["shapes"];
      }
      if (!shapes->is_array() || shapes->size() < 2) fail(here, "expected an array of at least two shapes");
      if ((kind == "difference" || smooth) && shapes->size() != 2) fail(here, "takes exactly two shapes");
      for (std::size_t i = 0; i < shapes->size(); ++i)
        n.children.push_back(node((*shapes)[i], here + "[" + std::to_string(i) + "]"));
      return n;
    }
    if (!body.is_object()) fail(here, "expected an object of parameters");
    if (kind == "transform") {
      if (!body.contains("shape")) fail(here, "needs 'shape'");
      const Vec3d t = vector(body, "translate", here, {});
      const Vec3d axis = normalized_or_zero(vector(body, "rotate_axis", here, {0, 0, 1}));
      const double angle = number(body, "rotate_degrees", here, 0.0) * std::numbers::pi / 180;
      Vec3d s{1, 1, 1};
      if (body.contains("scale")) {
        if (body["scale"].is_number())
          s = Vec3d{1, 1, 1} * body["scale"].get<double>();
        else
          s = vector(body, "scale", here, s);
      }
      if (!(s.x > 0 && s.y > 0 && s.z > 0)) fail(here + ".scale", "must be positive");
      if (axis == Vec3d{}) fail(here + ".rotate_axis", "must not be zero");
      const double c = std::cos(angle), sn = std::sin(angle), k = 1 - c;
      const Vec3d a = axis;
      // Columns of the rotation (Rodrigues), as glRotate builds it.
      return {NodeKind::transform,
              {t.x, t.y, t.z, a.x * a.x * k + c, a.y * a.x * k + a.z * sn, a.z * a.x * k - a.y * sn,
               a.x * a.y * k - a.z * sn, a.y * a.y * k + c, a.z * a.y * k + a.x * sn, a.x * a.z * k + a.y * sn,
               a.y * a.z * k - a.x * sn, a.z * a.z * k + c, s.x, s.y, s.z},
              {node(body["shape"], here + ".shape")}};
    }
    if (kind == "sphere") return {NodeKind::sphere, {positive(body, "r", here, 1.0)}, {}};
    if (kind == "box")
      return {NodeKind::box,
              {positive(body, "a", here, 1.0), positive(body, "b", here, 1.0), positive(body, "c", here, 1.0)},
              {}};
    if (kind == "rounded_box")
      return {NodeKind::rounded_box,
              {positive(body, "a", here, 1.0), positive(body, "b", here, 1.0), positive(body, "c", here, 1.0),
               positive(body, "radius", here, 0.1)},
              {}};
    if (kind == "torus") return {NodeKind::torus, {positive(body, "R", here, 1.0), positive(body, "r", here, 0.4)}, {}};
    if (kind == "capsule")
      return {NodeKind::capsule, {positive(body, "r", here, 0.4), positive(body, "length", here, 1.0)}, {}};
    if (kind == "cylinder")
      return {NodeKind::cylinder, {positive(body, "r", here, 0.5), positive(body, "h", here, 1.0)}, {}};
    if (kind == "plane") {
      const Vec3d n = normalized_or_zero(vector(body, "normal", here, {0, 0, 1}));
      if (n == Vec3d{}) fail(here + ".normal", "must not be zero");
      return {NodeKind::plane, {n.x, n.y, n.z, number(body, "offset", here, 0.0)}, {}};
    }
    if (kind == "tanglecube") return {NodeKind::tanglecube, {positive(body, "size", here, 0.4)}, {}};
    if (kind == "double_cone") return {NodeKind::double_cone, {positive(body, "angle", here, 30.0)}, {}};
    fail(here, "unknown shape kind '" + kind + "'");
  }
};

}  // namespace

implicit::ImplicitShape read_shape_file(const std::string& path) {
  json document;
  try {
    document = json::parse(io::read_file(path), nullptr, true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(path + ": not JSON: " + e.what());
  }
  Parser parser{path};
  return implicit::ImplicitShape(parser.node(document, "shape"));
}

}  // namespace normals::cli
