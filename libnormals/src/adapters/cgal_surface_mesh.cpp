// The only translation unit of the library that includes CGAL.
#include "normals/adapters/cgal_surface_mesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

namespace normals::cgal {
namespace {
using Kernel = CGAL::Epick;
using Vector = Kernel::Vector_3;
static_assert(std::is_same_v<SurfaceMesh, CGAL::Surface_mesh<Kernel::Point_3>>);
}  // namespace

PolygonMesh to_polygon_mesh(const SurfaceMesh& mesh) {
  PolygonMesh result;
  result.positions.resize(mesh.number_of_vertices() + mesh.number_of_removed_vertices());
  for (const auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    result.positions[v.idx()] = {p.x(), p.y(), p.z()};
  }
  result.face_offsets.reserve(mesh.number_of_faces() + 1);
  result.face_indices.reserve(mesh.number_of_faces() * 3);
  for (const auto f : mesh.faces()) {
    for (const auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      result.face_indices.push_back(static_cast<Index>(v.idx()));
    result.face_offsets.push_back(static_cast<Index>(result.face_indices.size()));
  }
  return result;
}

NormalsReport compute_vertex_normals(SurfaceMesh& mesh, const VertexNormalsOptions& options) {
  const PolygonMesh plain = to_polygon_mesh(mesh);
  NormalsReport report;
  const std::vector<Vec3d> normals = per_vertex_normals(plain, options, &report);
  auto map = mesh.add_property_map<SurfaceMesh::Vertex_index, Vector>("v:normal", CGAL::NULL_VECTOR).first;
  for (const auto v : mesh.vertices()) {
    const Vec3d& n = normals[v.idx()];
    map[v] = Vector(n.x, n.y, n.z);
  }
  return report;
}

std::size_t compute_face_normals(SurfaceMesh& mesh, const FaceNormalsOptions& options) {
  const PolygonMesh plain = to_polygon_mesh(mesh);
  std::vector<Vec3d> normals(plain.face_count());
  const std::size_t degenerate = per_face_normals(view(plain), std::span(normals), {}, options);
  auto map = mesh.add_property_map<SurfaceMesh::Face_index, Vector>("f:normal", CGAL::NULL_VECTOR).first;
  std::size_t i = 0;
  for (const auto f : mesh.faces()) {
    const Vec3d& n = normals[i++];
    map[f] = Vector(n.x, n.y, n.z);
  }
  return degenerate;
}

}  // namespace normals::cgal
