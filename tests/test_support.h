// What the tests share: meshes built in code (spheres whose exact normals are known), perturbations, and
// helpers to compute and compare results.
#pragma once

#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "normals/mesh.h"
#include "normals/vertex_normals.h"

namespace normals::testing {

// Icosahedron subdivided `levels` times, vertices projected onto the sphere of `radius` about `center`
// (10 * 4^levels + 2 vertices).
PolygonMesh make_icosphere(int levels, double radius = 1, Vec3d center = {});

// Closed cylinder of radius 1 from z = 0 to z = height: `segments` side quads and two n-gon caps.
PolygonMesh make_capped_cylinder(int segments, double height = 1);

// Cone with apex (0, 0, height) over the unit circle, `segments` triangles, open at the base.
PolygonMesh make_cone(int segments, double height);

// Axis-aligned unit cube of 6 outward quads.
PolygonMesh make_cube();

// Latitude-longitude sphere: `rings` latitude bands, `segments` longitudes; triangle fans at the poles and
// quads (or, if triangulate, two triangles each) between.
PolygonMesh make_uv_sphere(int rings, int segments, bool triangulate, double radius = 1, Vec3d center = {});

// The same mesh with faces shuffled and vertices renumbered by a seeded permutation; new_of_old[v] gives the
// new index of old vertex v.
struct Shuffled {
  PolygonMesh mesh;
  std::vector<Index> new_of_old;         // vertices
  std::vector<Index> new_corner_of_old;  // corners (faces move whole, their corners keep their order)
  std::vector<Index> new_face_of_old;
};
Shuffled shuffle(const PolygonMesh& mesh, std::uint64_t seed);

// Vertex normals, statuses and report of a mesh, with a fresh adjacency.
struct VertexNormalsResult {
  std::vector<Vec3d> normals;
  std::vector<NormalStatus> status;
  NormalsReport report;
};
VertexNormalsResult compute_vertex_normals(const PolygonMesh& mesh, Weighting weighting, int threads);

// How a result on a shuffled mesh differs from the original's: the largest angle between corresponding
// non-zero normals, and the vertices whose status differs or whose normal is zero in one and not the other.
struct ReorderDifference {
  double worst_angle = 0;
  std::size_t status_mismatches = 0;
  std::size_t zero_mismatches = 0;
};
ReorderDifference compare_reordered(const VertexNormalsResult& original, const VertexNormalsResult& shuffled,
                                    const std::vector<Index>& new_of_old);

// The message of the exception `action` throws, or "no error".
template <class Action>
std::string error_message(Action&& action) {
  try {
    action();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

// Angle between two vectors in radians, accurate near 0 (atan2 form); pi/2 if either is zero.
double angle_between(Vec3d a, Vec3d b);

// Edges used by one face side (boundary), more than two (non-manifold) or twice in one direction (inconsistent).
struct EdgeCensus {
  std::size_t boundary = 0, non_manifold = 0, inconsistent = 0;
};
EdgeCensus census(const PolygonMesh& mesh);

// The signed volume a closed triangle mesh encloses (positive when it faces outward).
double signed_volume(const PolygonMesh& mesh);

}  // namespace normals::testing
