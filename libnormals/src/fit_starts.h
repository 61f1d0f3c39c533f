// The first estimate the fits refine. Internal.
#pragma once

#include <vector>

#include "normals/mesh.h"
#include "normals/vertex_corners.h"
#include "normals/vertex_normals.h"

namespace normals::detail {

// Each vertex's Max-weighted normal and status, which the fits (quadric, jet, and automatic's choices of them)
// refine at a whole vertex, in double whatever T is: the fast path's per-corner terms (face_terms.h) summed in
// order of value, so the same bits in any input order (a fit amplifies its start's rounding by its
// conditioning: from the fast path's sums in face order, reordering a mesh moved the jet's normals by up to
// 7e-13), and the careful canonical sum where those terms do not decide (fan_gatherer.h). The statuses are
// the policy's.
struct FitStarts {
  std::vector<Vec3d> normals;  // unit, or zero (vertex_normals.h's policy)
  std::vector<NormalStatus> status;
};

// Preconditions: check_structure(mesh); adjacency built from this connectivity. Fills scratch.face_terms and
// scratch.corner_weights (the face pass's face_vectors and face_scalars stay as they are).
template <class T>
FitStarts max_fit_starts(const MeshView<T>& mesh, const VertexCorners& adjacency, int threads,
                         NormalsWorkspace& scratch);

}  // namespace normals::detail
