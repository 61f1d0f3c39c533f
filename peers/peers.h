// The peers measured beside our methods (benchmarks, the accuracy harness), each behind a plain interface so
// that their heavy headers stay in their own translation units. Internal: not installed.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "normals/mesh.h"

namespace normals::peers {

// A peer holds the mesh in its own structure (built outside any timed region) and recomputes its normals.
class Peer {
 public:
  virtual ~Peer() = default;
  virtual void compute_vertex_normals() = 0;
  // The normals of the last compute, one per vertex of the mesh the peer was made from.
  virtual void vertex_normals(std::span<Vec3d> out) const = 0;
};

enum class PeerMethod {
  openmesh,       // OpenMesh 9 update_normals(): sum of unit face normals (uniform)
  openmesh_area,  // OpenMesh 9 calc_vertex_normal_correct(): sum of edge cross products (area)
  cgal,           // CGAL 5.5 Polygon_mesh_processing::compute_vertex_normals (most visible normal)
  cgal_jet2,      // CGAL 5.5 Monge_via_jet_fitting of degree 2, 3, 4 over the two-ring (or wider), as our jet
  cgal_jet3,
  cgal_jet4,
};
std::string_view to_string(PeerMethod method);
std::optional<PeerMethod> parse_peer_method(std::string_view name);  // "openmesh", "openmesh-area", "cgal", "cgal-jet3"
std::span<const PeerMethod> all_peer_methods();  // those built (their library found when configuring)
bool peer_built(PeerMethod method);

// In double precision, for accuracy. Throws std::invalid_argument for a peer that was not built. Faces beyond triangles
// are fanned from their first corner (the peers' triangle meshes take nothing else).
std::unique_ptr<Peer> make_peer(PeerMethod method, const PolygonMesh& mesh);

// OpenMesh's default TriMesh (float), as most of its users run it: the benchmarks' speed peer.
std::unique_ptr<Peer> make_openmesh_float_peer(const PolygonMesh& mesh);

// OpenMesh's file I/O (OpenMesh::IO::read_mesh / write_mesh on a float TriMesh with vertex normals).
struct OpenMeshFile;
struct OpenMeshFileDeleter {
  void operator()(OpenMeshFile* mesh) const;
};
std::size_t openmesh_read_vertex_count(const std::string& path);
std::unique_ptr<OpenMeshFile, OpenMeshFileDeleter> openmesh_load(const std::string& path);
void openmesh_save(const OpenMeshFile& mesh, const std::string& path);

}  // namespace normals::peers
