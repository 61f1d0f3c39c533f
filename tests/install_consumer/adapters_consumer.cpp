// The installed adapter components: a unit square through an OpenMesh mesh (the CGAL adapter's header is
// included and its library linked: CGAL's own headers are too slow to compile for this check).
#include <cstdio>

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include "normals/adapters/cgal_surface_mesh.h"
#include "normals/adapters/openmesh.h"

int main() {
  OpenMesh::PolyMesh_ArrayKernelT<> mesh;
  mesh.request_vertex_normals();
  std::vector<OpenMesh::VertexHandle> corners;
  for (const auto& [x, y] : {std::pair{0.f, 0.f}, {1.f, 0.f}, {1.f, 1.f}, {0.f, 1.f}})
    corners.push_back(mesh.add_vertex({x, y, 0.f}));
  mesh.add_face(corners);
  normals::openmesh::compute_vertex_normals(mesh);
  const auto n = mesh.normal(corners[0]);
  std::printf("%g %g %g\n", n[0], n[1], n[2]);
  return n[2] == 1.f ? 0 : 1;
}
