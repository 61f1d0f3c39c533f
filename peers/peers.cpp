#include "peers.h"

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace normals::peers {

std::unique_ptr<Peer> make_openmesh_double_peer(const PolygonMesh& mesh, bool area);  // openmesh_peer.cpp
std::unique_ptr<Peer> make_cgal_peer(const PolygonMesh& mesh);                        // cgal_peer.cpp
std::unique_ptr<Peer> make_cgal_jet_peer(const PolygonMesh& mesh, int degree);        // cgal_jet_peer.cpp

namespace {
// Only the peers whose library was found when configuring (the other names still parse, to be refused by
// make_peer with a reason).
std::vector<PeerMethod> built_methods() {
  std::vector<PeerMethod> built;
#ifdef NORMALS_HAVE_OPENMESH
  built.push_back(PeerMethod::openmesh);
  built.push_back(PeerMethod::openmesh_area);
#endif
#ifdef NORMALS_HAVE_CGAL
  built.push_back(PeerMethod::cgal);
#endif
#ifdef NORMALS_HAVE_CGAL_JET
  built.push_back(PeerMethod::cgal_jet2);
  built.push_back(PeerMethod::cgal_jet3);
  built.push_back(PeerMethod::cgal_jet4);
#endif
  return built;
}
constexpr std::array methods{PeerMethod::openmesh,  PeerMethod::openmesh_area, PeerMethod::cgal,
                             PeerMethod::cgal_jet2, PeerMethod::cgal_jet3,     PeerMethod::cgal_jet4};
}  // namespace

std::string_view to_string(PeerMethod method) {
  switch (method) {
    case PeerMethod::openmesh: return "openmesh";
    case PeerMethod::openmesh_area: return "openmesh-area";
    case PeerMethod::cgal: return "cgal";
    case PeerMethod::cgal_jet2: return "cgal-jet2";
    case PeerMethod::cgal_jet3: return "cgal-jet3";
    case PeerMethod::cgal_jet4: return "cgal-jet4";
  }
  return "unknown";
}

std::optional<PeerMethod> parse_peer_method(std::string_view name) {
  for (const PeerMethod m : methods)
    if (to_string(m) == name) return m;
  return std::nullopt;
}

std::span<const PeerMethod> all_peer_methods() {
  static const std::vector<PeerMethod> built = built_methods();
  return built;
}

bool peer_built(PeerMethod method) {
  for (const PeerMethod m : all_peer_methods())
    if (m == method) return true;
  return false;
}

std::unique_ptr<Peer> make_peer(PeerMethod method, const PolygonMesh& mesh) {
  if (!peer_built(method))
    throw std::invalid_argument("peer '" + std::string(to_string(method)) +
                                "' was not built (its library was not found when configuring)");
  switch (method) {
#ifdef NORMALS_HAVE_OPENMESH
    case PeerMethod::openmesh: return make_openmesh_double_peer(mesh, false);
    case PeerMethod::openmesh_area: return make_openmesh_double_peer(mesh, true);
#endif
#ifdef NORMALS_HAVE_CGAL
    case PeerMethod::cgal: return make_cgal_peer(mesh);
#endif
#ifdef NORMALS_HAVE_CGAL_JET
    case PeerMethod::cgal_jet2: return make_cgal_jet_peer(mesh, 2);
    case PeerMethod::cgal_jet3: return make_cgal_jet_peer(mesh, 3);
    case PeerMethod::cgal_jet4: return make_cgal_jet_peer(mesh, 4);
#endif
    default: break;
  }
  return nullptr;
}

}  // namespace normals::peers
