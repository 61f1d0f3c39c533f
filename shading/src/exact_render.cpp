#include "normals/shading/exact_render.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "normals/implicit/gradient.h"

namespace normals::shading {
namespace {

// Inverse of an affine transform (last row 0 0 0 1).
Matrix4 affine_inverse(const Matrix4& m) {
  const Vec3d c0{m[0], m[1], m[2]}, c1{m[4], m[5], m[6]}, c2{m[8], m[9], m[10]};
  const Vec3d r0 = cross(c1, c2), r1 = cross(c2, c0), r2 = cross(c0, c1);
  const double det = dot(c0, r0);
  if (det == 0 || !std::isfinite(det)) throw std::invalid_argument("a singular transform has no inverse");
  // Rows of the inverse's 3x3 are the cofactor vectors over the determinant.
  Matrix4 inv = {r0.x / det, r1.x / det, r2.x / det, 0, r0.y / det, r1.y / det, r2.y / det, 0,
                 r0.z / det, r1.z / det, r2.z / det, 0, 0,          0,          0,          1};
  const Vec3d t = transform_direction(inv, {m[12], m[13], m[14]});
  inv[12] = -t.x;
  inv[13] = -t.y;
  inv[14] = -t.z;
  return inv;
}

}  // namespace

ExactImage render_exact_ellipsoid(const Scene& scene, const ExactEllipsoid& surface) {
  const int width = scene.camera.width, height = scene.camera.height;
  ExactImage out{make_image(width, height), std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height, 0)};
  for (std::size_t i = 0; i < out.image.rgba.size(); i += 4)
    for (int c = 0; c < 4; ++c) out.image.rgba[i + c] = to_byte(scene.background[static_cast<std::size_t>(c)]);
  const LightingSetup setup = eye_space_lighting(scene);
  const Matrix4 model_view = multiply(view_matrix(scene.camera), surface.model);
  const Matrix4 to_object = affine_inverse(model_view);
  const double tan_half = std::tan(scene.camera.fov_y_degrees * std::numbers::pi / 360);
  const double aspect = static_cast<double>(width) / height;
  // Object space, then scaled to the unit sphere: |o + t d|^2 = 1.
  const Vec3d inverse_axes{1 / surface.axes.x, 1 / surface.axes.y, 1 / surface.axes.z};
  const auto to_unit = [&](Vec3d v) { return Vec3d{v.x * inverse_axes.x, v.y * inverse_axes.y, v.z * inverse_axes.z}; };
  const Vec3d origin = to_unit(transform_point(to_object, {0, 0, 0}));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      // The ray through the pixel centre, as GL's rasterizer samples it (row 0 at the top).
      const double ndc_x = 2 * (x + 0.5) / width - 1, ndc_y = 1 - 2 * (y + 0.5) / height;
      const Vec3d eye_direction{ndc_x * tan_half * aspect, ndc_y * tan_half, -1};
      const Vec3d d = to_unit(transform_direction(to_object, eye_direction));
      const double a = dot(d, d), b = dot(origin, d), c = dot(origin, origin) - 1;
      const double discriminant = b * b - a * c;
      if (discriminant < 0) continue;
      // The nearer root, in the cancellation-free form.
      const double q = -(b + std::copysign(std::sqrt(discriminant), b));
      double t = std::min(q / a, c / q);
      if (t <= 0) t = std::max(q / a, c / q);
      if (!(t > 0)) continue;
      const Vec3d unit_point = origin + t * d;
      const Vec3d object_point{unit_point.x * surface.axes.x, unit_point.y * surface.axes.y,
                               unit_point.z * surface.axes.z};
      // The ellipsoid's gradient (x / a^2, y / b^2, z / c^2), carried to eye space as a normal.
      const Vec3d gradient{unit_point.x * inverse_axes.x, unit_point.y * inverse_axes.y, unit_point.z * inverse_axes.z};
      const Vec3d n = normalized_or_zero(transform_normal(model_view, gradient));
      const Rgba color = shade(setup, surface.front, transform_point(model_view, object_point), n);
      std::uint8_t* pixel = out.image.pixel(x, y);
      for (int k = 0; k < 4; ++k) pixel[k] = to_byte(color[static_cast<std::size_t>(k)]);
      out.coverage[static_cast<std::size_t>(y) * width + x] = 1;
    }
  return out;
}

ExactImage render_exact_implicit(const Scene& scene, const implicit::ImplicitShape& shape, const Matrix4& model,
                                 const Material& front) {
  const int width = scene.camera.width, height = scene.camera.height;
  ExactImage out{make_image(width, height), std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height, 0)};
  for (std::size_t i = 0; i < out.image.rgba.size(); i += 4)
    for (int c = 0; c < 4; ++c) out.image.rgba[i + c] = to_byte(scene.background[static_cast<std::size_t>(c)]);
  const Vec3d c0{model[0], model[1], model[2]}, c1{model[4], model[5], model[6]}, c2{model[8], model[9], model[10]};
  const double scale = length(c0);
  if (std::fabs(length(c1) - scale) > 1e-12 * scale || std::fabs(length(c2) - scale) > 1e-12 * scale)
    throw std::invalid_argument("render_exact_implicit: the model may rotate, translate and scale uniformly only");
  const LightingSetup setup = eye_space_lighting(scene);
  const Matrix4 model_view = multiply(view_matrix(scene.camera), model);
  const Matrix4 to_object = affine_inverse(model_view);
  const double tan_half = std::tan(scene.camera.fov_y_degrees * std::numbers::pi / 360);
  const double aspect = static_cast<double>(width) / height;
  const Vec3d origin = transform_point(to_object, {0, 0, 0});
  const implicit::Bounds bounds = shape.bounds();
  const double reach = length(bounds.high - bounds.low) + length(origin - 0.5 * (bounds.low + bounds.high));
  const double tolerance = 1e-9 * shape.feature_size();
  const double safety = shape.is_distance() ? 1.0 : 0.25;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double ndc_x = 2 * (x + 0.5) / width - 1, ndc_y = 1 - 2 * (y + 0.5) / height;
      const Vec3d d =
          normalized_or_zero(transform_direction(to_object, {ndc_x * tan_half * aspect, ndc_y * tan_half, -1}));
      // March by the distance bound until inside or past the shape, then bisect the last step.
      double t = 0, previous = 0;
      bool hit = false;
      for (int step = 0; step < 512 && t < reach; ++step) {
        const double f = shape.evaluate(origin + t * d);
        if (f <= tolerance) {
          hit = true;
          break;
        }
        previous = t;
        t += std::max(safety * f, tolerance);
      }
      if (!hit) continue;
      double low = previous, high = t;
      for (int i = 0; i < 60 && high - low > tolerance; ++i) {
        const double mid = 0.5 * (low + high);
        (shape.evaluate(origin + mid * d) > 0 ? low : high) = mid;
      }
      const Vec3d object_point = origin + high * d;
      const implicit::ImplicitNormal<double> normal = implicit::implicit_normal(shape, object_point);
      const Vec3d n = normalized_or_zero(transform_normal(model_view, normal.normal));
      const Rgba color = shade(setup, front, transform_point(model_view, object_point), n);
      std::uint8_t* pixel = out.image.pixel(x, y);
      for (int k = 0; k < 4; ++k) pixel[k] = to_byte(color[static_cast<std::size_t>(k)]);
      out.coverage[static_cast<std::size_t>(y) * width + x] = 1;
    }
  return out;
}

std::vector<std::uint8_t> coverage_of(const Image& image, const Rgba& background) {
  std::uint8_t b[4];
  for (int k = 0; k < 4; ++k) b[k] = to_byte(background[static_cast<std::size_t>(k)]);
  std::vector<std::uint8_t> coverage(static_cast<std::size_t>(image.width) * image.height);
  for (std::size_t i = 0; i < coverage.size(); ++i) {
    const std::uint8_t* p = image.rgba.data() + 4 * i;
    coverage[i] = p[0] != b[0] || p[1] != b[1] || p[2] != b[2];
  }
  return coverage;
}

}  // namespace normals::shading
