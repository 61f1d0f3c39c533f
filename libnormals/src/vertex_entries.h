// The vertex -> corner adjacency without its closed-ring flags. Internal.
#pragma once

#include <span>

#include "normals/vertex_corners.h"

namespace normals::detail {

// build_vertex_corners on one thread with closed_ring left empty (every vertex analysed), for callers that
// never take corner normals' smooth-ring shortcut: the error estimates build one for a small neighbourhood
// per vertex, where the ring test was a tenth of their time. Preconditions: those of check_structure.
VertexCorners build_vertex_entries(std::size_t vertex_count, std::span<const Index> face_offsets,
                                   std::span<const Index> face_indices);

}  // namespace normals::detail
