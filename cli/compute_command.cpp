// `normals compute IN -o OUT`: read a mesh, compute its normals, write it back with them.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "normals/io/io_error.h"
#include "normals/io/mesh_file.h"
#include "normals/vertex_normals.h"

namespace normals::cli {
namespace {

struct ComputeOptions {
  std::string input;
  std::string output;
  bool in_place = false;
  std::string format;
  std::string weighting = "angle";
  int threads = 0;
  bool stats = false;
  bool binary = false;
  bool ascii = false;
  bool quiet = false;
  bool keep_existing = false;
};

constexpr std::size_t max_warnings_shown = 10;

double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

int run_compute(const ComputeOptions& options) {
  if (options.in_place == !options.output.empty())
    throw CLI::ValidationError("compute", "give exactly one of -o OUT and --in-place");
  const std::string output = options.in_place ? options.input : options.output;
  if (options.in_place && options.input == "-")
    throw CLI::ValidationError("--in-place", "needs a file, not standard input");

  std::optional<io::FileFormat> format;
  if (!options.format.empty())
    format = io::parse_file_format(options.format);
  else if (output != "-")
    format = io::format_from_extension(output);
  if (!format) {
    throw CLI::ValidationError(
        "-o", output == "-" ? "writing to standard output needs --format obj|ply"
                            : "cannot tell the output format from '" + output + "' (use .obj or .ply, or --format)");
  }
  if (!io::can_write_normals(*format))
    throw CLI::ValidationError(
        "-o", std::string(io::to_string(*format)) + " cannot carry vertex normals: write .obj or .ply");
  const auto weighting = parse_weighting(options.weighting);
  if (!weighting) throw CLI::ValidationError("--weighting", "unknown weighting '" + options.weighting + "'");

  auto start = std::chrono::steady_clock::now();
  const io::MeshFile file = io::read_mesh_file(options.input);
  const double read_ms = milliseconds_since(start);
  if (!options.quiet) {
    for (std::size_t i = 0; i < file.warnings.size() && i < max_warnings_shown; ++i)
      std::fprintf(stderr, "warning: %s:%s\n", options.input.c_str(), file.warnings[i].c_str());
    if (file.warnings.size() > max_warnings_shown)
      std::fprintf(stderr, "warning: %s: %zu more warnings\n", options.input.c_str(),
                   file.warnings.size() - max_warnings_shown);
  }

  start = std::chrono::steady_clock::now();
  const PolygonMesh& mesh = file.mesh();
  const MeshView<double> mesh_view = view(mesh);
  const VertexCorners adjacency = build_vertex_corners(mesh_view);
  std::vector<Vec3d> vertex_normals(mesh.vertex_count());
  const NormalsReport report =
      per_vertex_normals(mesh_view, adjacency, {*weighting, options.threads}, std::span(vertex_normals));
  io::KeptNormals kept;
  if (options.keep_existing) {
    kept = io::keep_existing_normals(file, vertex_normals);
  } else {
    kept.normals.values = std::move(vertex_normals);
  }
  const io::NormalsAttribute& normals = kept.normals;
  const double compute_ms = milliseconds_since(start);

  start = std::chrono::steady_clock::now();
  io::WriteOptions write_options;
  if (options.binary) write_options.ply_encoding = io::PlyEncoding::binary_little_endian;
  if (options.ascii) write_options.ply_encoding = io::PlyEncoding::ascii;
  io::write_mesh_file(output, file, *format, normals, write_options);
  const double write_ms = milliseconds_since(start);

  if (options.stats) {
    for (const std::string& note : file.notes) std::fprintf(stderr, "%s\n", note.c_str());
    const char* unit = std::holds_alternative<io::ObjDocument>(file.document) ? "corners" : "vertices";
    const std::string keep_line = options.keep_existing ? "kept normals " + std::to_string(kept.kept) + " " + unit +
                                                              ", computed " + std::to_string(kept.computed) + "\n"
                                                        : std::string();
    std::fprintf(stderr,
                 "vertices %zu, faces %zu, corners %zu\n"
                 "weighting %s\n"
                 "degenerate faces %zu\n"
                 "fallback vertices %zu\n"
                 "undefined vertices %zu\n"
                 "isolated vertices %zu\n"
                 "warnings %zu\n"
                 "%s"
                 "time read %.1f ms, compute %.1f ms, write %.1f ms\n",
                 mesh.vertex_count(), mesh.face_count(), mesh.corner_count(), options.weighting.c_str(),
                 report.degenerate_faces, report.fallback_vertices, report.undefined_vertices, report.isolated_vertices,
                 file.warnings.size(), keep_line.c_str(), read_ms, compute_ms, write_ms);
  }
  return 0;
}

}  // namespace

Command add_compute_command(CLI::App& app) {
  auto options = std::make_shared<ComputeOptions>();
  CLI::App* command = app.add_subcommand("compute", "Compute vertex normals and write the mesh back with them");
  command->add_option("input", options->input, "Input mesh: .obj, .ply or .off ('-' for standard input)")->required();
  command->add_option("-o,--output", options->output,
                      "Output mesh: .obj or .ply by extension ('-' for standard output)");
  command->add_flag("--in-place", options->in_place, "Write over the input (atomically, through a temporary file)");
  command->add_option("--format", options->format, "Output format when the extension does not tell")
      ->check(CLI::IsMember({"obj", "ply"}));
  command->add_option("-w,--weighting", options->weighting, "Vertex weighting: uniform, area, angle or max")
      ->check(CLI::IsMember({"uniform", "area", "angle", "max"}))
      ->capture_default_str();
  command
      ->add_option("--threads", options->threads, "Worker threads (0: all cores); results are identical for any count")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_flag("--stats", options->stats,
                    "Print counts (degenerate faces, fallback vertices, ...) and timings to stderr");
  auto* binary = command->add_flag("--binary", options->binary, "Write PLY as binary little-endian");
  command->add_flag("--ascii", options->ascii, "Write PLY as ascii")->excludes(binary);
  command->add_flag("--keep-existing", options->keep_existing,
                    "Keep the file's own normals where it has them; compute only the missing ones");
  command->add_flag("-q,--quiet", options->quiet, "No warnings on stderr");
  return [command, options] { return run_compute(*options); };
}

}  // namespace normals::cli
