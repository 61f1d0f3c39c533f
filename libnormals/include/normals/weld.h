// Welding by position: vertices split for UV or material seams are one point of the surface, and should get one
// normal there. The mesh itself is not changed; callers compute normals over the welded connectivity and map
// them back (normals compute --weld).
#pragma once

#include <vector>

#include "normals/mesh.h"

namespace normals {

// For every vertex, the smallest index of the vertices it is welded to (itself if none): vertices at exactly
// the same position when tolerance is 0, else within `tolerance` (an absolute distance), transitively (so a
// chain of close vertices welds into one even if its ends are farther apart). Non-finite positions never weld.
std::vector<Index> weld_vertices(const PolygonMesh& mesh, double tolerance = 0);

// Whether every directed edge (a, b) of the faces has its reverse (b, a): a closed, consistently oriented
// surface, with no open edge where a seam could be. One pass over the corners, by a checksum: a mesh with an
// unpaired edge passes only with probability 2^-64. threads: workers (0: all); the answer is the same for any.
bool every_edge_paired(const PolygonMesh& mesh, int threads = 0);

// The same mesh with every corner moved to its vertex's representative; positions are unchanged, so the
// vertices welded away stay as isolated vertices and every index keeps its meaning.
PolygonMesh welded_connectivity(const PolygonMesh& mesh, const std::vector<Index>& representative);

// The length of the diagonal of the bounding box of the finite positions (0 for none).
double bounding_box_diagonal(const PolygonMesh& mesh);

}  // namespace normals
