#include "normals/io/shape_file.h"

#include <cmath>
#include <map>
#include <numbers>

#include "io/json_reader.h"
#include "normals/io/file_io.h"

namespace normals::io {
namespace {

using detail::json;
using detail::JsonReader;
using implicit::ImplicitNode;
using implicit::NodeKind;

struct ShapeParser {
  const std::string& file;

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw IoError(file, 0, -1, path + ": " + what);
  }

  // An operation's shapes: an array of at least two (exactly two for a difference or a smooth operation).
  ImplicitNode with_children(ImplicitNode n, const json& shapes, const std::string& list, bool exactly_two) {
    if (!shapes.is_array() || shapes.size() < 2) fail(list, "expected an array of at least two shapes");
    if (exactly_two && shapes.size() != 2) fail(list, "takes exactly two shapes");
    for (std::size_t i = 0; i < shapes.size(); ++i)
      n.children.push_back(node(shapes[i], list + "[" + std::to_string(i) + "]"));
    return n;
  }

  // The smooth form: {"k": radius, "shapes": [a, b]}.
  ImplicitNode smooth_operation(NodeKind kind, const json& body, const std::string& here) {
    JsonReader r(file, body, here);
    double k = 0;
    if (!r.find("k")) fail(here, "needs 'k'");
    r.positive("k", k);
    const json* shapes = r.find("shapes");
    if (!shapes) fail(here, "needs 'shapes'");
    r.done();
    return with_children({kind, {k}, {}}, *shapes, here + ".shapes", true);
  }

  ImplicitNode transform(const json& body, const std::string& here) {
    JsonReader r(file, body, here);
    Vec3d t{}, axis{0, 0, 1}, s{1, 1, 1};
    double degrees = 0;
    r.vector("translate", t);
    r.vector("rotate_axis", axis);
    r.number("rotate_degrees", degrees, -1e6, 1e6);
    if (const json* scale = r.find("scale"); scale && scale->is_number()) {
      double uniform = 1;
      r.positive("scale", uniform);
      s = Vec3d{1, 1, 1} * uniform;
    } else {
      r.vector("scale", s);
    }
    if (!(s.x > 0 && s.y > 0 && s.z > 0)) fail(here + ".scale", "must be positive");
    const Vec3d a = normalized_or_zero(axis);
    if (a == Vec3d{}) fail(here + ".rotate_axis", "must not be zero");
    const json* shape = r.find("shape");
    if (!shape) fail(here, "needs 'shape'");
    r.done();
    const double angle = degrees * std::numbers::pi / 180;
    const double c = std::cos(angle), sn = std::sin(angle), k = 1 - c;
    // Columns of the rotation (Rodrigues), as glRotate builds it.
    return {NodeKind::transform,
            {t.x, t.y, t.z, a.x * a.x * k + c, a.y * a.x * k + a.z * sn, a.z * a.x * k - a.y * sn,
             a.x * a.y * k - a.z * sn, a.y * a.y * k + c, a.z * a.y * k + a.x * sn, a.x * a.z * k + a.y * sn,
             a.y * a.z * k - a.x * sn, a.z * a.z * k + c, s.x, s.y, s.z},
            {node(*shape, here + ".shape")}};
  }

  ImplicitNode plane(const json& body, const std::string& here) {
    JsonReader r(file, body, here);
    Vec3d normal{0, 0, 1};
    double offset = 0;
    r.vector("normal", normal);
    r.number("offset", offset, -1e300, 1e300);
    const Vec3d n = normalized_or_zero(normal);
    if (n == Vec3d{}) fail(here + ".normal", "must not be zero");
    r.done();
    return {NodeKind::plane, {n.x, n.y, n.z, offset}, {}};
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
    if (const auto op = operations.find(kind); op != operations.end())
      return kind.starts_with("smooth_") ? smooth_operation(op->second, body, here)
                                         : with_children({op->second, {}, {}}, body, here, kind == "difference");
    if (!body.is_object()) fail(here, "expected an object of parameters");
    if (kind == "transform") return transform(body, here);
    if (kind == "plane") return plane(body, here);
    static const std::map<std::string, std::pair<NodeKind, std::vector<std::pair<const char*, double>>>> primitives = {
        {"sphere", {NodeKind::sphere, {{"r", 1.0}}}},
        {"box", {NodeKind::box, {{"a", 1.0}, {"b", 1.0}, {"c", 1.0}}}},
        {"rounded_box", {NodeKind::rounded_box, {{"a", 1.0}, {"b", 1.0}, {"c", 1.0}, {"radius", 0.1}}}},
        {"torus", {NodeKind::torus, {{"R", 1.0}, {"r", 0.4}}}},
        {"capsule", {NodeKind::capsule, {{"r", 0.4}, {"length", 1.0}}}},
        {"cylinder", {NodeKind::cylinder, {{"r", 0.5}, {"h", 1.0}}}},
        {"tanglecube", {NodeKind::tanglecube, {{"size", 0.4}}}},
        {"double_cone", {NodeKind::double_cone, {{"angle", 30.0}}}}};
    const auto primitive = primitives.find(kind);
    if (primitive == primitives.end()) fail(here, "unknown shape kind '" + kind + "'");
    JsonReader r(file, body, here);
    ImplicitNode n{primitive->second.first, {}, {}};
    for (const auto& [name, fallback] : primitive->second.second) {
      double v = fallback;
      r.positive(name, v);
      n.parameters.push_back(v);
    }
    r.done();
    return n;
  }
};

}  // namespace

implicit::ImplicitShape parse_shape(const std::string& text, const std::string& file) {
  const json document = detail::parse_json(text, file);
  ShapeParser parser{file};
  return implicit::ImplicitShape(parser.node(document, "shape"));
}

implicit::ImplicitShape read_shape_file(const std::string& path) {
  return parse_shape(read_file(path), path);
}

}  // namespace normals::io
