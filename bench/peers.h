// The peers measured beside our methods in the same run, each behind a plain interface so that their heavy
// headers stay in their own translation units.
#pragma once

#include <memory>
#include <string>

#include "normals/mesh.h"

namespace normals::bench {

// A peer holds the mesh in its own structure (built outside the timed region) and recomputes its normals.
class Peer {
 public:
  virtual ~Peer() = default;
  virtual void compute_vertex_normals() = 0;
};

std::unique_ptr<Peer> make_openmesh_peer(const PolygonMesh& mesh);  // TriMesh, update_normals()

// OpenMesh's file I/O (OpenMesh::IO::read_mesh / write_mesh on a TriMesh with vertex normals).
struct OpenMeshFile;
struct OpenMeshFileDeleter {
  void operator()(OpenMeshFile* mesh) const;
};
std::size_t openmesh_read_vertex_count(const std::string& path);
std::unique_ptr<OpenMeshFile, OpenMeshFileDeleter> openmesh_load(const std::string& path);
void openmesh_save(const OpenMeshFile& mesh, const std::string& path);
std::unique_ptr<Peer> make_cgal_peer(const PolygonMesh& mesh);  // Surface_mesh, PMP::compute_vertex_normals

}  // namespace normals::bench
