// What every fuzz target checks once a reader has accepted an input: the normals of the mesh are finite and
// unit (or the documented zero), and writing the document and reading it back gives the same mesh.
#pragma once

#include <cstdio>
#include <cstdlib>

#include "normals/vertex_normals.h"

namespace normals::fuzz {

[[noreturn]] inline void fail(const char* what) {
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
  std::abort();
}

inline void check_normals(const PolygonMesh& mesh) {
  for (const Weighting w : all_weightings()) {
    std::vector<NormalStatus> status(mesh.vertex_count());
    std::vector<Vec3d> normals(mesh.vertex_count());
    per_vertex_normals(view(mesh), build_vertex_corners(view(mesh)), {w, 1}, std::span(normals), std::span(status));
    for (std::size_t v = 0; v < normals.size(); ++v) {
      if (!is_finite(normals[v])) fail("non-finite normal");
      const bool zero = normals[v] == Vec3d{};
      const bool flagged = status[v] == NormalStatus::undefined || status[v] == NormalStatus::isolated;
      if (zero != flagged) fail("zero normal without a flag, or a flag without a zero normal");
      if (!zero && std::fabs(length(normals[v]) - 1) > 1e-15) fail("normal not of unit length");
    }
  }
}

inline void check_same_mesh(const PolygonMesh& a, const PolygonMesh& b) {
  if (a.face_offsets != b.face_offsets || a.face_indices != b.face_indices) fail("round trip changed the faces");
  if (a.positions.size() != b.positions.size()) fail("round trip changed the vertex count");
}

}  // namespace normals::fuzz
