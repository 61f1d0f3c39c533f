// `normals compute IN -o OUT`: read a mesh, compute its normals, write it back with them.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "normals/corner_normals.h"
#include "normals/io/mesh_file.h"
#include "normals/io/sharp_edges.h"
#include "normals/orientation.h"
#include "normals/vertex_normals.h"
#include "normals/weld.h"
#include "progress_bar.h"

namespace normals::cli {
namespace {

struct ComputeOptions {
  std::string input;
  std::string output;
  bool in_place = false;
  std::string format;
  std::string weighting = "angle";
  std::optional<double> crease;
  bool ignore_smoothing_groups = false;
  bool keep_sharp_from_normals = false;
  std::string sharp_edges_file;
  int threads = 0;
  bool stats = false;
  bool binary = false;
  bool ascii = false;
  bool quiet = false;
  bool keep_existing = false;
  std::optional<double> weld;  // relative tolerance; 0 = exact positions
  bool orient = false;
  bool write_oriented = false;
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
    throw CLI::ValidationError(
        "-o", output == "-" ? "writing to standard output needs --format obj|ply"
                            : "cannot tell the output format from '" + output + "' (use .obj or .ply, or --format)");
  }
  if (!io::can_write_normals(*format))
    throw CLI::ValidationError(
        "-o", std::string(io::to_string(*format)) + " cannot carry vertex normals: write .obj or .ply");
  return *format;
}

void print_warnings(const io::MeshFile& file, const std::string& input) {
  for (std::size_t i = 0; i < file.warnings.size() && i < max_warnings_shown; ++i)
    std::fprintf(stderr, "warning: %s:%s\n", input.c_str(), file.warnings[i].c_str());
  if (file.warnings.size() > max_warnings_shown)
    std::fprintf(stderr, "warning: %s: %zu more warnings\n", input.c_str(), file.warnings.size() - max_warnings_shown);
}

std::string line(const char* label, std::size_t value) {
  return std::string(label) + " " + std::to_string(value) + "\n";
}

// The normals and the --stats lines that describe how they came about.
struct Computed {
  io::NormalsAttribute normals;
  std::string stats;
};

// `mesh` is the file's mesh, or its welded and oriented version: same faces and corners, same vertex indices.
// welded_away: vertices merged into another by --weld, which the computation sees as isolated but which get
// their representative's normal in the output.
Computed compute_normals(const io::MeshFile& file, const PolygonMesh& mesh, const ComputeOptions& options,
                         Weighting weighting, std::size_t welded_away) {
  const MeshView<double> mesh_view = view(mesh);

  io::SharpEdgeSources sources;
  sources.smoothing_groups = !options.ignore_smoothing_groups;
  sources.corner_normal_splits = options.keep_sharp_from_normals;
  io::FileSharpEdges marks = io::find_file_sharp_edges(file, sources);
  std::size_t listed = 0;
  if (!options.sharp_edges_file.empty()) {
    const auto from_list = io::read_sharp_edge_list(options.sharp_edges_file, mesh.vertex_count());
    listed = from_list.size();
    marks.edges.insert(marks.edges.end(), from_list.begin(), from_list.end());
  }
  // Corner normals when the surface may be sharp somewhere; plain vertex normals otherwise.
  const bool per_corner = options.crease || !marks.face_smoothing_groups.empty() || !marks.edges.empty();

  Computed result;
  if (!per_corner) {
    result.normals.values.resize(mesh.vertex_count());
    // Without an adjacency of our own: the library builds only what it needs (less memory for a large file).
    const NormalsReport report =
        per_vertex_normals(mesh_view, {weighting, options.threads}, std::span(result.normals.values));
    result.stats = line("degenerate faces", report.degenerate_faces) +
                   line("fallback vertices", report.fallback_vertices) +
                   line("undefined vertices", report.undefined_vertices) +
                   line("isolated vertices", report.isolated_vertices - welded_away);
    return result;
  }
  const VertexCorners adjacency = build_vertex_corners(mesh_view);
  std::vector<Vec3d> corner_normals(mesh.corner_count());
  const CornerNormalsOptions corner_options{weighting, options.crease.value_or(180.0), options.threads};
  const CornerNormalsReport report = per_corner_normals(
      mesh_view, adjacency, corner_options, {marks.face_smoothing_groups, marks.edges}, std::span(corner_normals));
  result.normals = io::deduplicate_corner_normals(corner_normals);
  char crease[64];
  std::snprintf(crease, sizeof crease, "crease %g degrees\n", corner_options.crease_degrees);
  result.stats =
      crease + line("degenerate faces", report.degenerate_faces) + line("sharp edges", report.sharp_edges) +
      line("  by crease angle", report.crease_edges) + line("  by smoothing groups", report.smoothing_group_edges) +
      line("  marked", report.marked_edges) + line("  non-manifold", report.non_manifold_edges) +
      line("  inconsistently oriented", report.inconsistent_edges) + line("boundary edges", report.boundary_edges) +
      line("fans", report.fans) + line("split vertices", report.split_vertices) +
      line("distinct normals", result.normals.values.size()) + line("fallback fans", report.fallback_fans) +
      line("undefined fans", report.undefined_fans) + line("isolated vertices", report.isolated_vertices - welded_away);
  if (marks.ply_edges) result.stats += line("PLY edge element edges", marks.ply_edges);
  if (marks.normal_split_edges) result.stats += line("edges split by the file's normals", marks.normal_split_edges);
  if (listed) result.stats += line("edges from --sharp-edges", listed);
  return result;
}

int run_compute(const ComputeOptions& options) {
  if (options.in_place == !options.output.empty())
    throw CLI::ValidationError("compute", "give exactly one of -o OUT and --in-place");
  if (options.in_place && options.input == "-")
    throw CLI::ValidationError("--in-place", "needs a file, not standard input");
  const std::string output = options.in_place ? options.input : options.output;
  const io::FileFormat format = output_format(options, output);
  const auto weighting = parse_weighting(options.weighting);
  if (!weighting) throw CLI::ValidationError("--weighting", "unknown weighting '" + options.weighting + "'");
  if (options.write_oriented && !options.orient) throw CLI::ValidationError("--write-oriented", "needs --orient");

  auto start = std::chrono::steady_clock::now();
  io::MeshFile file = [&] {
    ProgressBar bar("reading " + options.input, options.quiet);
    return io::read_mesh_file(options.input, std::nullopt,
                              [&](std::size_t done, std::size_t total) { bar.update(done, total); });
  }();
  const double read_ms = milliseconds_since(start);
  if (!options.quiet) print_warnings(file, options.input);

  start = std::chrono::steady_clock::now();
  // Welding and orienting change the connectivity the normals are computed on, never the file's vertices.
  // The file's own mesh unless welding or orienting needs another: no copy otherwise.
  std::optional<PolygonMesh> prepared;
  const PolygonMesh* mesh = &file.mesh();
  std::string preparation;
  std::vector<Index> representative;
  std::size_t welded = 0;
  if (options.weld) {
    const double tolerance = *options.weld * bounding_box_diagonal(*mesh);
    representative = weld_vertices(*mesh, tolerance);
    for (std::size_t v = 0; v < representative.size(); ++v) welded += representative[v] != v;
    prepared = welded_connectivity(*mesh, representative);
    mesh = &*prepared;
    preparation += line("welded vertices", welded);
  }
  Orientation orientation;
  if (options.orient) {
    orientation = orient_faces(*mesh);
    prepared = with_faces_flipped(*mesh, orientation.flipped);
    mesh = &*prepared;
    preparation += line("flipped faces", orientation.flipped_faces) + line("components", orientation.components) +
                   line("  closed (turned outward)", orientation.closed_components) +
                   line("  non-orientable", orientation.non_orientable_components);
    if (options.write_oriented) flip_faces(file, orientation.flipped);
  }
  Computed computed = compute_normals(file, *mesh, options, *weighting, welded);
  computed.stats = preparation + computed.stats;
  if (options.weld && !computed.normals.per_corner()) {
    // Per vertex: every vertex takes its representative's normal.
    for (std::size_t v = 0; v < representative.size(); ++v)
      computed.normals.values[v] = computed.normals.values[representative[v]];
  }
  if (options.orient && !options.write_oriented && computed.normals.per_corner())
    flip_corner_values(file.mesh().face_offsets, orientation.flipped, computed.normals.corner_values);
  io::KeptNormals kept;
  if (options.keep_existing) {
    kept = io::keep_existing_normals(file, computed.normals);
  } else {
    kept.normals = std::move(computed.normals);
  }
  const double compute_ms = milliseconds_since(start);

  start = std::chrono::steady_clock::now();
  io::WriteOptions write_options;
  if (options.binary) write_options.ply_encoding = io::PlyEncoding::binary_little_endian;
  if (options.ascii) write_options.ply_encoding = io::PlyEncoding::ascii;
  io::write_mesh_file(output, file, format, kept.normals, write_options);
  const double write_ms = milliseconds_since(start);

  if (options.stats) {
    std::string text;
    for (const std::string& note : file.notes) text += note + "\n";
    text += "vertices " + std::to_string(mesh->vertex_count()) + ", faces " + std::to_string(mesh->face_count()) +
            ", corners " + std::to_string(mesh->corner_count()) + "\n";
    text += "weighting " + options.weighting + "\n" + computed.stats + line("warnings", file.warnings.size());
    if (options.keep_existing) {
      const char* unit = kept.normals.per_corner() ? "corners" : "vertices";
      text += "kept normals " + std::to_string(kept.kept) + " " + unit + ", computed " + std::to_string(kept.computed) +
              "\n";
    }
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
  command->add_option("input", options->input, "Input mesh: .obj, .ply, .off or .stl ('-' for standard input)")
      ->required();
  command->add_option("-o,--output", options->output,
                      "Output mesh: .obj or .ply by extension ('-' for standard output)");
  command->add_flag("--in-place", options->in_place, "Write over the input (atomically, through a temporary file)");
  command->add_option("--format", options->format, "Output format when the extension does not tell")
      ->check(CLI::IsMember({"obj", "ply", "gltf", "glb"}));
  command->add_option("-w,--weighting", options->weighting, "Weighting: uniform, area, angle or max")
      ->check(CLI::IsMember({"uniform", "area", "angle", "max"}))
      ->capture_default_str();
  command
      ->add_option("--crease", options->crease,
                   "Corner normals: edges whose faces meet at more than DEG degrees are sharp (0: all, 180: none)")
      ->check(CLI::Range(0.0, 180.0));
  command->add_flag("--ignore-smoothing-groups", options->ignore_smoothing_groups,
                    "Do not take OBJ smoothing groups (s) as sharp edges");
  command->add_flag("--keep-sharp-from-normals", options->keep_sharp_from_normals,
                    "Edges where the file's per-corner normals differ stay sharp");
  command->add_option("--sharp-edges", options->sharp_edges_file,
                      "File of sharp edges, one a line: two 0-based vertex indices");
  command
      ->add_option("--threads", options->threads, "Worker threads (0: all cores); results are identical for any count")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_flag("--stats", options->stats,
                    "Print counts (degenerate faces, sharp edges, fans, ...) and timings to stderr");
  auto* binary = command->add_flag("--binary", options->binary, "Write PLY as binary little-endian");
  command->add_flag("--ascii", options->ascii, "Write PLY as ascii")->excludes(binary);
  command->add_flag("--keep-existing", options->keep_existing,
                    "Keep the file's own normals where it has them; compute only the missing ones");
  command
      ->add_option("--weld", options->weld,
                   "Compute over vertices welded by position: exactly, or within EPS times the bounding-box diagonal; "
                   "the output keeps every original vertex")
      ->expected(0, 1)
      ->default_str("0")
      ->check(CLI::Range(0.0, 1.0));
  command->add_flag("--orient", options->orient,
                    "Make faces consistently oriented per connected component (outward when closed) before computing");
  command->add_flag("--write-oriented", options->write_oriented, "With --orient: also write the faces reoriented");
  command->add_flag("-q,--quiet", options->quiet, "No warnings on stderr");
  command->footer(
      "Without --crease and without sharp marks in the file (OBJ smoothing groups, a PLY edge element) or on the\n"
      "command line, one normal per vertex is written; otherwise one per face corner (OBJ: v/vt/vn with\n"
      "deduplicated vn; PLY: vertices split only where their corners' normals differ).");
  return [command, options] { return run_compute(*options); };
}

}  // namespace normals::cli
