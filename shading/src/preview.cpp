#include "normals/shading/preview.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "normals/methods.h"
#include "normals/shading/plan.h"
#include "normals/shading/render.h"
#include "normals/shading/sheet.h"

namespace normals::shading {
namespace {

constexpr std::uint32_t text_colour = 0xf0f0f0ffu;

struct Panel {
  std::string label;
  ShadingMode shading = ShadingMode::gouraud;
  ColorMode color = ColorMode::lit;
  std::optional<double> crease;
  bool edges = false;
  bool counted = false;  // the header's counts (edges, statuses) are this panel's
};

Scene preview_scene(std::shared_ptr<const io::MeshFile> file, const PreviewOptions& options) {
  Scene scene = notes_example_scene();
  scene.camera.width = scene.camera.height = options.panel_size;
  scene.background = {0.12, 0.12, 0.14, 1};
  SceneObject object;
  object.source.mesh = std::move(file);
  object.fit_to_unit_sphere = true;
  object.front = object.back = notes_material();
  scene.objects = {object};
  scene.two_sided = true;  // an open mesh's inside is lit too, not black
  look_from(scene, options.view);
  scene.normals = options.request;
  scene.normals.keep_existing = false;
  return scene;
}

std::string header_line(const PreviewCounts& c) {
  char line[256];
  std::snprintf(line, sizeof line, "%zu VERTICES, %zu FACES, %zu SHARP EDGES, %zu BOUNDARY EDGES", c.vertices, c.faces,
                c.sharp_edges, c.boundary_edges);
  return line;
}

std::string status_line(const PreviewCounts& c) {
  char line[256];
  std::snprintf(line, sizeof line, "FALLBACK %zu, UNDEFINED %zu, ISOLATED %zu VERTICES", c.fallback_vertices,
                c.undefined_vertices, c.isolated_vertices);
  return line;
}

}  // namespace

Preview make_preview(std::shared_ptr<const io::MeshFile> file, const PreviewOptions& options) {
  if (options.panel_size < 64 || options.panel_size > 4096)
    throw std::invalid_argument("preview panels must be 64 to 4096 pixels");
  if (!(options.crease_degrees >= 0 && options.crease_degrees <= 180))
    throw std::invalid_argument("crease angle must lie in [0, 180] degrees");
  Preview preview;
  PreviewCounts& counts = preview.counts;
  counts.vertices = file->mesh().vertex_count();
  counts.faces = file->mesh().face_count();
  Scene scene = preview_scene(std::move(file), options);

  const std::string method(to_string(options.request.method));
  char crease_label[64];
  std::snprintf(crease_label, sizeof crease_label, "CREASE %g DEG, %s", options.crease_degrees, method.c_str());
  const Panel panels[] = {
      {"FLAT (FACE NORMALS)", ShadingMode::flat, ColorMode::lit, std::nullopt, false, false},
      {"SMOOTH, " + method, ShadingMode::gouraud, ColorMode::lit, std::nullopt, false, false},
      {crease_label, ShadingMode::gouraud, ColorMode::lit, options.crease_degrees, true, true},
      {std::string("NORMALS AS COLOURS, ") + crease_label, ShadingMode::gouraud, ColorMode::normals,
       options.crease_degrees, true, false},
  };
  const int size = options.panel_size;
  const int scale = std::max(1, size / 256);
  const int header = 32 * scale;
  preview.sheet = make_image(2 * size, 2 * size + header);
  std::fill(preview.sheet.rgba.begin(), preview.sheet.rgba.end(), std::uint8_t{0});
  for (std::size_t i = 3; i < preview.sheet.rgba.size(); i += 4) preview.sheet.rgba[i] = 255;

  OffscreenRenderer renderer(size, size);
  for (int i = 0; i < 4; ++i) {
    const Panel& panel = panels[i];
    scene.shading = panel.shading;
    scene.color = panel.color;
    scene.normals.crease_degrees = panel.crease;
    scene.edges = {.sharp = panel.edges, .boundary = panel.edges, .non_manifold = panel.edges};
    const EffectPlan plan = make_plan(scene);  // gouraud or flat, blinn: the fixed function draws it
    NormalsComputed computed;
    const auto objects = prepare_objects(scene, plan, &computed);
    if (panel.counted) {
      counts.sharp_edges = computed.sharp_lines + computed.non_manifold_lines;
      counts.boundary_edges = computed.boundary_lines;
      counts.fallback_vertices = computed.fallback_vertices;
      counts.undefined_vertices = computed.undefined_vertices;
      counts.isolated_vertices = computed.isolated_vertices;
    }
    Image image = renderer.render(scene, plan, objects, RenderPath::fixed_function);
    draw_text(image, panel.label, 4 * scale, 4 * scale, scale, text_colour);
    paste(preview.sheet, image, (i % 2) * size, header + (i / 2) * size);
  }
  draw_text(preview.sheet, options.title, 4 * scale, 2 * scale, scale, text_colour);
  draw_text(preview.sheet, header_line(counts), 4 * scale, 12 * scale, scale, text_colour);
  draw_text(preview.sheet, status_line(counts), 4 * scale, 22 * scale, scale, text_colour);
  return preview;
}

}  // namespace normals::shading
