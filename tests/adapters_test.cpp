#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <gtest/gtest.h>

#include "normals/adapters/cgal_surface_mesh.h"
#include "normals/adapters/openmesh.h"
#include "test_support.h"

namespace normals {
namespace {

using OpenMeshTri = OpenMesh::TriMesh_ArrayKernelT<>;
using OpenMeshPoly = OpenMesh::PolyMesh_ArrayKernelT<>;

// A mesh with polygons, a concave face and a degenerate face: a UV sphere of quads plus an L-shaped cap.
PolygonMesh mixed_polygon_mesh() {
  PolygonMesh mesh = testing::make_uv_sphere(8, 12, false);
  const auto base = static_cast<Index>(mesh.positions.size());
  for (const Vec3d p : {Vec3d{3, 0, 0}, {5, 0, 0}, {5, 1, 0}, {4, 1, 0}, {4, 2, 0}, {3, 2, 0}})
    mesh.positions.push_back(p);
  mesh.add_face({base, base + 1, base + 2, base + 3, base + 4, base + 5});
  return mesh;
}

template <class OpenMeshMesh>
OpenMeshMesh to_openmesh(const PolygonMesh& mesh) {
  OpenMeshMesh result;
  std::vector<typename OpenMeshMesh::VertexHandle> handles;
  for (const Vec3d& p : mesh.positions)
    handles.push_back(result.add_vertex(
        typename OpenMeshMesh::Point(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z))));
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    std::vector<typename OpenMeshMesh::VertexHandle> face;
    for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c)
      face.push_back(handles[mesh.face_indices[c]]);
    result.add_face(face);
  }
  return result;
}

template <class OpenMeshMesh>
void expect_openmesh_matches_core(const PolygonMesh& source) {
  OpenMeshMesh mesh = to_openmesh<OpenMeshMesh>(source);
  const PolygonMesh plain = openmesh::to_polygon_mesh(mesh);
  ASSERT_EQ(plain.face_indices, source.face_indices);
  for (const Weighting w : all_weightings()) {
    const NormalsReport report = openmesh::compute_vertex_normals(mesh, {w, 1});
    NormalsReport core_report;
    const std::vector<Vec3d> expected = per_vertex_normals(plain, {w, 1}, &core_report);
    EXPECT_EQ(report.degenerate_faces, core_report.degenerate_faces);
    for (std::size_t v = 0; v < expected.size(); ++v) {
      const auto n = mesh.normal(typename OpenMeshMesh::VertexHandle(static_cast<int>(v)));
      // OpenMesh's default normals are float: the core's double result rounded.
      EXPECT_EQ(n[0], static_cast<float>(expected[v].x)) << to_string(w) << " vertex " << v;
      EXPECT_EQ(n[1], static_cast<float>(expected[v].y));
      EXPECT_EQ(n[2], static_cast<float>(expected[v].z));
    }
  }
  std::vector<Vec3d> face_normals(plain.face_count());
  per_face_normals(view(plain), std::span(face_normals));
  openmesh::compute_face_normals(mesh);
  std::size_t f = 0;
  for (const auto face : mesh.faces()) EXPECT_EQ(mesh.normal(face)[2], static_cast<float>(face_normals[f++].z));
}

TEST(OpenMeshAdapter, TriMeshMatchesCore) {
  const PolygonMesh sphere = testing::make_icosphere(2);
  expect_openmesh_matches_core<OpenMeshTri>(sphere);
}

TEST(OpenMeshAdapter, PolyMeshMatchesCore) {
  expect_openmesh_matches_core<OpenMeshPoly>(mixed_polygon_mesh());
}

TEST(CgalAdapter, SurfaceMeshMatchesCore) {
  using Kernel = CGAL::Epick;
  const PolygonMesh source = mixed_polygon_mesh();
  cgal::SurfaceMesh mesh;
  std::vector<cgal::SurfaceMesh::Vertex_index> handles;
  for (const Vec3d& p : source.positions) handles.push_back(mesh.add_vertex(Kernel::Point_3(p.x, p.y, p.z)));
  for (std::size_t f = 0; f < source.face_count(); ++f) {
    std::vector<cgal::SurfaceMesh::Vertex_index> face;
    for (Index c = source.face_offsets[f]; c < source.face_offsets[f + 1]; ++c)
      face.push_back(handles[source.face_indices[c]]);
    ASSERT_NE(mesh.add_face(face), cgal::SurfaceMesh::null_face());
  }
  const PolygonMesh plain = cgal::to_polygon_mesh(mesh);
  ASSERT_EQ(plain.positions, source.positions);
  for (const Weighting w : all_weightings()) {
    cgal::compute_vertex_normals(mesh, {w, 1});
    const std::vector<Vec3d> expected = per_vertex_normals(plain, {w, 1});
    const auto map = mesh.property_map<cgal::SurfaceMesh::Vertex_index, Kernel::Vector_3>("v:normal").first;
    for (const auto v : mesh.vertices())
      EXPECT_EQ((Vec3d{map[v].x(), map[v].y(), map[v].z()}), expected[v.idx()]) << to_string(w);
  }
  EXPECT_EQ(cgal::compute_face_normals(mesh), 0u);
  const auto faces = mesh.property_map<cgal::SurfaceMesh::Face_index, Kernel::Vector_3>("f:normal").first;
  const auto last = *std::prev(mesh.faces().end());
  EXPECT_EQ((Vec3d{faces[last].x(), faces[last].y(), faces[last].z()}), (Vec3d{0, 0, 1}));
}

TEST(CgalAdapter, RemovedVerticesStayIsolated) {
  using Kernel = CGAL::Epick;
  cgal::SurfaceMesh mesh;
  const auto a = mesh.add_vertex(Kernel::Point_3(0, 0, 0));
  const auto b = mesh.add_vertex(Kernel::Point_3(1, 0, 0));
  const auto c = mesh.add_vertex(Kernel::Point_3(0, 1, 0));
  const auto d = mesh.add_vertex(Kernel::Point_3(7, 7, 7));
  mesh.add_face(a, b, c);
  mesh.remove_vertex(d);
  const NormalsReport report = cgal::compute_vertex_normals(mesh);
  EXPECT_EQ(report.isolated_vertices, 1u);
  const auto map = mesh.property_map<cgal::SurfaceMesh::Vertex_index, Kernel::Vector_3>("v:normal").first;
  EXPECT_EQ(map[a], Kernel::Vector_3(0, 0, 1));
}

}  // namespace
}  // namespace normals
