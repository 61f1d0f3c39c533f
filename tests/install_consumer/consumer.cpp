// Computes the normals of a unit square through the installed headers and libraries; prints the first one.
#include <cstdio>

#include "normals/adapters/cgal_surface_mesh.h"
#include "normals/adapters/openmesh.h"
#include "normals/io/mesh_file.h"
#include "normals/vertex_normals.h"

int main() {
  normals::PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  mesh.add_face({0, 1, 2, 3});
  const auto normals = normals::per_vertex_normals(mesh);
  std::printf("%g %g %g %s\n", normals[0].x, normals[0].y, normals[0].z,
              std::string(normals::io::to_string(normals::io::FileFormat::ply)).c_str());
  return normals[0] == normals::Vec3d{0, 0, 1} ? 0 : 1;
}
