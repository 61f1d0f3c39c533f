#include "accuracy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include "normals/corner_normals.h"
#include "normals/implicit/gradient.h"
#include "normals/normal_errors.h"
#include "normals/vertex_normals.h"
#include "peers.h"

namespace normals::accuracy {
namespace {

using Clock = std::chrono::steady_clock;

// Median wall time of `repetitions` runs of `body`, in nanoseconds.
template <class Body>
double median_nanoseconds(int repetitions, Body&& body) {
  std::vector<double> times;
  for (int r = 0; r < std::max(1, repetitions); ++r) {
    const auto start = Clock::now();
    body();
    times.push_back(std::chrono::duration<double, std::nano>(Clock::now() - start).count());
  }
  std::nth_element(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(times.size() / 2), times.end());
  return times[times.size() / 2];
}

// Vertices on an edge that only one face uses.
std::vector<std::uint8_t> boundary_vertices(const PolygonMesh& mesh) {
  std::unordered_map<std::uint64_t, int> uses;
  const auto key = [](Index a, Index b) { return std::uint64_t{std::min(a, b)} << 32 | std::max(a, b); };
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
      const Index next = c + 1 == mesh.face_offsets[f + 1] ? mesh.face_offsets[f] : c + 1;
      ++uses[key(mesh.face_indices[c], mesh.face_indices[next])];
    }
  std::vector<std::uint8_t> boundary(mesh.vertex_count(), 0);
  for (const auto& [edge, count] : uses)
    if (count == 1) boundary[edge >> 32] = boundary[edge & 0xffffffffu] = 1;
  return boundary;
}

struct ImplicitMethod {
  implicit::GradientMethod method;
  bool single_precision;
};
std::optional<ImplicitMethod> parse_implicit_method(const std::string& name) {
  const bool single = name.ends_with("-float");
  const auto method = implicit::parse_gradient_method(single ? name.substr(0, name.size() - 6) : name);
  if (!method) return std::nullopt;
  return ImplicitMethod{*method, single};
}

// The implicit shape of the same name and parameters, where there is one.
std::optional<implicit::ImplicitShape> implicit_counterpart(const surfaces::ParametricSurface& surface) {
  const std::string name(surface.name());
  if (name != "sphere" && name != "torus" && name != "cylinder") return std::nullopt;
  std::vector<std::pair<std::string, double>> settings;
  for (const surfaces::SurfaceParameter& p : surface.parameters()) settings.emplace_back(p.name, p.value);
  return implicit::make_implicit_shape(name, settings);
}

double mean_edge_length(const PolygonMesh& mesh) {
  double sum = 0;
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
      const Index next = c + 1 == mesh.face_offsets[f + 1] ? mesh.face_offsets[f] : c + 1;
      sum += length(mesh.positions[mesh.face_indices[next]] - mesh.positions[mesh.face_indices[c]]);
    }
  return mesh.corner_count() ? sum / static_cast<double>(mesh.corner_count()) : 0;
}

}  // namespace

std::vector<std::string> default_methods() {
  std::vector<std::string> methods;
  for (const Weighting w : all_weightings()) methods.emplace_back(to_string(w));
  methods.emplace_back("exact");
  for (const peers::PeerMethod p : peers::all_peer_methods()) methods.emplace_back(peers::to_string(p));
  for (const implicit::GradientMethod g : implicit::all_gradient_methods()) methods.emplace_back(to_string(g));
  for (const implicit::GradientMethod g : implicit::all_gradient_methods())
    methods.push_back(std::string(to_string(g)) + "-float");
  return methods;
}

std::string check_method(const std::string& name) {
  for (const std::string& known : default_methods())
    if (known == name) return {};
  if (const auto peer = peers::parse_peer_method(name); peer && !peers::peer_built(*peer))
    return "peer '" + name + "' was not built (its library was not found when this program was configured)";
  std::string list;
  for (const std::string& known : default_methods()) list += (list.empty() ? "" : ", ") + known;
  return "unknown method '" + name + "' (known: " + list + ")";
}

Grid default_grid() {
  Grid grid;
  for (const std::string_view s : surfaces::surface_names()) grid.surfaces.emplace_back(s);
  grid.tessellations = {surfaces::Tessellation::uv, surfaces::Tessellation::ico, surfaces::Tessellation::irregular};
  // From about 30 edges around a surface on the quadric fit beats every classic weighting; coarser than that
  // Max does (the README's guide says so).
  grid.resolutions = {32, 64, 128};
  grid.methods = default_methods();
  return grid;
}

std::vector<Row> run(const Grid& grid, std::vector<std::string>* skipped) {
  for (const std::string& m : grid.methods)
    if (const std::string why = check_method(m); !why.empty()) throw std::invalid_argument(why);
  std::vector<Row> rows;
  for (const std::string& name : grid.surfaces) {
    const std::unique_ptr<surfaces::ParametricSurface> surface = surfaces::make_surface(name);
    const std::optional<implicit::ImplicitShape> shape = implicit_counterpart(*surface);
    bool noted = false;
    for (const surfaces::Tessellation kind : grid.tessellations) {
      if (kind == surfaces::Tessellation::ico && !surface->maps_from_sphere()) {
        if (skipped) skipped->push_back(name + " has no ico tessellation");
        continue;
      }
      for (const int resolution : grid.resolutions) {
        const surfaces::TessellatedSurface t =
            surfaces::tessellate(*surface, {.kind = kind, .resolution = resolution, .seed = grid.seed});
        const PolygonMesh& mesh = t.mesh;
        const MeshView<double> mesh_view = view(mesh);
        const VertexCorners adjacency = build_vertex_corners(mesh_view);
        const std::vector<std::uint8_t> boundary = boundary_vertices(mesh);
        std::vector<Vec3d> reference = t.vertex_normals;
        std::size_t boundary_count = 0;
        for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
          if (boundary[v] && reference[v] != Vec3d{}) {
            reference[v] = {};
            ++boundary_count;
          }
        // The corners whose vertex has no exact normal: measured per corner, against their face's normal.
        std::vector<Vec3d> crease_reference(mesh.corner_count());
        for (std::size_t c = 0; c < mesh.corner_count(); ++c)
          if (t.vertex_normals[mesh.face_indices[c]] == Vec3d{} && !boundary[mesh.face_indices[c]])
            crease_reference[c] = t.corner_normals[c];

        Row base;
        base.surface = surface->describe();
        base.surface_name = name;
        base.tessellation = kind;
        base.resolution = resolution;
        base.vertices = mesh.vertex_count();
        base.mean_edge = mean_edge_length(mesh);
        base.undefined = t.undefined_vertices;
        base.boundary = boundary_count;

        std::vector<Vec3d> normals(mesh.vertex_count());
        for (const std::string& method : grid.methods) {
          Row row = base;
          row.method = method;
          const double per_vertex = 1.0 / static_cast<double>(std::max<std::size_t>(1, mesh.vertex_count()));
          if (const std::optional<Weighting> w = parse_weighting(method)) {
            NormalsWorkspace workspace;
            const VertexNormalsOptions options{.weighting = *w, .threads = 1};
            row.nanoseconds_per_vertex =
                per_vertex * median_nanoseconds(grid.repetitions, [&] {
                  per_vertex_normals(mesh_view, adjacency, options, std::span(normals), {}, &workspace);
                });
            if (t.undefined_vertices > 0) {
              std::vector<Vec3d> corners(mesh.corner_count());
              per_corner_normals(mesh_view, adjacency,
                                 {.weighting = *w, .crease_degrees = grid.crease_degrees, .threads = 1}, {},
                                 std::span(corners), &workspace);
              row.crease_corner_errors = angular_errors(corners, crease_reference);
            }
          } else if (const auto g = parse_implicit_method(method)) {
            if (!shape) {
              if (skipped && !noted) skipped->push_back(name + " has no implicit counterpart: no gradient rows");
              noted = true;
              continue;
            }
            const implicit::GradientOptions options{g->method, std::nullopt};
            row.evaluations = implicit::evaluations_per_normal(g->method);
            row.nanoseconds_per_vertex =
                per_vertex * median_nanoseconds(grid.repetitions, [&] {
                  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
                    const Vec3d p = mesh.positions[v];
                    if (g->single_precision) {
                      const auto n = implicit::implicit_normal(
                          *shape, Vec3f{static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)},
                          options);
                      normals[v] = {n.normal.x, n.normal.y, n.normal.z};
                    } else {
                      normals[v] = implicit::implicit_normal(*shape, p, options).normal;
                    }
                  }
                });
          } else if (method == "exact") {
            bool closest = true;
            for (std::size_t v = 0; v < mesh.vertex_count() && closest; ++v)
              closest = surface->closest_point_normal(mesh.positions[v]).has_value();
            if (closest) {
              row.nanoseconds_per_vertex = per_vertex * median_nanoseconds(grid.repetitions, [&] {
                                             for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
                                               normals[v] = *surface->closest_point_normal(mesh.positions[v]);
                                           });
            } else {
              normals = t.vertex_normals;
            }
          } else {
            const std::unique_ptr<peers::Peer> peer = peers::make_peer(*peers::parse_peer_method(method), mesh);
            row.nanoseconds_per_vertex =
                per_vertex * median_nanoseconds(grid.repetitions, [&] { peer->compute_vertex_normals(); });
            peer->vertex_normals(normals);
          }
          row.vertex_errors = angular_errors(normals, reference);
          if (const std::optional<Weighting> w = parse_weighting(method); w && grid.estimates) {
            std::vector<float> estimated(mesh.vertex_count());
            row.estimate_nanoseconds_per_vertex =
                per_vertex * median_nanoseconds(1, [&] {
                  per_vertex_normal_errors(mesh_view, adjacency, {.method = *w, .threads = 1}, std::span(estimated));
                });
            row.estimate = estimate_quality(normals, reference, estimated);
          }
          rows.push_back(std::move(row));
        }
      }
    }
  }
  return rows;
}

std::vector<Order> convergence_orders(const std::vector<Row>& rows) {
  std::map<std::tuple<std::string, int, std::string>, std::vector<const Row*>> groups;
  std::vector<std::tuple<std::string, int, std::string>> order_of_first;
  for (const Row& r : rows) {
    const auto key = std::tuple(r.surface_name, static_cast<int>(r.tessellation), r.method);
    if (groups[key].empty()) order_of_first.push_back(key);
    groups[key].push_back(&r);
  }
  std::vector<Order> orders;
  for (const auto& key : order_of_first) {
    const std::vector<const Row*>& group = groups[key];
    Order o{group[0]->surface_name, group[0]->tessellation, group[0]->method, std::nullopt};
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    bool usable = group.size() >= 2;
    o.exact = true;
    for (const Row* r : group) {
      o.exact = o.exact && r->vertex_errors.mean < 1e-9;
      if (!(r->vertex_errors.mean > 0) || !(r->mean_edge > 0)) usable = false;
      const double x = std::log(r->mean_edge), y = std::log(r->vertex_errors.mean);
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
      ++n;
    }
    const double denominator = n * sxx - sx * sx;
    if (usable && !o.exact && denominator > 0) o.order = (n * sxy - sx * sy) / denominator;
    orders.push_back(o);
  }
  return orders;
}

}  // namespace normals::accuracy
