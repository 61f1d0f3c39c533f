// `normals render [IN] [--scene FILE.json] -o OUT.png`: the mesh lit by the classic local illumination model.
#include <charconv>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "normals/methods.h"
#include "normals/shading/render.h"
#include "normals/shading/scene_file.h"
#include "normals/shading/sheet.h"
#include "normals_options.h"

namespace normals::cli {
namespace {

struct RenderOptions {
  std::string input;
  std::string scene_file;
  std::string shading;
  std::string specular;
  NormalsOptions normals;
  bool normals_given = false;     // some normals option given
  bool normals_computed = false;  // --weighting or --crease given: compute instead of showing the file's own
  std::string output;
  std::string size;
  std::string path = "auto";
  std::string color = "lit";
  std::string against = "file";  // the error view's reference: a method, or the file's own normals
  double error_scale = 0;        // the top of the error view's colour bar in degrees; 0: the largest error
  std::vector<std::string> edges;
  std::string view;  // empty: the preview's iso view without a scene, the scene's camera with one
  bool explain = false;
};

// --color, --against, --error-scale, --edges into the scene.
void set_color_view(const RenderOptions& options, shading::Scene& scene) {
  if (options.color == "normals")
    scene.color = shading::ColorMode::normals;
  else if (options.color == "status")
    scene.color = shading::ColorMode::status;
  else if (options.color == "error")
    scene.color = shading::ColorMode::error;
  else if (options.color == "confidence")
    scene.color = shading::ColorMode::confidence;
  else if (options.color != "lit")
    throw CLI::ValidationError("--color", "expected lit, normals, status, error or confidence");
  // Unlit colours need no per-pixel lighting: interpolated per vertex they are the same picture.
  if (scene.color != shading::ColorMode::lit && scene.shading == shading::ShadingMode::phong)
    scene.shading = shading::ShadingMode::gouraud;
  if (options.against != "file") {
    const std::optional<Weighting> method = parse_weighting(options.against);
    if (!method) throw CLI::ValidationError("--against", unknown_method_message(options.against) + " (or file)");
    scene.error_reference.method = method;
  }
  scene.error_reference.scale_degrees = options.error_scale;
  for (const std::string& kind : options.edges) {
    const bool all = kind == "all";
    if (!all && kind != "sharp" && kind != "boundary" && kind != "non-manifold")
      throw CLI::ValidationError("--edges", "expected sharp, boundary, non-manifold or all, not '" + kind + "'");
    scene.edges.sharp = scene.edges.sharp || all || kind == "sharp";
    scene.edges.boundary = scene.edges.boundary || all || kind == "boundary";
    scene.edges.non_manifold = scene.edges.non_manifold || all || kind == "non-manifold";
  }
}

// --size's WIDTHxHEIGHT, each side within the scene file's limits; nothing else in the text (no sign, no
// spaces), and digits past int's range are refused, not wrapped.
std::optional<std::pair<int, int>> parse_size(std::string_view text) {
  int width = 0, height = 0;
  const char* end = text.data() + text.size();
  const auto [x, width_error] = std::from_chars(text.data(), end, width);
  if (width_error != std::errc() || x == end || *x != 'x') return std::nullopt;
  const auto [rest, height_error] = std::from_chars(x + 1, end, height);
  if (height_error != std::errc() || rest != end) return std::nullopt;
  if (width < 1 || height < 1 || width > shading::max_image_side || height > shading::max_image_side)
    return std::nullopt;
  return std::pair{width, height};
}

std::string counted(const char* label, std::size_t count) {
  return std::string(label) + " " + std::to_string(count);
}

// The status view's legend, the error view's colour bar, the edge lines' legend: in white over a dark
// background, black over a light one.
void annotate(const shading::Scene& scene, const shading::NormalsComputed& c, shading::Image& image) {
  const auto& b = scene.background;
  const std::uint32_t text = 0.3 * b[0] + 0.59 * b[1] + 0.11 * b[2] < 0.5 ? 0xffffffffu : 0x000000ffu;
  std::vector<shading::LegendEntry> legend;
  if (scene.color == shading::ColorMode::status) {
    legend.push_back({shading::status_color(NormalStatus::fallback), counted("fallback", c.fallback_vertices)});
    legend.push_back({shading::status_color(NormalStatus::undefined), counted("undefined", c.undefined_vertices)});
    legend.push_back({shading::status_color(NormalStatus::isolated), counted("isolated", c.isolated_vertices)});
    legend.push_back({shading::degenerate_face_color, counted("degenerate faces", c.degenerate_faces)});
  }
  if (scene.edges.sharp) legend.push_back({shading::edge_color(EdgeKind::crease), counted("sharp", c.sharp_lines)});
  if (scene.edges.boundary)
    legend.push_back({shading::edge_color(EdgeKind::boundary), counted("boundary", c.boundary_lines)});
  if (scene.edges.non_manifold)
    legend.push_back({shading::edge_color(EdgeKind::non_manifold), counted("non-manifold", c.non_manifold_lines)});
  shading::draw_legend(image, legend, text);
  if (scene.color == shading::ColorMode::error || scene.color == shading::ColorMode::confidence) {
    char label[64];
    std::snprintf(label, sizeof label, "%.3g DEG", c.error_scale_degrees);
    shading::draw_colour_bar(image, label, text);
  }
}

int run_render(const RenderOptions& options) {
  if (options.input.empty() && options.scene_file.empty())
    throw CLI::ValidationError("render", "give a mesh IN, a --scene, or both");
  shading::Scene scene =
      options.scene_file.empty() ? shading::notes_example_scene() : shading::load_scene(options.scene_file);
  if (!options.input.empty()) {
    // The mesh replaces the scene's objects, framed in the unit sphere the default camera looks at.
    shading::SceneObject object;
    object.source.mesh_path = options.input;
    object.fit_to_unit_sphere = true;
    object.front = object.back = scene.objects.empty() ? shading::notes_material() : scene.objects.front().front;
    scene.objects = {object};
  }
  if (options.shading == "flat")
    scene.shading = shading::ShadingMode::flat;
  else if (options.shading == "gouraud")
    scene.shading = shading::ShadingMode::gouraud;
  else if (options.shading == "phong")
    scene.shading = shading::ShadingMode::phong;
  else if (!options.shading.empty())
    throw CLI::ValidationError("--shading", "expected flat, gouraud or phong");
  if (options.specular == "phong")
    scene.specular_model = shading::SpecularModel::phong;
  else if (options.specular == "blinn")
    scene.specular_model = shading::SpecularModel::blinn;
  else if (!options.specular.empty())
    throw CLI::ValidationError("--specular", "expected phong or blinn");
  if (options.normals_given) {
    // Normals options on the command line replace the scene's request; a method or crease means computed
    // normals instead of a file's own.
    NormalsOptions chosen = options.normals;
    scene.exact_normals = chosen.method == "exact";
    if (scene.exact_normals) chosen.method = "angle";
    scene.normals = normals_request(chosen, 0);
    scene.normals.keep_existing = !options.normals_computed;
  }
  if (!options.size.empty()) {
    const std::optional<std::pair<int, int>> size = parse_size(options.size);
    if (!size)
      throw CLI::ValidationError("--size", "expected WIDTHxHEIGHT, each from 1 to " +
                                               std::to_string(shading::max_image_side) + " pixels, e.g. 1024x768");
    std::tie(scene.camera.width, scene.camera.height) = *size;
  }

  if (!options.view.empty() || options.scene_file.empty()) {
    const std::optional<shading::ViewAngles> view =
        shading::parse_view(options.view.empty() ? std::string_view("iso") : std::string_view(options.view));
    if (!view) throw CLI::ValidationError("--view", std::string("expected ") + shading::view_names);
    shading::look_from(scene, *view);
  }
  set_color_view(options, scene);
  const shading::EffectPlan plan = shading::make_plan(scene);
  shading::RenderPath path;
  if (options.path == "shader" && scene.color != shading::ColorMode::lit)
    throw CLI::ValidationError("--path",
                               "--color " + options.color + " is drawn by the fixed function: give --path auto");
  if (options.path == "shader")
    path = shading::RenderPath::shader;
  else if (options.path == "fixed-function")
    path = shading::RenderPath::fixed_function;
  else if (options.path == "auto" && scene.color != shading::ColorMode::lit)
    path = shading::RenderPath::fixed_function;  // unlit colours are drawn by the fixed function
  else if (options.path == "auto")
    path = plan.per_pixel || (plan.specular && plan.specular_model == shading::SpecularModel::phong)
               ? shading::RenderPath::shader
               : shading::RenderPath::fixed_function;
  else
    throw CLI::ValidationError("--path", "expected auto, fixed-function or shader");

  shading::NormalsComputed computed;
  const auto objects = shading::prepare_objects(scene, plan, &computed);
  if (options.explain) {
    std::printf("%s", plan.explain().c_str());
    std::printf("path               %s\n", path == shading::RenderPath::shader
                                               ? "shader (GLSL generated for this plan)"
                                               : "fixed function (glLight, glMaterial)");
    std::printf("normals computed   %zu face, %zu vertex, %zu corner, %zu exact; from the file %zu; sharp edges %zu\n",
                computed.face, computed.vertex, computed.corner, computed.exact, computed.file, computed.sharp_edges);
  }
  shading::Image image = shading::render(scene, plan, objects, path);
  annotate(scene, computed, image);
  shading::write_png(options.output, image);
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& app) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* sub = app.add_subcommand("render", "Render a mesh or a scene with the local illumination model to PNG");
  sub->add_option("IN", options->input, "Mesh to render (replaces the scene's objects)");
  sub->add_option("--scene", options->scene_file, "Scene file (JSON; see data/scenes/example.json)");
  sub->add_option("--shading", options->shading, "flat | gouraud | phong (default: the scene's, gouraud)");
  sub->add_option("--specular", options->specular, "phong (v.r) | blinn (n.h) (default: the scene's, blinn)");
  NormalsOptionSet set;
  set.exact = true;
  set.sharp_edge_file = false;  // its indices name one file's vertices; a scene has several
  const NormalsOptionHandles normals = add_normals_options(*sub, options->normals, set);
  sub->add_option("-o,--output", options->output, "Output PNG")->required();
  sub->add_option("--size", options->size, "Image size WIDTHxHEIGHT (default: the scene's, 512x512)");
  sub->add_option("--path", options->path, "auto | fixed-function | shader")->capture_default_str();
  sub->add_option(
         "--color", options->color,
         "lit (the lighting) | normals (0.5 n + 0.5 of the world-space unit normal, unlit) | status (each "
         "vertex's: fallback, undefined, isolated; degenerate faces; with a legend) | error (the angle to "
         "--against, as a heat map with a colour bar in degrees) | confidence (each vertex's estimated error of the "
         "computed normals, the same way)")
      ->capture_default_str();
  sub->add_option("--against", options->against,
                  "The error view's reference: a method (the same options otherwise), or 'file' (its own normals)")
      ->capture_default_str();
  sub->add_option("--error-scale", options->error_scale,
                  "The error view's colour bar tops out at this many degrees (0: the largest error)")
      ->check(number_in(0, 180));
  sub->add_option("--edges", options->edges,
                  "Draw these edges as lines: sharp, boundary, non-manifold, all (repeat or separate by commas)")
      ->delimiter(',');
  sub->add_option("--view", options->view,
                  std::string("Where to look from: ") + shading::view_names +
                      " (default without a scene: iso; the mesh fills the frame, the light turns with the view)");
  sub->add_flag("--explain", options->explain, "Print the effects in play, on or off, and why");
  sub->footer(
      "A mesh file's own normals are shown where it has them; --weighting or --crease computes them instead.\n"
      "Methods:\n" +
      method_help());
  return [options, normals] {
    options->normals_computed = normals.method->count() > 0 || normals.crease->count() > 0;
    options->normals_given = normals.any_given();
    return run_render(*options);
  };
}

}  // namespace normals::cli
