// Crease-aware corner normals: one normal per face corner, sharp where the surface is sharp, smooth elsewhere.
//
// Around each vertex, the incident corners are grouped into smooth fans: two corners are in one fan when their
// faces share a smooth edge at the vertex, transitively (a walk around the vertex across smooth edges, not a
// comparison with one reference face, so a cone apex or the end of a crease line gets no order-dependent seam).
// Every corner of a fan gets the fan's normal, computed with the chosen weighting over the fan's corners only,
// under the degeneracy policy of vertex_normals.h.
//
// An edge {v, w} is sharp when
//   - it is non-manifold (more than two face sides) or its two faces are inconsistently oriented;
//   - it is in SharpEdgeMarks::sharp_edges (a PLY edge element, a list given by the user);
//   - smoothing groups are given and its faces are in different groups, or either face is in group 0 ("off");
//   - the angle between its faces' normals exceeds the crease angle (crease 0: every edge is sharp).
// A boundary edge (one face side) ends a fan. Faces are never triangulated; a degenerate face joins its
// neighbours' fans and takes their normal. At a non-manifold vertex (sheets touching at a point) the sheets
// share no edge, so each gets its own fans.
// With crease 180 and no marks, every corner of a consistently oriented manifold mesh gets exactly (bit for
// bit) its vertex normal. Results are bit-identical for any thread count; reordering faces or vertices
// changes no sharpness decision and no fan.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "normals/mesh.h"
#include "normals/vertex_corners.h"
#include "normals/vertex_normals.h"

namespace normals {

struct SharpEdgeMarks {
  std::span<const std::uint32_t> face_smoothing_groups;  // empty: none; else one group per face, 0 = smoothing off
  std::span<const std::array<Index, 2>> sharp_edges;     // vertex pairs in either order; empty: none
};

struct CornerNormalsOptions {
  Weighting weighting = Weighting::angle;             // as for vertex normals
  double crease_degrees = 180;                        // dihedral angle above which an edge is sharp, in [0, 180]
  int threads = 0;                                    // worker threads; 0 = all hardware threads
  std::span<const Weighting> automatic_choices = {};  // as for vertex normals
};

// Why an edge is or is not sharp: the first reason that applies, in the order of the list above.
enum class EdgeKind : std::uint8_t { smooth, boundary, non_manifold, inconsistent, marked, smoothing_group, crease };

struct ClassifiedEdge {
  Index a, b;  // a < b, vertex indices
  EdgeKind kind;
  bool operator==(const ClassifiedEdge&) const = default;
};

// What per_corner_normals can return beside the normals, element by element; each only when asked for.
struct CornerNormalsDetails {
  std::span<NormalStatus> corner_status;         // empty, or one per corner: its fan's status (ok, fallback, undefined)
  std::vector<ClassifiedEdge>* edges = nullptr;  // null, or set to every edge that is not smooth, sorted by (a, b)
};

struct CornerNormalsReport {
  std::size_t degenerate_faces = 0;
  std::size_t sharp_edges = 0;            // all reasons below; each edge counted once
  std::size_t non_manifold_edges = 0;     // sharp because more than two face sides meet
  std::size_t inconsistent_edges = 0;     // sharp because the two faces are oriented against each other
  std::size_t marked_edges = 0;           // sharp because listed
  std::size_t smoothing_group_edges = 0;  // sharp because of smoothing groups
  std::size_t crease_edges = 0;           // sharp because of the crease angle
  std::size_t boundary_edges = 0;         // one face side: ends a fan, not counted as sharp
  std::size_t fans = 0;                   // distinct corner normals before deduplication
  std::size_t split_vertices = 0;         // vertices with more than one fan
  std::size_t fallback_fans = 0;          // weighted sum vanished, uniform sum used
  std::size_t undefined_fans = 0;         // no direction: zero vector
  std::size_t isolated_vertices = 0;
};

// Writes corner_count() corner normals. Preconditions (std::invalid_argument otherwise): check_structure(mesh);
// adjacency built from this connectivity; corner_normals.size() == corner_count(); smoothing groups empty or
// one per face; marked edges' indices below vertex_count(); crease in [0, 180]; details.corner_status empty or
// of corner_count(); options.automatic_choices as for vertex normals. The details, like the normals, are the
// same for any thread count.
template <class T>
CornerNormalsReport per_corner_normals(const MeshView<T>& mesh, const VertexCorners& adjacency,
                                       const CornerNormalsOptions& options, const SharpEdgeMarks& marks,
                                       std::span<Vec3<T>> corner_normals, NormalsWorkspace* workspace = nullptr,
                                       const CornerNormalsDetails& details = {});

// Corner normals as files store them, each fan's normal once: fan_normals[v] for v < vertex_count() is the
// normal of the fan holding v's first corner (zero for an isolated vertex), and the further fans of split
// vertices follow, in vertex order and, within a vertex, in the order of their first corners; corner_fan[c]
// indexes fan_normals. So fan_normals.size() == vertex_count() exactly when no vertex splits, and then
// corner_fan[c] is the corner's vertex. The same normals, bit for bit, as the per-corner output.
template <class T>
struct IndexedCornerNormals {
  std::vector<Vec3<T>> fan_normals;
  std::vector<Index> corner_fan;
};

// The same, indexed: resizes `normals`. Preconditions as above but for the corner_normals span.
template <class T>
CornerNormalsReport per_corner_normals(const MeshView<T>& mesh, const VertexCorners& adjacency,
                                       const CornerNormalsOptions& options, const SharpEdgeMarks& marks,
                                       IndexedCornerNormals<T>& normals, NormalsWorkspace* workspace = nullptr,
                                       const CornerNormalsDetails& details = {});

}  // namespace normals
