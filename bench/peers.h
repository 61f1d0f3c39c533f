// The peers measured beside our methods in the same run, each behind a plain interface so that their heavy
// headers stay in their own translation units.
#pragma once

#include <memory>

#include "normals/mesh.h"

namespace normals::bench {

// A peer holds the mesh in its own structure (built outside the timed region) and recomputes its normals.
class Peer {
 public:
  virtual ~Peer() = default;
  virtual void compute_vertex_normals() = 0;
};

std::unique_ptr<Peer> make_openmesh_peer(const PolygonMesh& mesh);  // TriMesh, update_normals()
std::unique_ptr<Peer> make_cgal_peer(const PolygonMesh& mesh);      // Surface_mesh, PMP::compute_vertex_normals

}  // namespace normals::bench
