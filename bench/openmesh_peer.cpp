#include <stdexcept>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "peers.h"

namespace normals::bench {
namespace {

class OpenMeshPeer : public Peer {
 public:
  explicit OpenMeshPeer(const PolygonMesh& source) {
    std::vector<Mesh::VertexHandle> handles;
    handles.reserve(source.vertex_count());
    for (const Vec3d& p : source.positions)
      handles.push_back(
          mesh_.add_vertex(Mesh::Point(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z))));
    for (std::size_t f = 0; f < source.face_count(); ++f) {
      const Index* c = source.face_indices.data() + source.face_offsets[f];
      mesh_.add_face(handles[c[0]], handles[c[1]], handles[c[2]]);
    }
    mesh_.request_face_normals();
    mesh_.request_vertex_normals();
  }
  void compute_vertex_normals() override { mesh_.update_normals(); }

 private:
  using Mesh = OpenMesh::TriMesh_ArrayKernelT<>;
  Mesh mesh_;
};

}  // namespace

std::unique_ptr<Peer> make_openmesh_peer(const PolygonMesh& mesh) {
  return std::make_unique<OpenMeshPeer>(mesh);
}

struct OpenMeshFile {
  OpenMesh::TriMesh_ArrayKernelT<> mesh;
};

void OpenMeshFileDeleter::operator()(OpenMeshFile* mesh) const {
  delete mesh;
}

std::unique_ptr<OpenMeshFile, OpenMeshFileDeleter> openmesh_load(const std::string& path) {
  std::unique_ptr<OpenMeshFile, OpenMeshFileDeleter> file(new OpenMeshFile);
  file->mesh.request_vertex_normals();
  OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexNormal;
  if (!OpenMesh::IO::read_mesh(file->mesh, path, options)) throw std::runtime_error("OpenMesh cannot read " + path);
  return file;
}

std::size_t openmesh_read_vertex_count(const std::string& path) {
  return openmesh_load(path)->mesh.n_vertices();
}

void openmesh_save(const OpenMeshFile& file, const std::string& path) {
  OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexNormal;
  if (path.ends_with(".ply")) options += OpenMesh::IO::Options::Binary;
  if (!OpenMesh::IO::write_mesh(file.mesh, path, options)) throw std::runtime_error("OpenMesh cannot write " + path);
}

}  // namespace normals::bench
