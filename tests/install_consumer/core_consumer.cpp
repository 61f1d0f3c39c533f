// Computes the normals of a unit square through the installed core headers and libraries, and the normals a
// file of it gets through the io pipeline; prints the first of each.
#include <cstdio>

#include "normals/io/file_normals.h"
#include "normals/vertex_normals.h"

int main() {
  normals::PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  mesh.add_face({0, 1, 2, 3});
  const auto normals = normals::per_vertex_normals(mesh);
  const normals::io::MeshFile file = normals::io::make_mesh_file(mesh, normals::io::FileFormat::ply);
  const normals::io::FileNormals from_file = normals::io::compute_file_normals(file, {});
  const normals::Vec3d n = from_file.normals.values[0];
  std::printf("%g %g %g %g %g %g %s\n", normals[0].x, normals[0].y, normals[0].z, n.x, n.y, n.z,
              std::string(normals::io::to_string(file.format)).c_str());
  return normals[0] == normals::Vec3d{0, 0, 1} && n == normals[0] ? 0 : 1;
}
