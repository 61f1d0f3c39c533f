#include "normals/shading/demo.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "normals/angular_error.h"
#include "normals/methods.h"
#include "normals/shading/exact_render.h"
#include "normals/shading/sheet.h"
#include "normals/surfaces/tessellate.h"
#include "normals/vertex_normals.h"

namespace normals::shading {
namespace {

constexpr double camera_distance = 30;

// Half the image height covers this many world units at the origin's depth.
double half_view_height(const Camera& camera) {
  return std::tan(camera.fov_y_degrees * std::numbers::pi / 360) * camera_distance;
}

}  // namespace

Scene sphere_demo_scene(int size) {
  Scene scene = notes_example_scene();
  // The notes' light direction from the sphere, moved out with the camera so that it lights alike.
  scene.lights[0].position = {10, 20, 30, 1};
  scene.camera.eye = {0, 0, camera_distance};
  scene.camera.near = camera_distance - 2;
  scene.camera.far = camera_distance + 2;
  scene.camera.width = scene.camera.height = size;
  // The unit sphere fills 90% of the image height.
  scene.camera.fov_y_degrees = 2 * std::atan(1 / 0.9 / camera_distance) * 180 / std::numbers::pi;
  SceneObject object;
  object.source.surface = "sphere";
  object.source.tessellation = "uv";
  object.front = object.back = notes_material();
  scene.objects = {object};
  return scene;
}

SphereDemo run_sphere_demo(const SphereDemoOptions& options) {
  SphereDemo demo;
  Scene scene = sphere_demo_scene(options.size);
  scene.normals.method = parse_method(options.weighting);
  OffscreenRenderer renderer(options.size, options.size);
  const ExactImage exact = render_exact_ellipsoid(scene, {{1, 1, 1}, identity_matrix(), scene.objects[0].front});
  demo.exact = exact.image;

  // Outlines in pixels: the true one (the cone of rays tangent to the sphere) and the equator ring's.
  const double pixels_per_unit = options.size / 2.0 / half_view_height(scene.camera);
  const double true_radius = pixels_per_unit * camera_distance / std::sqrt(camera_distance * camera_distance - 1);
  const double equator_radius = pixels_per_unit;  // the ring at the origin's depth, radius 1
  const double centre = options.size / 2.0;

  for (const int n : options.resolutions) {
    std::vector<Image> row;
    for (const ShadingMode mode : {ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong}) {
      scene.shading = mode;
      scene.objects[0].source.resolution = n;
      const EffectPlan plan = make_plan(scene);
      const Image image = renderer.render(scene, plan, prepare_objects(scene, plan), RenderPath::shader);
      SphereMeasurement m;
      m.resolution = n;
      m.mode = mode == ShadingMode::flat ? "flat" : (mode == ShadingMode::gouraud ? "gouraud" : "phong");
      m.predicted_deviation = true_radius - equator_radius * std::cos(std::numbers::pi / n);
      m.plain_sagitta = equator_radius * (1 - std::cos(std::numbers::pi / n));
      const std::vector<std::uint8_t> coverage = coverage_of(image, scene.background);
      double error_sum = 0;
      std::size_t both = 0;
      for (int y = 0; y < options.size; ++y)
        for (int x = 0; x < options.size; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * options.size + x;
          if (coverage[i] != exact.coverage[i]) {
            ++m.silhouette_pixels;
            if (exact.coverage[i])
              m.silhouette_deviation =
                  std::max(m.silhouette_deviation, true_radius - std::hypot(x + 0.5 - centre, y + 0.5 - centre));
            continue;
          }
          if (!coverage[i]) continue;
          int worst = 0;
          for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(int{image.rgba[4 * i + c]} - int{exact.image.rgba[4 * i + c]}));
          error_sum += worst;
          m.interior_max = std::max(m.interior_max, static_cast<double>(worst));
          ++both;
        }
      m.interior_mean = both ? error_sum / static_cast<double>(both) : 0;
      demo.measurements.push_back(m);
      row.push_back(image);
    }
    demo.renders.push_back(std::move(row));
  }
  return demo;
}

Image normal_error_view(const std::string& surface_name, const std::string& tessellation, int resolution,
                        const std::string& weighting, int size, double* largest_error_degrees) {
  const auto surface = surfaces::make_surface(surface_name);
  const auto kind = surfaces::parse_tessellation(tessellation);
  if (!kind) throw std::invalid_argument("unknown tessellation '" + tessellation + "'");
  const surfaces::TessellatedSurface t = surfaces::tessellate(*surface, {.kind = *kind, .resolution = resolution});
  const auto w = parse_weighting(weighting);
  if (!w) throw std::invalid_argument("unknown weighting '" + weighting + "'");
  const std::vector<Vec3d> normals = per_vertex_normals(t.mesh, {*w, 0});
  std::vector<double> error(t.mesh.vertex_count(), 0);
  double largest = 0;
  for (std::size_t v = 0; v < error.size(); ++v)
    if (t.vertex_normals[v] != Vec3d{})
      largest = std::max(largest, error[v] = angle_degrees(normals[v], t.vertex_normals[v]));
  if (largest_error_degrees) *largest_error_degrees = largest;

  // Drawn like the demo sphere but from an oblique view; a vertex's colour is its error over the largest.
  Scene scene = sphere_demo_scene(size);
  scene.camera.eye = {0, -camera_distance * 0.6, camera_distance * 0.8};
  scene.camera.up = {0, 0, 1};
  DrawableObject object;
  const double scale = largest > 0 ? 1 / largest : 0;
  for (std::size_t v = 0; v < t.mesh.vertex_count(); ++v) {
    const Vec3d p = t.mesh.positions[v];
    object.positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
    object.normals.push_back({0, 0, 1});
    const auto c = error_color(error[v] * scale);
    object.colors.push_back({static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]), 1});
  }
  for (const Index i : t.mesh.face_indices) object.triangles.push_back(i);
  scene.background = {1, 1, 1, 1};
  const DrawableObject objects[] = {object};
  Image image = render(scene, make_plan(scene), objects, RenderPath::fixed_function);

  // The colour bar on the right, labelled with its ends.
  char label[64];
  std::snprintf(label, sizeof label, "%.2f", largest);
  draw_colour_bar(image, label, 0x000000ffu);
  const int scale_text = text_scale(image);
  std::snprintf(label, sizeof label, "%s %s N=%d, %s (DEG)", surface_name.c_str(), tessellation.c_str(), resolution,
                weighting.c_str());
  draw_text(image, label, 4 * scale_text, 4 * scale_text, scale_text, 0x000000ffu);
  return image;
}

std::string measurement_table(const std::vector<SphereMeasurement>& measurements) {
  std::string out =
      "| N | shading | silhouette pixels | max silhouette deviation (px) | predicted (px) | r(1-cos(pi/N)) (px) "
      "| interior mean error | interior max error |\n|---:|---|---:|---:|---:|---:|---:|---:|\n";
  char line[256];
  for (const SphereMeasurement& m : measurements) {
    std::snprintf(line, sizeof line, "| %d | %s | %zu | %.2f | %.2f | %.2f | %.2f | %.0f |\n", m.resolution,
                  m.mode.c_str(), m.silhouette_pixels, m.silhouette_deviation, m.predicted_deviation, m.plain_sagitta,
                  m.interior_mean, m.interior_max);
    out += line;
  }
  return out +
         "\nColour errors in levels of 255 (largest channel), over the pixels both the mesh and the exact "
         "sphere cover.\n";
}

}  // namespace normals::shading
