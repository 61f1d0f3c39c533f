#include "normals/io/file_normals.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "huge_pages.h"
#include "normals/io/sharp_edges.h"
#include "normals/unit_frame.h"
#include "normals/weld.h"

namespace normals::io {
namespace {

void check_request(const NormalsRequest& request, std::size_t vertex_count) {
  if (request.crease_degrees && !(*request.crease_degrees >= 0 && *request.crease_degrees <= 180))
    throw std::invalid_argument("crease angle must lie in [0, 180] degrees");
  if (request.weld && !(*request.weld >= 0 && *request.weld <= 1))
    throw std::invalid_argument("weld tolerance must lie in [0, 1] (a fraction of the bounding-box diagonal)");
  for (const auto& [a, b] : request.sharp_edges)
    if (a >= vertex_count || b >= vertex_count)
      throw std::invalid_argument("sharp edge (" + std::to_string(a) + ", " + std::to_string(b) +
                                  "): vertex index out of range (" + std::to_string(vertex_count) + " vertices)");
  if (request.estimate_errors && request.keep_existing)
    throw std::invalid_argument("error estimates are of computed normals: not with keeping the file's own");
}

// Per file vertex, the error estimate of its (representative's) vertex normal on the computed mesh; for the
// automatic method, each vertex's choice into `choices`, for the normals (one model fit per vertex for both).
std::vector<float> vertex_errors_of(const PolygonMesh& mesh, const NormalsRequest& request,
                                    const std::vector<Index>& representative, NormalErrorReport& report,
                                    std::vector<Weighting>& choices) {
  std::vector<float> errors(mesh.vertex_count());
  if (request.method == Weighting::automatic) choices.resize(mesh.vertex_count());
  report = per_vertex_normal_errors(view(mesh), build_vertex_corners(view(mesh), request.threads),
                                    {.method = request.method, .threads = request.threads}, std::span(errors),
                                    std::span(choices));
  if (representative.empty()) return errors;
  std::vector<float> file_errors(representative.size());
  for (std::size_t v = 0; v < representative.size(); ++v) file_errors[v] = errors[representative[v]];
  return file_errors;
}

// Step 1: each vertex's representative, or empty when no two vertices weld. A seam leaves open edges on both
// sides, so a surface whose every edge is paired has none to weld (and two closed pieces that merely touch at
// a point stay apart): it is computed as it is, at the cost of one pass over its corners.
std::vector<Index> weld_representatives(const PolygonMesh& mesh, double relative_tolerance, int threads) {
  if (every_edge_paired(mesh, threads)) return {};
  double tolerance = 0;
  if (relative_tolerance > 0) {
    tolerance = relative_tolerance * bounding_box_diagonal(mesh);
    // A diagonal that overflows (coordinates near the double range) cannot scale a tolerance: weld exactly.
    if (!std::isfinite(tolerance)) tolerance = 0;
  }
  std::vector<Index> representative = weld_vertices(mesh, tolerance);
  for (std::size_t v = 0; v < representative.size(); ++v)
    if (representative[v] != v) return representative;
  return {};
}

// Step 3: every sharp edge of the request's sources, in the computation's vertex indices.
struct Marks {
  std::vector<std::uint32_t> face_smoothing_groups;
  std::vector<std::array<Index, 2>> edges;
};

// How many listed edges join two vertices that no face joins (in the computation's indices, after welding),
// and the first of them into `first`.
std::size_t count_non_edges(std::span<const std::array<Index, 2>> listed, std::span<const Index> face_offsets,
                            std::span<const Index> welded_indices, const std::vector<Index>& representative,
                            std::array<Index, 2>& first) {
  if (listed.empty()) return 0;
  const auto key = [](Index a, Index b) { return std::uint64_t{std::min(a, b)} << 32 | std::max(a, b); };
  const auto welded = [&](Index v) { return representative.empty() ? v : representative[v]; };
  std::vector<std::uint64_t> wanted;
  for (const auto& [a, b] : listed) wanted.push_back(key(welded(a), welded(b)));
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  std::vector<std::uint8_t> found(wanted.size(), 0);
  for (std::size_t f = 0; f + 1 < face_offsets.size(); ++f)
    for (Index c = face_offsets[f]; c < face_offsets[f + 1]; ++c) {
      const Index next = c + 1 == face_offsets[f + 1] ? face_offsets[f] : c + 1;
      const auto at = std::lower_bound(wanted.begin(), wanted.end(), key(welded_indices[c], welded_indices[next]));
      if (at != wanted.end() && *at == key(welded_indices[c], welded_indices[next])) found[at - wanted.begin()] = 1;
    }
  std::size_t missing = 0;
  for (const auto& [a, b] : listed) {
    const auto at = std::lower_bound(wanted.begin(), wanted.end(), key(welded(a), welded(b)));
    if (found[at - wanted.begin()]) continue;
    if (missing++ == 0) first = {a, b};
  }
  return missing;
}

Marks collect_marks(const MeshFile& file, const NormalsRequest& request, std::span<const Index> welded_indices,
                    const std::vector<Index>& representative, FileNormalsReport& report) {
  SharpEdgeSources sources;
  sources.smoothing_groups = request.smoothing_groups;
  sources.ply_edge_element = request.ply_edge_element;
  FileSharpEdges found = find_file_sharp_edges(file, sources);
  Marks marks{std::move(found.face_smoothing_groups), std::move(found.edges)};
  report.ply_edges = found.ply_edges;
  report.listed_edges = request.sharp_edges.size();
  report.listed_non_edges = count_non_edges(request.sharp_edges, file.mesh().face_offsets, welded_indices,
                                            representative, report.first_listed_non_edge);
  marks.edges.insert(marks.edges.end(), request.sharp_edges.begin(), request.sharp_edges.end());
  const bool look = request.sharp_from_normals == SharpFromNormals::all ||
                    (request.sharp_from_normals == SharpFromNormals::splits && !representative.empty());
  if (look) {
    if (const std::optional<NormalsAttribute> own = file_normals(file)) {
      const auto differ = edges_where_normals_differ(file.mesh().face_indices, file.mesh().face_offsets, welded_indices,
                                                     *own, request.sharp_from_normals == SharpFromNormals::splits);
      report.normal_split_edges = differ.size();
      marks.edges.insert(marks.edges.end(), differ.begin(), differ.end());
    }
  }
  if (!representative.empty())
    for (auto& edge : marks.edges) edge = {representative[edge[0]], representative[edge[1]]};
  return marks;
}

// The more severe of two statuses of one vertex's fans (isolated never meets another).
NormalStatus worse(NormalStatus a, NormalStatus b) {
  return static_cast<std::uint8_t>(a) > static_cast<std::uint8_t>(b) ? a : b;
}

// Per file vertex, from one status per corner in the file's corner order.
std::vector<NormalStatus> vertex_status_of(const PolygonMesh& file_mesh, std::span<const NormalStatus> corner_status) {
  std::vector<NormalStatus> status(file_mesh.vertex_count(), NormalStatus::isolated);
  std::vector<std::uint8_t> used(file_mesh.vertex_count(), 0);
  for (std::size_t c = 0; c < file_mesh.corner_count(); ++c) {
    const Index v = file_mesh.face_indices[c];
    status[v] = used[v] ? worse(status[v], corner_status[c]) : corner_status[c];
    used[v] = 1;
  }
  return status;
}

// Step 4 without sharp edges: one normal per vertex, every welded copy taking its representative's.
NormalsAttribute vertex_normals_of(const PolygonMesh& file_mesh, const PolygonMesh& mesh, const NormalsRequest& request,
                                   const std::vector<Index>& representative, std::span<const Weighting> choices,
                                   FileNormals& result) {
  FileNormalsReport& report = result.report;
  NormalsAttribute normals;
  normals::detail::resize_huge(normals.values, mesh.vertex_count());
  std::vector<NormalStatus> status(request.details ? mesh.vertex_count() : 0);
  // Without an adjacency of our own: the library builds only what it needs (less memory for a large file).
  report.vertices = per_vertex_normals(view(mesh), {request.method, request.threads, choices},
                                       std::span(normals.values), std::span(status));
  report.vertices.isolated_vertices -= report.welded_vertices;  // welded away, not isolated in the file
  for (std::size_t v = 0; v < representative.size(); ++v) normals.values[v] = normals.values[representative[v]];
  if (request.details) {
    // Through the corners, as the corner normals give them: a welded copy no face uses is isolated.
    std::vector<NormalStatus> corner_status(mesh.corner_count());
    for (std::size_t c = 0; c < corner_status.size(); ++c) {
      const Index v = file_mesh.face_indices[c];  // not the oriented mesh's corner c, which may be another vertex
      corner_status[c] = status[representative.empty() ? v : representative[v]];
    }
    result.details.vertex_status = vertex_status_of(file_mesh, corner_status);
    // The edges as corner normals classify them (their normals unused: these are the vertex normals').
    const MeshView<double> mesh_view = view(mesh);
    IndexedCornerNormals<double> unused;
    per_corner_normals(mesh_view, build_vertex_corners(mesh_view, request.threads),
                       {request.method, 180.0, request.threads, choices}, {}, unused, nullptr,
                       {{}, &result.details.edges});
  }
  return normals;
}

// The fans as the file's vertices hold them: already so (vertex v's first fan at v) without a weld; a welded
// mesh's fans regrouped by file vertex. Per vertex when no vertex splits.
NormalsAttribute file_attribute(const PolygonMesh& file_mesh, const std::vector<Index>& representative,
                                IndexedCornerNormals<double>&& fans) {
  const bool split = fans.fan_normals.size() != file_mesh.vertex_count();
  NormalsAttribute normals{std::move(fans.fan_normals), std::move(fans.corner_fan)};
  if (!representative.empty()) return group_by_vertex(file_mesh, normals);
  if (!split) normals.corner_values = {};
  return normals;
}

// Step 4 with sharp edges: corner normals, back in the file's corner order. OBJ carries normals per corner
// anyway (one vn line per distinct normal); the formats with one normal per vertex get each vertex's fans,
// per vertex where no vertex splits (so that a glTF keeps its primitives as they are).
NormalsAttribute corner_normals_of(const PolygonMesh& file_mesh, const PolygonMesh& mesh, const Marks& marks,
                                   const NormalsRequest& request, const std::vector<std::uint8_t>& flipped,
                                   const std::vector<Index>& representative, std::span<const Weighting> choices,
                                   bool distinct_only, FileNormals& result) {
  FileNormalsReport& report = result.report;
  const MeshView<double> mesh_view = view(mesh);
  const VertexCorners adjacency = build_vertex_corners(mesh_view, request.threads);
  IndexedCornerNormals<double> fans;
  std::vector<NormalStatus> corner_status(request.details ? mesh.corner_count() : 0);
  report.crease_degrees = request.crease_degrees.value_or(180.0);
  report.corners =
      per_corner_normals(mesh_view, adjacency, {request.method, report.crease_degrees, request.threads, choices},
                         {marks.face_smoothing_groups, marks.edges}, fans, nullptr,
                         {std::span(corner_status), request.details ? &result.details.edges : nullptr});
  report.corners.isolated_vertices -= report.welded_vertices;
  if (!flipped.empty()) {  // an involution
    flip_corner_values(mesh.face_offsets, flipped, fans.corner_fan);
    if (request.details) flip_corner_values(mesh.face_offsets, flipped, corner_status);
  }
  if (request.details) result.details.vertex_status = vertex_status_of(file_mesh, corner_status);
  NormalsAttribute normals = file_attribute(file_mesh, representative, std::move(fans));
  if (distinct_only) normals = deduplicate_normals(file_mesh, normals);
  report.distinct_normals = normals.values.size();
  return normals;
}

std::string line(const char* label, std::size_t value) {
  return std::string(label) + " " + std::to_string(value) + "\n";
}

}  // namespace

FileNormals compute_file_normals(const MeshFile& file, const NormalsRequest& request) {
  const PolygonMesh& file_mesh = file.mesh();
  check_request(request, file_mesh.vertex_count());
  FileNormals result;
  FileNormalsReport& report = result.report;
  report.method = std::string(to_string(request.method));

  // The file's own mesh unless welding or orienting needs another: no copy otherwise.
  std::optional<PolygonMesh> prepared;
  const PolygonMesh* mesh = &file_mesh;
  std::vector<Index> representative;
  if (request.weld) {
    representative = weld_representatives(file_mesh, *request.weld, request.threads);
    for (std::size_t v = 0; v < representative.size(); ++v) report.welded_vertices += representative[v] != v;
    if (!representative.empty()) {
      prepared = welded_connectivity(file_mesh, representative);
      mesh = &*prepared;
    }
  }
  // Step 2: a mesh far from unit size (coordinates beyond about 1e+-60 apart) is computed moved to it, where
  // its areas and volumes are normal doubles; the file keeps its positions.
  if (const std::optional<UnitFrame> frame = unit_frame_of(mesh->positions)) {
    if (!prepared) prepared = file_mesh;
    move_to_frame(prepared->positions, *frame);
    mesh = &*prepared;
  }
  // Sharp edges are vertex pairs, found before orienting changes the corner order.
  const Marks marks = collect_marks(file, request, mesh->face_indices, representative, report);
  if (request.orient) {
    Orientation orientation = orient_faces(*mesh);
    prepared = with_faces_flipped(*mesh, orientation.flipped);
    mesh = &*prepared;
    report.flipped_faces = orientation.flipped_faces;
    report.components = orientation.components;
    report.closed_components = orientation.closed_components;
    report.non_orientable_components = orientation.non_orientable_components;
    result.flipped = std::move(orientation.flipped);
  }

  report.per_corner = request.crease_degrees || !marks.face_smoothing_groups.empty() || !marks.edges.empty();
  // The estimates first: for the automatic method they come with its choices, which the normals then take.
  std::vector<Weighting> choices;
  if (request.estimate_errors)
    result.vertex_errors = vertex_errors_of(*mesh, request, representative, report.errors, choices);
  NormalsAttribute computed = report.per_corner
                                  ? corner_normals_of(file_mesh, *mesh, marks, request, result.flipped, representative,
                                                      choices, file.format == FileFormat::obj, result)
                                  : vertex_normals_of(file_mesh, *mesh, request, representative, choices, result);
  if (request.keep_existing && !has_file_normals(file)) {
    // Nothing of the file's own to keep: every normal is computed.
    report.computed = report.per_corner ? file_mesh.corner_count() : file_mesh.vertex_count();
    report.kept_per_corner = report.per_corner;
    result.normals = std::move(computed);
  } else if (request.keep_existing) {
    KeptNormals kept = keep_existing_normals(file, computed);
    result.normals = std::move(kept.normals);
    report.kept = kept.kept;
    report.computed = kept.computed;
    report.kept_per_corner = result.normals.per_corner();
  } else {
    result.normals = std::move(computed);
  }
  return result;
}

void apply_orientation(MeshFile& file, FileNormals& normals) {
  if (normals.flipped.empty()) return;
  flip_faces(file, normals.flipped);
  if (normals.normals.per_corner())
    flip_corner_values(file.mesh().face_offsets, normals.flipped, normals.normals.corner_values);
}

std::string report_lines(const FileNormalsReport& r, bool keep_existing) {
  std::string text = "weighting " + r.method + "\n";
  text += line("welded vertices", r.welded_vertices);
  if (r.components)
    text += line("flipped faces", r.flipped_faces) + line("components", r.components) +
            line("  closed (turned outward)", r.closed_components) +
            line("  non-orientable", r.non_orientable_components);
  if (!r.per_corner) {
    text += line("degenerate faces", r.vertices.degenerate_faces) +
            line("fallback vertices", r.vertices.fallback_vertices) +
            line("undefined vertices", r.vertices.undefined_vertices) +
            line("isolated vertices", r.vertices.isolated_vertices);
  } else {
    const CornerNormalsReport& c = r.corners;
    char crease[64];
    std::snprintf(crease, sizeof crease, "crease %g degrees\n", r.crease_degrees);
    text += crease + line("degenerate faces", c.degenerate_faces) + line("sharp edges", c.sharp_edges) +
            line("  by crease angle", c.crease_edges) + line("  by smoothing groups", c.smoothing_group_edges) +
            line("  marked", c.marked_edges) + line("  non-manifold", c.non_manifold_edges) +
            line("  inconsistently oriented", c.inconsistent_edges) + line("boundary edges", c.boundary_edges) +
            line("fans", c.fans) + line("split vertices", c.split_vertices) +
            line("distinct normals", r.distinct_normals) + line("fallback fans", c.fallback_fans) +
            line("undefined fans", c.undefined_fans) + line("isolated vertices", c.isolated_vertices);
    if (r.ply_edges) text += line("PLY edge element edges", r.ply_edges);
    if (r.normal_split_edges) text += line("edges where the file's normals differ", r.normal_split_edges);
    if (r.listed_edges) text += line("edges from --sharp-edges", r.listed_edges);
    if (r.listed_non_edges) text += line("listed pairs that are not edges", r.listed_non_edges);
  }
  if (keep_existing)
    text += "kept normals " + std::to_string(r.kept) + (r.kept_per_corner ? " corners" : " vertices") + ", computed " +
            std::to_string(r.computed) + "\n";
  return text;
}

}  // namespace normals::io
