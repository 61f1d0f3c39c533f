#include "normals/shading/scene_file.h"

#include <cmath>
#include <filesystem>
#include <set>

#include "io/json_reader.h"
#include "normals/io/file_io.h"
#include "normals/methods.h"

namespace normals::shading {
namespace {

using Reader = io::detail::JsonReader;
using io::detail::json;

void read_material(Reader& r, Material& m) {
  r.color("ambient", m.ambient);
  r.color("diffuse", m.diffuse);
  r.color("specular", m.specular);
  r.color("emission", m.emission);
  r.number("shininess", m.shininess, 0, 128);
}

// A point or direction of the scene must lie within max_scene_coordinate.
void check_bounded(const Reader& r, const std::string& key, Vec3d v) {
  if (!(max_abs_component(v) <= max_scene_coordinate))
    r.fail(r.field(key), "coordinates must lie within 1e+-15 (GL lights in float): rescale the scene");
}

void bounded_vector(Reader& r, const std::string& key, Vec3d& out) {
  r.vector(key, out);
  check_bounded(r, key, out);
}

void nonzero_direction(Reader& r, const std::string& key, Vec3d direction) {
  if (direction.x == 0 && direction.y == 0 && direction.z == 0) r.fail(r.field(key), "the direction is zero");
}

void read_light(Reader& r, Light& light) {
  if (r.find("position")) {
    std::array<double, 4> position{};
    r.numbers("position", position);
    if (position[3] != 0 && position[3] != 1) r.fail(r.field("position") + "[3]", "w must be 0 or 1");
    const Vec3d xyz{position[0], position[1], position[2]};
    check_bounded(r, "position", xyz);
    if (position[3] == 0) nonzero_direction(r, "position", xyz);  // a directional light's direction
    light.position = position;
  }
  r.choice("space", light.space, {{"world", LightSpace::world}, {"eye", LightSpace::eye}});
  r.color("ambient", light.ambient);
  r.color("diffuse", light.diffuse);
  r.color("specular", light.specular);
  if (r.find("spot_direction")) {
    Vec3d direction{};
    bounded_vector(r, "spot_direction", direction);
    nonzero_direction(r, "spot_direction", direction);
    light.spot_direction = direction;
  }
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
    s.done();
  }
  if (const json* t = r.find("transform")) {
    Reader tr(r.file(), *t, r.field("transform"));
    bounded_vector(tr, "translate", o.transform.translate);
    tr.vector("rotate_axis", o.transform.rotate_axis);
    tr.number("rotate_degrees", o.transform.rotate_degrees, -1e6, 1e6);
    tr.vector("scale", o.transform.scale);
    for (const double s : {o.transform.scale.x, o.transform.scale.y, o.transform.scale.z})
      if (!(std::fabs(s) >= 1 / max_scene_coordinate && std::fabs(s) <= max_scene_coordinate))
        tr.fail(tr.field("scale"), s == 0
                                       ? "no component may be zero"
                                       : "each component's size must lie in [1e-15, 1e15] (GL lights in float): "
                                         "for a mesh in other units, fit it to the unit sphere (fit_to_unit_sphere)");
    tr.done();
  }
  r.boolean("fit_to_unit_sphere", o.fit_to_unit_sphere);
  if (const json* m = r.find("material")) {
    Reader mr(r.file(), *m, r.field("material"));
    read_material(mr, o.front);
    mr.done();
    o.back = o.front;
  }
  if (const json* m = r.find("back_material")) {
    Reader mr(r.file(), *m, r.field("back_material"));
    read_material(mr, o.back);
    mr.done();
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
  const json document = io::detail::parse_json(text, file);
  Scene scene;
  Reader r(file, document, "");
  if (const json* c = r.find("camera")) {
    Reader cr(file, *c, "camera");
    bounded_vector(cr, "eye", scene.camera.eye);
    bounded_vector(cr, "target", scene.camera.target);
    cr.vector("up", scene.camera.up);
    cr.number("fov_y_degrees", scene.camera.fov_y_degrees, 1e-3, 179);
    cr.integer("width", scene.camera.width, 1, max_image_side);
    cr.integer("height", scene.camera.height, 1, max_image_side);
    cr.number("near", scene.camera.near, 1e-9, 1e30);
    cr.number("far", scene.camera.far, 1e-9, 1e30);
    if (!(scene.camera.far > scene.camera.near)) cr.fail("camera.far", "must exceed camera.near");
    if (length(cross(scene.camera.target - scene.camera.eye, scene.camera.up)) == 0)
      cr.fail("camera.up", "must not be parallel to the viewing direction (or eye equal to target)");
    cr.done();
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
      lr.done();
      scene.lights.push_back(light);
    }
  }
  if (const json* objects = r.find("objects")) {
    if (!objects->is_array()) r.fail("objects", "expected an array");
    for (std::size_t i = 0; i < objects->size(); ++i) {
      SceneObject o;
      Reader orr(file, (*objects)[i], "objects[" + std::to_string(i) + "]");
      read_object(orr, o, base_directory);
      orr.done();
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
    sr.done();
  }
  r.done();
  return scene;
}

Scene load_scene(const std::string& path) {
  return parse_scene(io::read_file(path), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace normals::shading
