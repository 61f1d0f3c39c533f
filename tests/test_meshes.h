// Meshes built in code for the tests: spheres whose exact normals are known, and helpers to perturb meshes.
#pragma once

#include <cstdint>
#include <vector>

#include "normals/mesh.h"

namespace normals::testing {

// Icosahedron subdivided `levels` times, vertices projected onto the sphere of `radius` about `center`
// (10 * 4^levels + 2 vertices).
PolygonMesh make_icosphere(int levels, double radius = 1, Vec3d center = {});

// Latitude-longitude sphere: `rings` latitude bands, `segments` longitudes; triangle fans at the poles and
// quads (or, if triangulate, two triangles each) between.
PolygonMesh make_uv_sphere(int rings, int segments, bool triangulate, double radius = 1, Vec3d center = {});

// The same mesh with faces shuffled and vertices renumbered by a seeded permutation; new_of_old[v] gives the
// new index of old vertex v.
struct Shuffled {
  PolygonMesh mesh;
  std::vector<Index> new_of_old;
};
Shuffled shuffle(const PolygonMesh& mesh, std::uint64_t seed);

// Angle between two vectors in radians, accurate near 0 (atan2 form); pi/2 if either is zero.
double angle_between(Vec3d a, Vec3d b);

}  // namespace normals::testing
