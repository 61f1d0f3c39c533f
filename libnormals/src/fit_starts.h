// The first estimate the fits refine. Internal.
#pragma once

#include <vector>

#include "normals/mesh.h"
#include "normals/vertex_corners.h"
#include "normals/vertex_normals.h"

namespace normals::detail {

// Each vertex's Max-weighted normal and status, which the jet (and automatic's choices of it) refines at a whole
// vertex: the fast path of vertex normals, in double whatever T is. Its rounding depends on the order of the
// faces, but the jet passes a turn of its start on only in small part (measured on the CGAL meshes: its normal
// turned by 1e-5 to 0.7 times the start's turn, 5 at most), so its normals stay independent of that order up
// to rounding, as every method's are; a re-summation of each vertex's terms sorted by value (the canonical
// sum) cost a sixth of the jet's time. The quadric keeps the canonical sum: fitting five unknowns to about six
// points it passes the start's rounding on amplified (reordering mech-holes-shark moved its normals by 3e-12
// with these starts).
struct FitStarts {
  std::vector<Vec3d> normals;  // unit, or zero (vertex_normals.h's policy)
  std::vector<NormalStatus> status;
};

// Preconditions: check_structure(mesh); adjacency built from this connectivity. Uses scratch.vertex_sums and
// scratch.vertex_owners (the face pass's arrays stay as they are).
template <class T>
FitStarts max_fit_starts(const MeshView<T>& mesh, const VertexCorners& adjacency, int threads,
                         NormalsWorkspace& scratch);

}  // namespace normals::detail
