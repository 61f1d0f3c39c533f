// The first estimate the fits refine. Internal.
#pragma once

#include <cstdint>
#include <vector>

#include "normals/mesh.h"
#include "normals/vertex_corners.h"
#include "normals/vertex_normals.h"

namespace normals::detail {

// Each vertex's Max-weighted normal and status, which the fits (quadric, jet, and automatic's choices of them)
// refine at a whole vertex, in double whatever T is: the careful path's terms (fan_gatherer.h) summed in its
// canonical order, so the same bits in any input order (a fit amplifies its start's rounding by its
// conditioning: from the fast path's sums in face order, reordering a mesh moved the jet's normals by up to
// 7e-13 rad), made once per call from the face pass's normals and areas instead of inside every fit (a sixth
// of the jet's time), and without per-face storage (the fast path's stored terms cost 56 bytes a face: the
// jet's peak on a 2.6M-vertex mesh 644 -> 982 MB). The statuses are the policy's.
struct FitStarts {
  std::vector<Vec3d> normals;  // unit, or zero (vertex_normals.h's policy)
  std::vector<NormalStatus> status;
  std::vector<std::uint8_t> refinable;  // 1: a fit refines it (a nonzero sum of two or more faces); 0: it stands
};

// Preconditions: check_structure(mesh); adjacency built from this connectivity; scratch.face_vectors and
// scratch.face_scalars filled by prepare_faces (face_pass.h).
template <class T>
FitStarts max_fit_starts(const MeshView<T>& mesh, const VertexCorners& adjacency, int threads,
                         const NormalsWorkspace& scratch);

}  // namespace normals::detail
