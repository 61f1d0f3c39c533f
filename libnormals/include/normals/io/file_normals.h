// From a loaded mesh file to the normals it gets: the one decision every command (compute, compare, render,
// demo) takes through this module, so the same request means the same normals everywhere.
//
// The steps, in order:
//   1. weld: vertices at the same position (exactly, or within a tolerance) are one vertex for the
//      computation, so a UV or material seam, where exporters split vertices, never becomes a shading seam;
//      the file's vertices are kept and every copy gets the same normal;
//   2. orient (optional): faces made consistent per connected component (orientation.h);
//   3. sharp edges from every source the request names: the crease angle, OBJ smoothing groups, PLY edge
//      elements, a user's list, and the file's own normals where they differ across an edge. By default only
//      across a welded split: a split whose copies carry different normals is how glTF and PLY files author a
//      hard edge, so it stays sharp; copies that agree (a UV seam) are smooth;
//   4. vertex normals when nothing is sharp, else crease-aware corner normals (corner_normals.h), given per
//      vertex again (but for OBJ, which carries them per corner) wherever every corner of each file vertex
//      got the same normal;
//   5. keep-existing (optional): the file's own normals where it has usable ones.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "normals/corner_normals.h"
#include "normals/io/mesh_file.h"
#include "normals/methods.h"
#include "normals/normal_errors.h"
#include "normals/orientation.h"

namespace normals::io {

// Where the file's own normals mark edges sharp (step 3).
enum class SharpFromNormals {
  off,     // never
  splits,  // where welded copies of a vertex carry normals more than split_normal_degrees apart (default)
  all,     // wherever an edge's two faces have such normals at an endpoint, split or not (OBJ per-corner vn)
};

struct NormalsRequest {
  Weighting method = Weighting::angle;   // a registered method (methods.h)
  std::optional<double> crease_degrees;  // sharp beyond this dihedral angle, in [0, 180]; none: no crease
  bool smoothing_groups = true;          // OBJ `s` groups separate sharp edges
  bool ply_edge_element = true;          // a PLY `edge` element lists sharp edges
  SharpFromNormals sharp_from_normals = SharpFromNormals::splits;
  std::vector<std::array<Index, 2>> sharp_edges;  // more sharp edges, as pairs of the file's vertex indices
  std::optional<double> weld = 0.0;               // weld tolerance, times the bounding-box diagonal; none: no welding
  bool orient = false;                            // make faces consistently oriented before computing
  bool keep_existing = false;                     // keep the file's usable normals, compute only the missing ones
  int threads = 0;                                // worker threads; 0 = all; results are identical for any count
  bool details = false;                           // also return each vertex's status and the edges that are not smooth
  bool estimate_errors = false;  // also each vertex's estimated normal error (normal_errors.h); not with keep_existing
};

// Normals more than this far apart across a welded split (or an edge, with SharpFromNormals::all) make the edge
// sharp: well above the quantisation of 8-bit normals (about 0.5 degrees apart only between different
// normals), far below any hard edge an artist means.
inline constexpr double split_normal_degrees = 0.1;

struct FileNormalsReport {
  std::string method;               // the method's registered name
  std::size_t welded_vertices = 0;  // file vertices that share another's position (step 1)
  std::size_t flipped_faces = 0, components = 0, closed_components = 0, non_orientable_components = 0;
  bool per_corner = false;  // corner normals were computed (something may be sharp)
  double crease_degrees = 180;
  CornerNormalsReport corners;  // per_corner: the fans and sharp edges
  NormalsReport vertices;       // otherwise: the vertex statuses
  std::size_t ply_edges = 0;    // sharp-edge sources, before merging
  std::size_t normal_split_edges = 0;
  std::size_t listed_edges = 0;
  // Listed edges (request.sharp_edges) whose two vertices no face joins, welded copies taken as one: they
  // change nothing (a list written 1-based, or for another mesh). The first of them, as listed.
  std::size_t listed_non_edges = 0;
  std::array<Index, 2> first_listed_non_edge{};
  std::size_t distinct_normals = 0;    // per_corner: distinct corner normals written
  std::size_t kept = 0, computed = 0;  // keep_existing: corners (or vertices) of each kind
  bool kept_per_corner = false;        // keep_existing: whether those counts are of corners
  NormalErrorReport errors;            // estimate_errors: how each vertex was estimated
};

// What the computation found, element by element (NormalsRequest::details), for views that show it.
struct FileNormalsDetails {
  // Per file vertex: isolated where no face uses it, else the worst status of its fans (undefined over
  // fallback over ok); a welded copy that a face uses has its representative's fans.
  std::vector<NormalStatus> vertex_status;
  // Every edge that is not smooth, with why (corner_normals.h), as pairs of file vertex indices (a welded
  // vertex's representative), sorted. Without sharp edges the normals are vertex normals, which smooth across
  // non-manifold and inconsistent edges too; those edges are still listed, as the corner normals classify them.
  std::vector<ClassifiedEdge> edges;
};

struct FileNormals {
  NormalsAttribute normals;  // per file vertex or per corner, in the file's own face order: what the writers take
  std::vector<std::uint8_t> flipped;  // orient: per face, 1 where the computation reversed it
  FileNormalsReport report;
  FileNormalsDetails details;  // request.details only; empty otherwise
  // request.estimate_errors only: per file vertex, the estimated angle in degrees between its vertex normal under
  // the request's method and the surface's (a welded copy has its representative's). At a vertex split by sharp
  // edges it is the vertex normal's: the cone of all its faces, more than each fan's own error.
  std::vector<float> vertex_errors;
};

// The normals `file` gets under `request`. Throws std::invalid_argument for a request out of range (crease,
// weld, a listed edge's vertex index), IoError never (the file is already read).
FileNormals compute_file_normals(const MeshFile& file, const NormalsRequest& request);

// Makes the file's faces those the computation oriented (for writing them reoriented): reverses the flipped
// faces in the document and the per-corner normals with them.
void apply_orientation(MeshFile& file, FileNormals& normals);

// The report as `compute --stats` prints it, one "label value" a line.
std::string report_lines(const FileNormalsReport& report, bool keep_existing);

}  // namespace normals::io
