// `normals compute IN -o OUT`: read a mesh, compute its normals, write it back with them.
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "normals/io/file_io.h"
#include "normals/io/file_normals.h"
#include "normals/io/mesh_file.h"
#include "normals/methods.h"
#include "normals_options.h"
#include "progress_bar.h"

namespace normals::cli {
namespace {

struct ComputeOptions {
  std::string input;
  std::string output;
  bool in_place = false;
  std::string format;
  NormalsOptions normals;
  bool stats = false;
  bool binary = false;
  bool ascii = false;
  bool quiet = false;
  bool keep_existing = false;
  bool write_oriented = false;
  bool confidence = false;
};

constexpr std::size_t max_warnings_shown = 10;

double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

io::FileFormat output_format(const ComputeOptions& options, const std::string& output) {
  std::optional<io::FileFormat> format;
  if (!options.format.empty())
    format = io::parse_file_format(options.format);
  else if (output != "-")
    format = io::format_from_extension(output);
  if (!format) {
    throw CLI::ValidationError("-o", output == "-" ? "writing to standard output needs --format obj|ply|gltf|glb"
                                                   : "cannot tell the output format from '" + output +
                                                         "' (use .obj, .ply, .gltf or .glb, or --format)");
  }
  if (!io::can_write_normals(*format)) throw CLI::ValidationError("-o", io::cannot_write_normals_message(*format));
  return *format;
}

void print_warnings(const io::MeshFile& file, const std::string& input) {
  for (std::size_t i = 0; i < file.warnings.size() && i < max_warnings_shown; ++i)
    std::fprintf(stderr, "warning: %s:%s\n", input.c_str(), file.warnings[i].c_str());
  if (file.warnings.size() > max_warnings_shown)
    std::fprintf(stderr, "warning: %s: %zu more warnings\n", input.c_str(), file.warnings.size() - max_warnings_shown);
}

// --stats with --confidence: how the estimated errors are distributed, and how they were estimated.
std::string error_distribution(std::vector<float> errors, const NormalErrorReport& report) {
  if (errors.empty()) return "estimated error: no vertices\n";
  std::sort(errors.begin(), errors.end());
  const auto at = [&](double q) {
    return errors[static_cast<std::size_t>(q * static_cast<double>(errors.size() - 1))];
  };
  char text[256];
  std::snprintf(text, sizeof text,
                "estimated error (degrees): median %.3g, p90 %.3g, p99 %.3g, max %.3g\n"
                "  modelled %zu, cone of faces %zu, no normal %zu\n",
                at(0.5), at(0.9), at(0.99), static_cast<double>(errors.back()), report.modelled, report.coned,
                report.undefined);
  return text;
}

int run_compute(const ComputeOptions& options) {
  if (options.in_place == !options.output.empty())
    throw CLI::ValidationError("compute", "give exactly one of -o OUT and --in-place");
  if (options.in_place && options.input == "-")
    throw CLI::ValidationError("--in-place", "needs a file, not standard input");
  const std::string output = options.in_place ? options.input : options.output;
  if (!options.in_place && io::same_file(options.input, output))
    throw CLI::ValidationError("-o", "'" + output + "' is the input file: give --in-place to overwrite it");
  const io::FileFormat format = output_format(options, output);
  if (options.write_oriented && !options.normals.orient)
    throw CLI::ValidationError("--write-oriented", "needs --orient");
  if (options.confidence && !io::can_write_normal_errors(format))
    throw CLI::ValidationError("--confidence", std::string(io::to_string(format)) +
                                                   " cannot carry a value per vertex beside the normal: write .ply "
                                                   "(property normal_error) or .gltf/.glb (attribute _NORMAL_ERROR)");
  if (options.confidence && options.keep_existing)
    throw CLI::ValidationError("--confidence", "estimates computed normals: not with --keep-existing");

  auto start = std::chrono::steady_clock::now();
  io::MeshFile file = [&] {
    ProgressBar bar("reading " + options.input, options.quiet);
    return io::read_mesh_file(
        options.input, std::nullopt, [&](std::size_t done, std::size_t total) { bar.update(done, total); },
        options.normals.threads);
  }();
  const double read_ms = milliseconds_since(start);
  if (!options.quiet) print_warnings(file, options.input);
#ifdef __GLIBC__
  // The reader's freed arrays (a part's copies, the references a document need not hold) lie between the
  // document's, where the heap kept for reuse (main.cpp) leaves them resident while later arrays, larger, go
  // above: given back now (the 2.6M-vertex OBJ's peak 453 -> 373 MiB).
  malloc_trim(0);
#endif

  start = std::chrono::steady_clock::now();
  io::NormalsRequest request = normals_request(options.normals, file.mesh().vertex_count());
  request.keep_existing = options.keep_existing;
  request.estimate_errors = options.confidence;
  io::FileNormals computed = io::compute_file_normals(file, request);
  if (options.write_oriented) io::apply_orientation(file, computed);
  if (const std::size_t n = computed.report.listed_non_edges; n && !options.quiet) {
    const auto [a, b] = computed.report.first_listed_non_edge;
    std::fprintf(stderr,
                 "warning: %s: %zu of the %zu listed edges join vertices no face joins (the first: %u %u); "
                 "they change nothing (vertex indices are 0-based)\n",
                 options.normals.sharp_edges_file.c_str(), n, computed.report.listed_edges, a, b);
  }
  const double compute_ms = milliseconds_since(start);

  start = std::chrono::steady_clock::now();
  io::WriteOptions write_options;
  if (options.binary) write_options.ply_encoding = io::PlyEncoding::binary_little_endian;
  if (options.ascii) write_options.ply_encoding = io::PlyEncoding::ascii;
  std::vector<std::string> not_carried;
  write_options.not_carried = &not_carried;
  write_options.normal_errors = computed.vertex_errors;
  io::write_mesh_file(output, file, format, computed.normals, write_options);
  if (!options.quiet)
    for (const std::string& line : not_carried) std::fprintf(stderr, "warning: %s: %s\n", output.c_str(), line.c_str());
  const double write_ms = milliseconds_since(start);

  if (options.stats) {
    std::string text;
    for (const std::string& note : file.notes) text += note + "\n";
    const PolygonMesh& mesh = file.mesh();
    text += "vertices " + std::to_string(mesh.vertex_count()) + ", faces " + std::to_string(mesh.face_count()) +
            ", corners " + std::to_string(mesh.corner_count()) + "\n";
    text += io::report_lines(computed.report, options.keep_existing);
    if (options.confidence) text += error_distribution(computed.vertex_errors, computed.report.errors);
    text += "warnings " + std::to_string(file.warnings.size()) + "\n";
    char times[128];
    std::snprintf(times, sizeof times, "time read %.1f ms, compute %.1f ms, write %.1f ms\n", read_ms, compute_ms,
                  write_ms);
    std::fputs((text + times).c_str(), stderr);
  }
  return 0;
}

}  // namespace

Command add_compute_command(CLI::App& app) {
  auto options = std::make_shared<ComputeOptions>();
  CLI::App* command = app.add_subcommand("compute", "Compute normals and write the mesh back with them");
  command->add_option("input", options->input, "Input mesh ('-' for standard input)")->required();
  command->add_option("-o,--output", options->output,
                      "Output mesh, format by extension ('-' for standard output, with --format)");
  command->add_flag("--in-place", options->in_place, "Write over the input (atomically, through a temporary file)");
  command->add_option("--format", options->format, "Output format when the extension does not tell")
      ->check(CLI::IsMember({"obj", "ply", "gltf", "glb"}));
  add_normals_options(*command, options->normals);
  command->add_flag("--stats", options->stats,
                    "Print counts (degenerate faces, sharp edges, fans, ...) and timings to stderr");
  auto* binary = command->add_flag("--binary", options->binary, "Write PLY as binary little-endian");
  command->add_flag("--ascii", options->ascii, "Write PLY as ascii")->excludes(binary);
  command->add_flag("--keep-existing", options->keep_existing,
                    "Keep the file's own normals where it has them; compute only the missing ones");
  command->add_flag("--write-oriented", options->write_oriented, "With --orient: also write the faces reoriented");
  command->add_flag("--confidence", options->confidence,
                    "Also write each vertex's estimated normal error in degrees (PLY property normal_error, glTF "
                    "attribute _NORMAL_ERROR; OBJ cannot carry it)");
  command->add_flag("-q,--quiet", options->quiet, "No warnings on stderr");
  command->footer(
      io::formats_help() + "\n\nMethods (--method):\n" + method_help() +
      "\nVertices at the same position are one vertex for the computation (--weld EPS within a tolerance,\n"
      "--no-weld off), so UV and material seams get no shading seam; where the file's own normals differ\n"
      "across such a split the edge stays sharp (an authored hard edge). Without --crease and without sharp\n"
      "edges, one normal per vertex is written; otherwise one per face corner (OBJ: v/vt/vn with\n"
      "deduplicated vn; PLY and glTF: vertices split only where their corners' normals differ).");
  return [command, options] { return run_compute(*options); };
}

}  // namespace normals::cli
