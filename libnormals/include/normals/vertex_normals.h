// Vertex normals with every classic weighting.
//
// n_v = normalize( sum over the corners c at v of w_c * n_f(c) ), with n_f the unit face normal (face_normals.h)
// and, for the corner's edges e1 = next - v and e2 = prev - v measured in the face's plane:
//   uniform  w = 1
//   area     w = A_f                              (so the sum is the sum of area vectors)
//   angle    w = theta = atan2((e1 x e2).n_f, e1.e2), taken in (0, 2 pi): a reflex corner of a concave polygon
//            weighs more than pi and never flips the normal (Thuermer & Wuethrich 1998)
//   max      w = |sin theta| / (|e1| |e2|)      (Max 1999; for a triangle, |e1 x e2| / (|e1|^2 |e2|^2):
//            exact for any one-ring whose vertices lie on a sphere)
// A face repeating a vertex contributes once per corner at that vertex.
//
// Degeneracy policy (never NaN or Inf in the output):
//   - degenerate faces (face_normals.h) contribute nothing; a Max corner with a zero-length edge weighs 0.
//   - a vertex whose weighted sum vanishes, i.e. |sum| <= 2^-30 * sum |w_c n_f| (cancellation has eaten all
//     but the rounding noise), falls back to the uniform sum (status fallback);
//   - if that vanishes too (a knife edge, every incident face degenerate) its normal is zero (status undefined);
//   - a vertex no face refers to gets zero (status isolated).
//   - double positions far from unit size (beyond about 2^+-500, 1e+-150, apart) have face areas outside the double
//   range,
//     which `area`, `max` and the fits' starts then lose: move such a mesh to unit size first (unit_frame.h;
//     io::compute_file_normals does).
// Determinism: each vertex is gathered on its own over VertexCorners, so results are bit-identical for any
// thread count. Reordering faces or vertices changes a normal only by rounding, and never a status: when a
// sum lies within its rounding bound of the vanishing threshold the decision is taken on the sum in a
// canonical (sorted) order, which does not depend on the order of the input.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "normals/mesh.h"
#include "normals/uninitialized_vector.h"
#include "normals/vertex_corners.h"
#include "normals/weighting.h"

namespace normals {

struct VertexNormalsOptions {
  Weighting weighting = Weighting::angle;  // angle: the best classic weighting on irregular meshes
  int threads = 0;                         // worker threads; 0 = all hardware threads
  // Weighting::automatic only: each vertex's method as per_vertex_normal_errors chose it (normal_errors.h), so
  // that normals and their estimates share one model fit per vertex; empty (the default): chosen here.
  std::span<const Weighting> automatic_choices = {};
};

enum class NormalStatus : std::uint8_t {
  ok,         // the weighted sum
  fallback,   // the weighted sum vanished; the uniform sum was used
  undefined,  // no direction: zero vector
  isolated,   // no face refers to the vertex: zero vector
};

// What happened, for the CLI's --stats and for callers that want to know.
struct NormalsReport {
  std::size_t degenerate_faces = 0;
  std::size_t fallback_vertices = 0;
  std::size_t undefined_vertices = 0;
  std::size_t isolated_vertices = 0;
};

// Scratch memory the caller may keep between calls to avoid reallocating (and re-faulting, which costs about
// 10 us per 4 KiB page on some machines) the per-face and per-corner buffers of the face pass. It holds no
// results that outlive a call; its contents are unspecified.
struct NormalsWorkspace {
  std::vector<Vec3d> face_vectors;
  UninitializedVector<double> face_scalars;                 // written whole by the face pass
  UninitializedVector<std::array<double, 4>> face_terms;    // written whole by the face pass
  UninitializedVector<double> corner_weights;               // written whole by the face pass
  UninitializedVector<std::array<double, 4>> corner_terms;  // written whole by the face pass, where it gathers
  UninitializedVector<std::array<double, 4>> vertex_sums;   // cleared by the workers that sum into it
  UninitializedVector<std::uint8_t> vertex_flags;  // corner normals: whose faces leave the vertex's smooth cone
                                                   // (cleared before the pass that marks it)
};

// Writes vertex_count() normals (unit, or zero by the policy above) and, if status is not empty, one status
// per vertex. Computation is in double whatever T is.
// Preconditions (std::invalid_argument otherwise): check_structure(mesh); adjacency built from this
// connectivity; normals.size() == vertex_count(); status empty or of that size; options.automatic_choices
// empty, or vertex_count() of angle, max, quadric and jet with Weighting::automatic.
template <class T>
NormalsReport per_vertex_normals(const MeshView<T>& mesh, const VertexCorners& adjacency,
                                 const VertexNormalsOptions& options, std::span<Vec3<T>> normals,
                                 std::span<NormalStatus> status = {}, NormalsWorkspace* workspace = nullptr);

// The same normals for a caller without an adjacency (a one-off computation, a large mesh): only per-vertex
// corner counts are built, and the full adjacency only if some vertex needs the careful gather (a vanishing
// sum) or for the quadric fit, so the memory beyond the mesh and the normals is about 45 bytes per vertex.
template <class T>
NormalsReport per_vertex_normals(const MeshView<T>& mesh, const VertexNormalsOptions& options,
                                 std::span<Vec3<T>> normals, std::span<NormalStatus> status = {},
                                 NormalsWorkspace* workspace = nullptr);

// Convenience: returns the normals.
std::vector<Vec3d> per_vertex_normals(const PolygonMesh& mesh, const VertexNormalsOptions& options = {},
                                      NormalsReport* report = nullptr);

}  // namespace normals
