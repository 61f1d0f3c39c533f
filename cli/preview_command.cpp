// `normals preview IN -o SHEET.png`: one labelled sheet showing what the normals of a mesh do.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "normals/io/mesh_file.h"
#include "normals/methods.h"
#include "normals/shading/image.h"
#include "normals/shading/preview.h"
#include "normals_options.h"

namespace normals::cli {
namespace {

struct PreviewCommandOptions {
  std::string input;
  std::string output;
  int size = 1024;
  std::string view = "iso";
  NormalsOptions normals;
};

int run_preview(const PreviewCommandOptions& options) {
  auto file = std::make_shared<const io::MeshFile>(
      io::read_mesh_file(options.input, std::nullopt, {}, options.normals.threads));
  shading::PreviewOptions preview;
  preview.panel_size = options.size;
  NormalsOptions chosen = options.normals;
  preview.crease_degrees = chosen.crease.value_or(30.0);
  chosen.crease.reset();
  preview.request = normals_request(chosen, file->mesh().vertex_count());
  const std::optional<shading::ViewAngles> view = shading::parse_view(options.view);
  if (!view) throw CLI::ValidationError("--view", std::string("expected ") + shading::view_names);
  preview.view = *view;
  const std::size_t slash = options.input.find_last_of('/');
  preview.title = slash == std::string::npos ? options.input : options.input.substr(slash + 1);
  const shading::Preview result = shading::make_preview(std::move(file), preview);
  shading::write_png(options.output, result.sheet);
  const shading::PreviewCounts& c = result.counts;
  std::printf(
      "%s: %zu vertices, %zu faces; at %g degrees %zu sharp and %zu boundary edges; %zu fallback, "
      "%zu undefined, %zu isolated vertices\n",
      options.output.c_str(), c.vertices, c.faces, preview.crease_degrees, c.sharp_edges, c.boundary_edges,
      c.fallback_vertices, c.undefined_vertices, c.isolated_vertices);
  return 0;
}

}  // namespace

Command add_preview_command(CLI::App& app) {
  auto options = std::make_shared<PreviewCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "preview", "One labelled PNG sheet: flat, smooth, crease-aware (edges drawn), normals as colours, counts");
  sub->add_option("IN", options->input, "Mesh file")->required();
  sub->add_option("-o,--output", options->output, "Output PNG")->required();
  sub->add_option("--size", options->size, "Pixels per panel (the sheet is two panels wide)")
      ->capture_default_str()
      ->check(CLI::Range(64, 4096));
  sub->add_option("--view", options->view, std::string("Where to look from: ") + shading::view_names)
      ->capture_default_str();
  add_normals_options(*sub, options->normals);
  sub->footer("--crease is the crease-aware panel's angle (default 30); the smooth panel has none.\nMethods:\n" +
              method_help());
  return [options] { return run_preview(*options); };
}

}  // namespace normals::cli
