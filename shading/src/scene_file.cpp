#include "normals/shading/scene_file.h"

#include <cmath>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "normals/io/file_io.h"
#include "normals/methods.h"

namespace normals::shading {
namespace {

using nlohmann::json;

// Reads fields of one JSON object, reporting "FILE: path.to.field: what" and refusing unknown fields (a typo
// would otherwise be silently ignored).
class Reader {
 public:
  Reader(const std::string& file, const json& value, std::string path)
      : file_(file), value_(value), path_(std::move(path)) {
    if (!value.is_object()) fail(path_, "expected an object");
  }
  ~Reader() noexcept(false) {
    if (std::uncaught_exceptions()) return;
    for (const auto& [key, _] : value_.items())
      if (!seen_.count(key)) fail(field(key), "unknown field");
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw SceneError(file_ + ": " + path + ": " + what);
  }
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const json* find(const std::string& key) {
    seen_.insert(key);
    const auto it = value_.find(key);
    return it == value_.end() ? nullptr : &*it;
  }

  void number(const std::string& key, double& out, double low, double high) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_number()) fail(field(key), "expected a number");
    const double x = v->get<double>();
    if (!(x >= low && x <= high)) fail(field(key), "must lie in [" + format(low) + ", " + format(high) + "]");
    out = x;
  }
  void integer(const std::string& key, int& out, int low, int high) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_number_integer()) fail(field(key), "expected a whole number");
    const auto x = v->get<long long>();
    if (x < low || x > high)
      fail(field(key), "must lie in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
    out = static_cast<int>(x);
  }
  void boolean(const std::string& key, bool& out) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_boolean()) fail(field(key), "expected true or false");
    out = v->get<bool>();
  }
  void text(const std::string& key, std::string& out) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_string()) fail(field(key), "expected a string");
    out = v->get<std::string>();
  }
  template <std::size_t n>
  void numbers(const std::string& key, std::array<double, n>& out, std::size_t at_least = n) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_array() || v->size() < at_least || v->size() > n)
      fail(field(key), at_least == n ? "expected an array of " + std::to_string(n) + " numbers"
                                     : "expected an array of " + std::to_string(at_least) + " to " + std::to_string(n) +
                                           " numbers");
    for (std::size_t i = 0; i < v->size(); ++i) {
      if (!(*v)[i].is_number()) fail(field(key) + "[" + std::to_string(i) + "]", "expected a number");
      out[i] = (*v)[i].get<double>();
      if (!std::isfinite(out[i])) fail(field(key) + "[" + std::to_string(i) + "]", "must be finite");
    }
  }
  void vector(const std::string& key, Vec3d& out) {
    std::array<double, 3> a{out.x, out.y, out.z};
    numbers(key, a);
    out = {a[0], a[1], a[2]};
  }
  void color(const std::string& key, Rgba& out) {
    numbers(key, out, 3);
    for (std::size_t i = 0; i < 4; ++i)
      if (out[i] < 0) fail(field(key) + "[" + std::to_string(i) + "]", "colours cannot be negative");
  }
  template <class Enum>
  void choice(const std::string& key, Enum& out, std::initializer_list<std::pair<const char*, Enum>> options) {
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
  const json& value() const { return value_; }
  const std::string& file() const { return file_; }

 private:
  static std::string format(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", x);
    return text;
  }
  const std::string& file_;
  const json& value_;
  std::string path_;
  std::set<std::string> seen_;
};

void read_material(Reader& r, Material& m) {
  r.color("ambient", m.ambient);
  r.color("diffuse", m.diffuse);
  r.color("specular", m.specular);
  r.color("emission", m.emission);
  r.number("shininess", m.shininess, 0, 128);
}

void read_light(Reader& r, Light& light) {
  r.numbers("position", light.position);
  if (light.position[3] != 0 && light.position[3] != 1) r.fail(r.field("position") + "[3]", "w must be 0 or 1");
  r.choice("space", light.space, {{"world", LightSpace::world}, {"eye", LightSpace::eye}});
  r.color("ambient", light.ambient);
  r.color("diffuse", light.diffuse);
  r.color("specular", light.specular);
  r.vector("spot_direction", light.spot_direction);
  r.number("spot_exponent", light.spot_exponent, 0, 128);
  r.number("spot_cutoff", light.spot_cutoff, 0, 180);
  if (light.spot_cutoff > 90 && light.spot_cutoff != 180)
    r.fail(r.field("spot_cutoff"), "must lie in [0, 90] or be 180");
  r.number("constant_attenuation", light.constant_attenuation, 0, 1e30);
  r.number("linear_attenuation", light.linear_attenuation, 0, 1e30);
  r.number("quadratic_attenuation", light.quadratic_attenuation, 0, 1e30);
}

void read_object(Reader& r, SceneObject& o, const std::filesystem::path& base) {
  if (const json* mesh = r.find("mesh")) {
    if (!mesh->is_string()) r.fail(r.field("mesh"), "expected a file name");
    const std::filesystem::path p = mesh->get<std::string>();
    o.source.mesh_path = (p.is_absolute() ? p : base / p).string();
  }
  if (const json* surface = r.find("surface")) {
    if (!o.source.mesh_path.empty()) r.fail(r.field("surface"), "an object is a mesh or a surface, not both");
    Reader s(r.file(), *surface, r.field("surface"));
    s.text("name", o.source.surface);
    s.text("tessellation", o.source.tessellation);
    s.integer("resolution", o.source.resolution, 3, 100000);
    if (const json* parameters = s.find("parameters")) {
      if (!parameters->is_object()) s.fail(s.field("parameters"), "expected an object of NAME: number");
      for (const auto& [key, value] : parameters->items()) {
        if (!value.is_number()) s.fail(s.field("parameters") + "." + key, "expected a number");
        o.source.parameters.emplace_back(key, value.get<double>());
      }
    }
  }
  if (const json* t = r.find("transform")) {
    Reader tr(r.file(), *t, r.field("transform"));
    tr.vector("translate", o.transform.translate);
    tr.vector("rotate_axis", o.transform.rotate_axis);
    tr.number("rotate_degrees", o.transform.rotate_degrees, -1e6, 1e6);
    tr.vector("scale", o.transform.scale);
    if (o.transform.scale.x == 0 || o.transform.scale.y == 0 || o.transform.scale.z == 0)
      tr.fail(tr.field("scale"), "no component may be zero");
  }
  r.boolean("fit_to_unit_sphere", o.fit_to_unit_sphere);
  if (const json* m = r.find("material")) {
    Reader mr(r.file(), *m, r.field("material"));
    read_material(mr, o.front);
    o.back = o.front;
  }
  if (const json* m = r.find("back_material")) {
    Reader mr(r.file(), *m, r.field("back_material"));
    read_material(mr, o.back);
  }
}

// "weighting" (a registered method, or "exact" for analytic surfaces), "crease_degrees", and "file_normals"
// (whether a mesh file's own normals are shown; by default they are unless the scene names a method or crease).
void read_normals(Reader& r, Scene& scene) {
  std::string method;
  r.text("weighting", method);
  if (method == "exact")
    scene.exact_normals = true;
  else if (!method.empty()) {
    const MethodInfo* info = find_method(method);
    if (!info) r.fail(r.field("weighting"), unknown_method_message(method) + ", or exact");
    scene.normals.method = info->weighting;
  }
  if (r.find("crease_degrees")) {
    double crease = 180;
    r.number("crease_degrees", crease, 0, 180);
    scene.normals.crease_degrees = crease;
  }
  scene.normals.keep_existing = method.empty() && !scene.normals.crease_degrees;
  r.boolean("file_normals", scene.normals.keep_existing);
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& file, const std::string& base_directory) {
  json document;
  try {
    document = json::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    throw SceneError(file + ": not JSON: " + e.what());
  }
  Scene scene;
  Reader r(file, document, "");
  if (const json* c = r.find("camera")) {
    Reader cr(file, *c, "camera");
    cr.vector("eye", scene.camera.eye);
    cr.vector("target", scene.camera.target);
    cr.vector("up", scene.camera.up);
    cr.number("fov_y_degrees", scene.camera.fov_y_degrees, 1e-3, 179);
    cr.integer("width", scene.camera.width, 1, 16384);
    cr.integer("height", scene.camera.height, 1, 16384);
    cr.number("near", scene.camera.near, 1e-9, 1e30);
    cr.number("far", scene.camera.far, 1e-9, 1e30);
    if (!(scene.camera.far > scene.camera.near)) cr.fail("camera.far", "must exceed camera.near");
    if (length(cross(scene.camera.target - scene.camera.eye, scene.camera.up)) == 0)
      cr.fail("camera.up", "must not be parallel to the viewing direction (or eye equal to target)");
  }
  r.color("global_ambient", scene.global_ambient);
  r.color("background", scene.background);
  if (const json* lights = r.find("lights")) {
    if (!lights->is_array()) r.fail("lights", "expected an array");
    if (lights->size() > 8) r.fail("lights", "at most 8 lights (GL_MAX_LIGHTS)");
    scene.lights.clear();
    for (std::size_t i = 0; i < lights->size(); ++i) {
      Light light = default_light(static_cast<int>(i));
      Reader lr(file, (*lights)[i], "lights[" + std::to_string(i) + "]");
      read_light(lr, light);
      scene.lights.push_back(light);
    }
  }
  if (const json* objects = r.find("objects")) {
    if (!objects->is_array()) r.fail("objects", "expected an array");
    for (std::size_t i = 0; i < objects->size(); ++i) {
      SceneObject o;
      Reader orr(file, (*objects)[i], "objects[" + std::to_string(i) + "]");
      read_object(orr, o, base_directory);
      scene.objects.push_back(o);
    }
  }
  if (const json* s = r.find("shading")) {
    Reader sr(file, *s, "shading");
    sr.choice("mode", scene.shading,
              {{"flat", ShadingMode::flat}, {"gouraud", ShadingMode::gouraud}, {"phong", ShadingMode::phong}});
    sr.choice("specular", scene.specular_model, {{"phong", SpecularModel::phong}, {"blinn", SpecularModel::blinn}});
    sr.boolean("local_viewer", scene.local_viewer);
    sr.boolean("two_sided", scene.two_sided);
    sr.boolean("separate_specular", scene.separate_specular);
    read_normals(sr, scene);
  }
  return scene;
}

Scene load_scene(const std::string& path) {
  return parse_scene(io::read_file(path), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace normals::shading
