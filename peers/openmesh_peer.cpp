#include <stdexcept>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "peers.h"

namespace normals::peers {
namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};

template <class Mesh>
class OpenMeshPeer : public Peer {
 public:
  OpenMeshPeer(const PolygonMesh& source, bool area) : area_(area) {
    using Scalar = typename Mesh::Point::value_type;
    std::vector<typename Mesh::VertexHandle> handles;
    handles.reserve(source.vertex_count());
    for (const Vec3d& p : source.positions)
      handles.push_back(mesh_.add_vertex(
          typename Mesh::Point(static_cast<Scalar>(p.x), static_cast<Scalar>(p.y), static_cast<Scalar>(p.z))));
    for (std::size_t f = 0; f < source.face_count(); ++f) {
      const Index* c = source.face_indices.data() + source.face_offsets[f];
      const Index size = source.face_offsets[f + 1] - source.face_offsets[f];
      for (Index k = 1; k + 1 < size; ++k) mesh_.add_face(handles[c[0]], handles[c[k]], handles[c[k + 1]]);
    }
    mesh_.request_face_normals();
    mesh_.request_vertex_normals();
  }
  void compute_vertex_normals() override {
    if (!area_) {
      mesh_.update_normals();
      return;
    }
    for (const auto vh : mesh_.vertices()) {
      typename Mesh::Normal n;
      mesh_.calc_vertex_normal_correct(vh, n);
      mesh_.set_normal(vh, n);
    }
  }
  void vertex_normals(std::span<Vec3d> out) const override {
    for (std::size_t v = 0; v < out.size(); ++v) {
      const auto n = mesh_.normal(typename Mesh::VertexHandle(static_cast<int>(v)));
      out[v] = {n[0], n[1], n[2]};
    }
  }

 private:
  Mesh mesh_;
  bool area_;
};

}  // namespace

std::unique_ptr<Peer> make_openmesh_float_peer(const PolygonMesh& mesh) {
  return std::make_unique<OpenMeshPeer<OpenMesh::TriMesh_ArrayKernelT<>>>(mesh, false);
}

std::unique_ptr<Peer> make_openmesh_double_peer(const PolygonMesh& mesh, bool area) {
  return std::make_unique<OpenMeshPeer<OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>>>(mesh, area);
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

}  // namespace normals::peers
