#include "normals/shading/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

namespace normals::shading {

Light default_light(int index) {
  Light light;
  if (index == 0) {
    light.diffuse = {1, 1, 1, 1};
    light.specular = {1, 1, 1, 1};
  }
  return light;
}

Matrix4 identity_matrix() {
  return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
}

Matrix4 multiply(const Matrix4& a, const Matrix4& b) {
  Matrix4 r{};
  for (int column = 0; column < 4; ++column)
    for (int row = 0; row < 4; ++row) {
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += a[k * 4 + row] * b[column * 4 + k];
      r[column * 4 + row] = sum;
    }
  return r;
}

Matrix4 Transform::matrix() const {
  Matrix4 t = identity_matrix();
  t[12] = translate.x;
  t[13] = translate.y;
  t[14] = translate.z;
  // Rodrigues' rotation about the unit axis, as glRotate builds it.
  Matrix4 r = identity_matrix();
  const Vec3d a = normalized_or_zero(rotate_axis);
  if (rotate_degrees != 0 && a != Vec3d{}) {
    const double angle = rotate_degrees * std::numbers::pi / 180;
    const double c = std::cos(angle), s = std::sin(angle), k = 1 - c;
    r = {a.x * a.x * k + c,
         a.y * a.x * k + a.z * s,
         a.z * a.x * k - a.y * s,
         0,
         a.x * a.y * k - a.z * s,
         a.y * a.y * k + c,
         a.z * a.y * k + a.x * s,
         0,
         a.x * a.z * k + a.y * s,
         a.y * a.z * k - a.x * s,
         a.z * a.z * k + c,
         0,
         0,
         0,
         0,
         1};
  }
  Matrix4 s = identity_matrix();
  s[0] = scale.x;
  s[5] = scale.y;
  s[10] = scale.z;
  return multiply(t, multiply(r, s));
}

Material notes_material() {
  Material m;
  m.diffuse = {1.0, 0.8, 0.0, 1};
  m.specular = {1, 1, 1, 1};
  m.shininess = 100;
  return m;
}

std::array<double, 4> light_position(const Light& light) {
  return light.position.value_or(std::array<double, 4>{0, 0, 1, 0});
}
Vec3d light_spot_direction(const Light& light) {
  return light.spot_direction.value_or(Vec3d{0, 0, -1});
}
LightSpace position_space(const Light& light) {
  return light.position ? light.space : LightSpace::eye;
}
LightSpace spot_direction_space(const Light& light) {
  return light.spot_direction ? light.space : LightSpace::eye;
}

std::optional<ViewAngles> parse_view(std::string_view text) {
  static const std::pair<std::string_view, ViewAngles> named[] = {
      {"front", {0, 0}}, {"back", {180, 0}},   {"left", {-90, 0}}, {"right", {90, 0}},
      {"top", {0, 90}},  {"bottom", {0, -90}}, {"iso", {}}};
  for (const auto& [name, view] : named)
    if (text == name) return view;
  double azimuth = 0, elevation = 0;
  char extra = 0;
  const std::string copy(text);
  if (std::sscanf(copy.c_str(), "%lf,%lf%c", &azimuth, &elevation, &extra) != 2 || !std::isfinite(azimuth) ||
      !(elevation >= -90 && elevation <= 90))
    return std::nullopt;
  return ViewAngles{azimuth, elevation};
}

void look_from(Scene& scene, const ViewAngles& view, double fill) {
  const double a = view.azimuth_degrees * std::numbers::pi / 180, e = view.elevation_degrees * std::numbers::pi / 180;
  const Vec3d back{std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a)};  // from the target to the eye
  // The view's right and up: from the front view's by the same turn (straight above or below, the up vector
  // follows the azimuth, so the picture does not spin).
  const Vec3d right{std::cos(a), 0, -std::sin(a)};
  const Vec3d up = cross(back, right);
  Camera& camera = scene.camera;
  const double half_fov = camera.fov_y_degrees * std::numbers::pi / 360;
  const double aspect = std::min(1.0, static_cast<double>(camera.width) / camera.height);
  // The sphere's angular radius should be `fill` of the half field of view across the smaller side.
  const double half_angle = std::atan(fill * aspect * std::tan(half_fov));
  const double distance = 1 / std::sin(half_angle);
  camera.target = {0, 0, 0};
  camera.eye = distance * back;
  camera.up = up;
  camera.near = std::max(1e-3, distance - 2);
  camera.far = distance + 2;
  for (Light& light : scene.lights) {
    if (!light.position || light.space != LightSpace::world) continue;
    std::array<double, 4>& p = *light.position;
    const Vec3d q = p[0] * right + p[1] * up + p[2] * back;
    p = {q.x, q.y, q.z, p[3]};
    if (light.spot_direction) {
      const Vec3d d = *light.spot_direction;
      light.spot_direction = d.x * right + d.y * up + d.z * back;
    }
  }
}

Scene notes_example_scene() {
  Scene scene;
  Light light = default_light(0);
  light.position = {1, 2, 3, 1};
  scene.lights = {light};
  return scene;
}

}  // namespace normals::shading
