// Adapter: our normals computed directly on an OpenMesh mesh (PolyMesh_ArrayKernelT or TriMesh_ArrayKernelT,
// any traits), written into its normal properties. This header includes OpenMesh; the core headers do not.
#pragma once

#include <vector>

#include "normals/face_normals.h"
#include "normals/mesh.h"
#include "normals/vertex_normals.h"

namespace normals::openmesh {

// The mesh as plain arrays: vertex i is OpenMesh's vertex handle i, faces in handle order, corners in
// OpenMesh's (counter-clockwise) face-vertex order. Deleted but not yet collected elements are left out
// (their vertices stay as isolated vertices, so indices keep matching handles).
template <class OpenMeshMesh>
PolygonMesh to_polygon_mesh(const OpenMeshMesh& mesh) {
  PolygonMesh result;
  result.positions.reserve(mesh.n_vertices());
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v) {
    const auto& p = mesh.point(typename OpenMeshMesh::VertexHandle(static_cast<int>(v)));
    result.positions.push_back({static_cast<double>(p[0]), static_cast<double>(p[1]), static_cast<double>(p[2])});
  }
  result.face_offsets.reserve(mesh.n_faces() + 1);
  result.face_indices.reserve(mesh.n_faces() * 3);
  for (const auto face : mesh.faces()) {
    for (const auto vertex : mesh.fv_range(face)) result.face_indices.push_back(static_cast<Index>(vertex.idx()));
    result.face_offsets.push_back(static_cast<Index>(result.face_indices.size()));
  }
  return result;
}

// Computes vertex normals with `options` and stores them in the mesh's vertex normal property (requested if
// absent). Vertices with no normal by our degeneracy policy get the zero vector.
template <class OpenMeshMesh>
NormalsReport compute_vertex_normals(OpenMeshMesh& mesh, const VertexNormalsOptions& options = {}) {
  const PolygonMesh plain = to_polygon_mesh(mesh);
  NormalsReport report;
  const std::vector<Vec3d> normals = per_vertex_normals(plain, options, &report);
  if (!mesh.has_vertex_normals()) mesh.request_vertex_normals();
  using Normal = typename OpenMeshMesh::Normal;
  using Scalar = typename Normal::value_type;
  for (std::size_t v = 0; v < normals.size(); ++v) {
    const Vec3d& n = normals[v];
    mesh.set_normal(typename OpenMeshMesh::VertexHandle(static_cast<int>(v)),
                    Normal(static_cast<Scalar>(n.x), static_cast<Scalar>(n.y), static_cast<Scalar>(n.z)));
  }
  return report;
}

// Computes face normals (Newell for polygons) into the mesh's face normal property; returns the number of
// degenerate faces, which get the zero vector.
template <class OpenMeshMesh>
std::size_t compute_face_normals(OpenMeshMesh& mesh, const FaceNormalsOptions& options = {}) {
  const PolygonMesh plain = to_polygon_mesh(mesh);
  std::vector<Vec3d> normals(plain.face_count());
  const std::size_t degenerate = per_face_normals(view(plain), std::span(normals), {}, options);
  if (!mesh.has_face_normals()) mesh.request_face_normals();
  using Normal = typename OpenMeshMesh::Normal;
  using Scalar = typename Normal::value_type;
  std::size_t f = 0;
  for (const auto face : mesh.faces()) {
    const Vec3d& n = normals[f++];
    mesh.set_normal(face, Normal(static_cast<Scalar>(n.x), static_cast<Scalar>(n.y), static_cast<Scalar>(n.z)));
  }
  return degenerate;
}

}  // namespace normals::openmesh
