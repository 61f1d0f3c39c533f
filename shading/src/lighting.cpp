#include "normals/shading/lighting.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace normals::shading {
namespace {

double clamp01(double x) {
  return std::clamp(x, 0.0, 1.0);
}

}  // namespace

Matrix4 view_matrix(const Camera& camera) {
  const Vec3d f = normalized_or_zero(camera.target - camera.eye);
  const Vec3d s = normalized_or_zero(cross(f, camera.up));
  const Vec3d u = cross(s, f);
  Matrix4 m = {s.x, u.x, -f.x, 0, s.y, u.y, -f.y, 0, s.z, u.z, -f.z, 0, 0, 0, 0, 1};
  m[12] = -dot(s, camera.eye);
  m[13] = -dot(u, camera.eye);
  m[14] = dot(f, camera.eye);
  return m;
}

Matrix4 projection_matrix(const Camera& camera) {
  const double f = 1 / std::tan(camera.fov_y_degrees * std::numbers::pi / 360);
  const double aspect = static_cast<double>(camera.width) / camera.height;
  const double n = camera.near, fa = camera.far;
  return {f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (fa + n) / (n - fa), -1, 0, 0, 2 * fa * n / (n - fa), 0};
}

Vec3d transform_point(const Matrix4& m, Vec3d p) {
  return {m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12], m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13],
          m[2] * p.x + m[6] * p.y + m[10] * p.z + m[14]};
}

Vec3d transform_direction(const Matrix4& m, Vec3d d) {
  return {m[0] * d.x + m[4] * d.y + m[8] * d.z, m[1] * d.x + m[5] * d.y + m[9] * d.z,
          m[2] * d.x + m[6] * d.y + m[10] * d.z};
}

Vec3d transform_normal(const Matrix4& m, Vec3d n) {
  // (A^-1)^T = cofactor(A) / det(A); the scale 1/det does not change the direction, its sign does.
  const Vec3d c0{m[0], m[1], m[2]}, c1{m[4], m[5], m[6]}, c2{m[8], m[9], m[10]};
  const Vec3d r0 = cross(c1, c2), r1 = cross(c2, c0), r2 = cross(c0, c1);
  const double det = dot(c0, r0);
  const Vec3d out = n.x * r0 + n.y * r1 + n.z * r2;
  return det < 0 ? -out : out;
}

LightingSetup eye_space_lighting(const Scene& scene) {
  LightingSetup setup{scene.global_ambient, {}, scene.specular_model, scene.local_viewer, scene.separate_specular};
  const Matrix4 view = view_matrix(scene.camera);
  const Matrix4 identity = identity_matrix();
  for (const Light& light : scene.lights) {
    // Each field in its own space: a default (unset) position or spot direction is GL's, in eye space.
    const Matrix4& m = position_space(light) == LightSpace::world ? view : identity;
    const Matrix4& ms = spot_direction_space(light) == LightSpace::world ? view : identity;
    EyeLight e;
    const std::array<double, 4> position = light_position(light);
    const Vec3d p{position[0], position[1], position[2]};
    const double w = position[3];
    if (w == 0) {
      const Vec3d d = normalized_or_zero(transform_direction(m, p));
      e.position = {d.x, d.y, d.z, 0};
    } else {
      const Vec3d q = transform_point(m, (1 / w) * p);
      e.position = {q.x, q.y, q.z, 1};
    }
    e.ambient = light.ambient;
    e.diffuse = light.diffuse;
    e.specular = light.specular;
    e.spot_direction = normalized_or_zero(transform_direction(ms, light_spot_direction(light)));
    e.spot_exponent = light.spot_exponent;
    e.cos_cutoff = light.spot_cutoff == 180 ? -2 : std::max(0.0, std::cos(light.spot_cutoff * std::numbers::pi / 180));
    e.constant = light.constant_attenuation;
    e.linear = light.linear_attenuation;
    e.quadratic = light.quadratic_attenuation;
    setup.lights.push_back(e);
  }
  return setup;
}

Rgba shade(const LightingSetup& setup, const Material& m, Vec3d p, Vec3d n) {
  double primary[3], secondary[3] = {0, 0, 0};
  for (int c = 0; c < 3; ++c) primary[c] = m.emission[c] + m.ambient[c] * setup.global_ambient[c];
  const Vec3d v = setup.local_viewer ? normalized_or_zero(-p) : Vec3d{0, 0, 1};
  for (const EyeLight& light : setup.lights) {
    Vec3d l;
    double attenuation = 1;
    if (light.position[3] == 0) {
      l = {light.position[0], light.position[1], light.position[2]};
    } else {
      const Vec3d to_light = Vec3d{light.position[0], light.position[1], light.position[2]} - p;
      const double d = length(to_light);
      l = normalized_or_zero(to_light);
      attenuation = 1 / (light.constant + light.linear * d + light.quadratic * d * d);
    }
    // The spot applies to directional lights too (GL 2.1 exempts only their attenuation), with l their direction.
    if (light.cos_cutoff > -2) {
      const double s = dot(-l, light.spot_direction);
      attenuation *= s > light.cos_cutoff ? std::pow(s, light.spot_exponent) : 0;
    }
    const double diffuse = std::max(dot(n, l), 0.0);
    double specular = 0;
    if (dot(n, l) > 0) {
      const double cosine = setup.specular_model == SpecularModel::blinn
                                ? dot(n, normalized_or_zero(l + v))
                                : dot(v, 2 * dot(n, l) * n - l);  // r = reflect(-l, n)
      specular = cosine > 0 ? std::pow(cosine, m.shininess) : 0;
    }
    for (int c = 0; c < 3; ++c) {
      primary[c] += attenuation * (m.ambient[c] * light.ambient[c] + diffuse * m.diffuse[c] * light.diffuse[c]);
      secondary[c] += attenuation * specular * m.specular[c] * light.specular[c];
    }
  }
  Rgba color;
  for (int c = 0; c < 3; ++c)
    color[c] = setup.separate_specular ? clamp01(clamp01(primary[c]) + clamp01(secondary[c]))
                                       : clamp01(primary[c] + secondary[c]);
  color[3] = clamp01(m.diffuse[3]);
  return color;
}

}  // namespace normals::shading
