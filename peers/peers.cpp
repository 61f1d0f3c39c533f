#include "peers.h"

#include <array>

namespace normals::peers {

std::unique_ptr<Peer> make_openmesh_double_peer(const PolygonMesh& mesh, bool area);  // openmesh_peer.cpp
std::unique_ptr<Peer> make_cgal_peer(const PolygonMesh& mesh);                        // cgal_peer.cpp

namespace {
constexpr std::array methods{PeerMethod::openmesh, PeerMethod::openmesh_area, PeerMethod::cgal};
}

std::string_view to_string(PeerMethod method) {
  switch (method) {
    case PeerMethod::openmesh: return "openmesh";
    case PeerMethod::openmesh_area: return "openmesh-area";
    case PeerMethod::cgal: return "cgal";
  }
  return "unknown";
}

std::optional<PeerMethod> parse_peer_method(std::string_view name) {
  for (const PeerMethod m : methods)
    if (to_string(m) == name) return m;
  return std::nullopt;
}

std::span<const PeerMethod> all_peer_methods() {
  return methods;
}

std::unique_ptr<Peer> make_peer(PeerMethod method, const PolygonMesh& mesh) {
  switch (method) {
    case PeerMethod::openmesh: return make_openmesh_double_peer(mesh, false);
    case PeerMethod::openmesh_area: return make_openmesh_double_peer(mesh, true);
    case PeerMethod::cgal: return make_cgal_peer(mesh);
  }
  return nullptr;
}

}  // namespace normals::peers
