// `normals generate SURFACE -o OUT`: a tessellated analytic surface, with its exact normals on request.
#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "normals/io/mesh_file.h"
#include "normals/io/sharp_edges.h"
#include "normals/surfaces/tessellate.h"
#include "parameters.h"

namespace normals::cli {
namespace {

struct GenerateOptions {
  std::string surface;
  std::vector<std::string> parameters;
  std::string tessellation = "uv";
  int resolution = 32;
  double jitter = 0.2;
  std::uint64_t seed = 1;
  bool exact_normals = false;
  bool float_positions = false;
  std::string output;
  std::string format;
  bool quiet = false;
};

// Exact normals per vertex where every vertex has one; per corner (the crease's sides apart) otherwise.
io::NormalsAttribute exact_normals(const surfaces::TessellatedSurface& t) {
  if (t.undefined_vertices == 0) return {t.vertex_normals, {}};
  return io::deduplicate_corner_normals(t.corner_normals);
}

// Positions rounded to float, refused where float cannot hold the surface: a coordinate past float's range
// (a sphere of radius 1e39 was written with infinite ones) or a surface so small that its coordinates fall
// among float's subnormals, which lose precision down to zero (radius 1e-46: every vertex at the origin).
void round_to_float(std::vector<Vec3d>& positions) {
  if (!float_holds(bounding_box(positions)))
    throw CLI::ValidationError("--float-positions",
                               "the surface's size or position lies beyond float's range "
                               "(about 1e-31 to 3e38): rescale it or write double positions");
  for (Vec3d& p : positions) p = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
}

int run_generate(const GenerateOptions& options) {
  const auto kind = surfaces::parse_tessellation(options.tessellation);
  if (!kind) throw CLI::ValidationError("--tessellation", "unknown tessellation '" + options.tessellation + "'");
  std::optional<io::FileFormat> format =
      options.format.empty() ? io::format_from_extension(options.output) : io::parse_file_format(options.format);
  if (!format || (*format != io::FileFormat::obj && *format != io::FileFormat::ply))
    throw CLI::ValidationError("-o", "generate writes .obj or .ply (or give --format obj|ply)");
  if (!(options.jitter >= 0 && options.jitter < 0.25)) throw CLI::ValidationError("--jitter", "must lie in [0, 0.25)");
  const auto surface = [&] {
    try {
      return surfaces::make_surface(options.surface, parse_parameters(options.parameters, "--param"));
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--param", e.what());
    }
  }();
  surfaces::TessellatedSurface t = surfaces::tessellate(
      *surface, {.kind = *kind, .resolution = options.resolution, .jitter = options.jitter, .seed = options.seed});
  if (options.float_positions) round_to_float(t.mesh.positions);
  const io::MeshFile file = io::make_mesh_file(t.mesh, *format);
  io::write_mesh_file(options.output, file, *format, options.exact_normals ? exact_normals(t) : io::NormalsAttribute{});
  if (!options.quiet)
    std::fprintf(stderr, "%s, %s N=%d: %zu vertices, %zu triangles, %zu without an exact normal\n",
                 surface->describe().c_str(), options.tessellation.c_str(), options.resolution, t.mesh.vertex_count(),
                 t.mesh.face_count(), t.undefined_vertices);
  return 0;
}

}  // namespace

Command add_generate_command(CLI::App& app) {
  auto options = std::make_shared<GenerateOptions>();
  CLI::App* sub = app.add_subcommand("generate", "Write a tessellated analytic surface (exact normals on request)");
  const std::string names = join_names(surfaces::surface_names());
  sub->add_option("surface", options->surface, "Surface: " + names)->required();
  sub->add_option("--param", options->parameters, "Surface parameter NAME=VALUE (repeatable), e.g. R=1 r=0.4");
  sub->add_option("--tessellation", options->tessellation, "uv | ico | irregular")->capture_default_str();
  sub->add_option("--resolution", options->resolution, "Edges around the longest closed loop")
      ->check(CLI::Range(3, surfaces::max_resolution))
      ->capture_default_str();
  sub->add_option("--jitter", options->jitter, "irregular: jitter as a fraction of a cell, in [0, 0.25)")
      ->capture_default_str();
  sub->add_option("--seed", options->seed, "irregular: random seed")->capture_default_str();
  sub->add_flag("--exact-normals", options->exact_normals,
                "Write the exact normals (per corner where a vertex has none: rims, apex)");
  sub->add_flag("--float-positions", options->float_positions,
                "Round positions to float (a PLY gets float x, y, z, as most scanned files have)");
  sub->add_option("-o,--output", options->output, "Output .obj or .ply ('-' with --format)")->required();
  sub->add_option("--format", options->format, "obj | ply (default: by the output's extension)");
  sub->add_flag("-q,--quiet", options->quiet, "No summary on stderr");
  return [options] { return run_generate(*options); };
}

}  // namespace normals::cli
