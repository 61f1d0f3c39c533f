// `normals demo [-o DIR]`: flat vs smooth vs exact, and the silhouette smooth shading cannot fix, measured.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "commands.h"
#include "normals/io/file_io.h"
#include "normals/shading/demo.h"
#include "normals/shading/sheet.h"
#include "normals_options.h"

namespace normals::cli {
namespace {

struct DemoOptions {
  std::string directory = "out/demo";
  std::string mesh;
  std::optional<double> crease;
  int size = 1024;
};

constexpr int cell = 256;
constexpr int label_height = 28;
constexpr int margin = 150;  // row labels on the left

shading::Image real_mesh_render(const std::string& path, std::optional<double> crease, shading::ShadingMode mode) {
  shading::Scene scene = shading::notes_example_scene();
  scene.camera.width = scene.camera.height = cell;
  scene.camera.eye = {0.9, 0.7, 2.2};
  shading::SceneObject object;
  object.source.mesh_path = path;
  object.fit_to_unit_sphere = true;
  object.front = object.back = shading::notes_material();
  scene.objects = {object};
  scene.shading = mode;
  scene.normals.crease_degrees = crease;
  scene.normals.keep_existing = !crease;
  const shading::EffectPlan plan = shading::make_plan(scene);
  return shading::render(scene, plan, shading::prepare_objects(scene, plan), shading::RenderPath::shader);
}

int run_demo(const DemoOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::filesystem::create_directories(options.directory);
  shading::SphereDemoOptions sphere_options;
  sphere_options.size = options.size;
  const shading::SphereDemo demo = shading::run_sphere_demo(sphere_options);

  // The sheet: columns flat | gouraud | phong | exact; rows the coarse and the fine sphere, and the real mesh.
  const int factor = options.size / cell;
  const bool with_mesh = !options.mesh.empty();
  const int rows = 2 + (with_mesh ? 1 : 0);
  shading::Image sheet =
      shading::make_image(margin + 4 * cell, label_height + rows * (cell + label_height), 0x202020ffu);
  const char* columns[] = {"FLAT", "GOURAUD", "PHONG", "EXACT"};
  for (int c = 0; c < 4; ++c)
    shading::draw_text(sheet, columns[c], margin + c * cell + (cell - shading::text_width(columns[c], 2)) / 2, 7, 2,
                       0xffffffffu);
  const std::size_t coarse = 0, fine = demo.renders.size() - 1;
  int row = 0;
  for (const std::size_t r : {coarse, fine}) {
    const int y = label_height + row * (cell + label_height);
    const std::string label = "SPHERE N=" + std::to_string(sphere_options.resolutions[r]);
    shading::draw_text(sheet, label, 8, y + cell / 2 - 7, 2, 0xffffffffu);
    for (int c = 0; c < 3; ++c)
      shading::paste(sheet, shading::downsample(demo.renders[r][c], factor), margin + c * cell, y);
    shading::paste(sheet, shading::downsample(demo.exact, factor), margin + 3 * cell, y);
    // The measurement under each cell.
    for (int c = 0; c < 3; ++c) {
      const shading::SphereMeasurement& m = demo.measurements[r * 3 + c];
      char text[96];
      std::snprintf(text, sizeof text, "SIL %.1f PX  MEAN %.1f", m.silhouette_deviation, m.interior_mean);
      shading::draw_text(sheet, text, margin + c * cell + 8, y + cell + 8, 1, 0xc0c0c0ffu);
    }
    ++row;
  }
  double largest = 0;
  const shading::Image error_view = shading::normal_error_view("ellipsoid", "irregular", 32, "angle", 512, &largest);
  if (with_mesh) {
    const int y = label_height + row * (cell + label_height);
    const std::string name = std::filesystem::path(options.mesh).stem().string();
    shading::draw_text(sheet, name, 8, y + cell / 2 - 7, 2, 0xffffffffu);
    const shading::ShadingMode modes[] = {shading::ShadingMode::flat, shading::ShadingMode::gouraud,
                                          shading::ShadingMode::phong};
    for (int c = 0; c < 3; ++c)
      shading::paste(sheet, real_mesh_render(options.mesh, options.crease, modes[c]), margin + c * cell, y);
    shading::paste(sheet, shading::downsample(error_view, 2), margin + 3 * cell, y);
    const std::string note = (options.crease ? "CREASE " + std::to_string(static_cast<int>(*options.crease)) + " DEG"
                                             : std::string("VERTEX NORMALS, ANGLE")) +
                             ";  RIGHT: NORMAL ERROR OF AN IRREGULAR ELLIPSOID";
    shading::draw_text(sheet, note, margin + 8, y + cell + 8, 1, 0xc0c0c0ffu);
  }

  const std::filesystem::path dir = options.directory;
  shading::write_png((dir / "sheet.png").string(), sheet);
  shading::write_png((dir / "normal_error.png").string(), error_view);
  const std::string table = shading::measurement_table(demo.measurements);
  io::write_file_atomically((dir / "measurements.md").string(), [&](std::string& out) { out = table; });
  std::printf("%s", table.c_str());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("\nwritten: %s/sheet.png, normal_error.png, measurements.md (%.1f s)\n", options.directory.c_str(),
              seconds);
  return 0;
}

}  // namespace

Command add_demo_command(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  CLI::App* sub = app.add_subcommand(
      "demo", "Flat vs smooth vs exact shading of a sphere, the polygonal silhouette, measured; a comparison sheet");
  sub->add_option("-o,--output", options->directory, "Output directory")->capture_default_str();
  sub->add_option("--mesh", options->mesh, "A real mesh for the sheet's last row (e.g. CGAL's elephant)");
  sub->add_option("--crease", options->crease, "Corner normals with this crease angle for --mesh (degrees)")
      ->check(number_in(0, 180));
  sub->add_option("--size", options->size, "Measurement image size, pixels (a multiple of 256)")
      ->check(CLI::Range(256, 4096))
      ->capture_default_str();
  return [options] {
    if (options->size % cell != 0) throw CLI::ValidationError("--size", "must be a multiple of 256");
    return run_demo(*options);
  };
}

}  // namespace normals::cli
