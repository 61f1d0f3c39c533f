// Adapter: our normals computed directly on a CGAL::Surface_mesh with the Epick kernel, written into its
// "v:normal" and "f:normal" property maps (the names CGAL's own I/O reads and writes). CGAL is only
// forward-declared here; the implementation lives in one .cpp, so including this header costs nothing.
#pragma once

#include "normals/face_normals.h"
#include "normals/mesh.h"
#include "normals/vertex_normals.h"

namespace CGAL {
class Epick;
template <class Kernel>
class Point_3;
template <class Point>
class Surface_mesh;
}  // namespace CGAL

namespace normals::cgal {

using SurfaceMesh = CGAL::Surface_mesh<CGAL::Point_3<CGAL::Epick>>;

// The mesh as plain arrays: vertex i is Vertex_index(i), faces in index order. Removed but not yet collected
// elements are left out (their vertices stay as isolated vertices, so indices keep matching).
PolygonMesh to_polygon_mesh(const SurfaceMesh& mesh);

// Computes vertex normals with `options` into the Vector_3 property map "v:normal" (added if absent).
NormalsReport compute_vertex_normals(SurfaceMesh& mesh, const VertexNormalsOptions& options = {});

// Computes face normals into the Vector_3 property map "f:normal"; returns the number of degenerate faces.
std::size_t compute_face_normals(SurfaceMesh& mesh, const FaceNormalsOptions& options = {});

}  // namespace normals::cgal
