// The only Mesh_3 translation unit.
#include <cmath>
#include <deque>
#include <functional>
#include <stdexcept>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/facets_in_complex_3_to_triangle_mesh.h>
#include <CGAL/make_mesh_3.h>

#include "normals/implicit/polygonize.h"

namespace normals::implicit {
namespace {

using Kernel = CGAL::Epick;
using Point = Kernel::Point_3;
using Function = std::function<double(const Point&)>;
using BaseDomain = CGAL::Labeled_mesh_domain_3<Kernel>;

// A domain whose initial points come from segments known to cross the surface, one set per component.
class SeededDomain : public BaseDomain {
 public:
  SeededDomain(BaseDomain base, std::vector<std::pair<Point, Point>> seeds)
      : BaseDomain(std::move(base)), seeds_(std::move(seeds)) {}

  struct Construct_initial_points {
    const SeededDomain& domain;
    template <class OutputIterator>
    OutputIterator operator()(OutputIterator points, const int = 0) const {
      for (const auto& [inside, outside] : domain.seeds_) {
        const Kernel::Segment_3 segment(inside, outside);
        const auto surface = domain.do_intersect_surface_object()(segment);
        if (!surface) continue;
        *points++ = std::make_pair(std::get<0>(domain.construct_intersection_object()(segment)),
                                   domain.index_from_surface_patch_index(*surface));
      }
      return points;
    }
  };
  Construct_initial_points construct_initial_points_object() const { return {*this}; }

 private:
  std::vector<std::pair<Point, Point>> seeds_;
};

using Triangulation = CGAL::Mesh_triangulation_3<SeededDomain, CGAL::Default, CGAL::Sequential_tag>::type;
using Complex = CGAL::Mesh_complex_3_in_triangulation_3<Triangulation>;
using Criteria = CGAL::Mesh_criteria_3<Triangulation>;

// Mesh_3 is not free of scale (a sphere of radius 1e-17 was refined until the time budget ran out, one of
// 1e-30 gave no facet at all, one of 1e90 took 17x as long as at radius 1): it meshes the shape scaled by a
// power of two to unit size, `f(scale p)`, and the points are scaled back. Exact, so a shape meshes the same at
// every power-of-two scale; 1 for a shape of unit size.
struct MeshingFrame {
  double scale = 1;
  Bounds bounds;  // the shape's, divided by scale
};

MeshingFrame meshing_frame_of(const ImplicitShape& shape) {
  const Bounds b = shape.bounds();
  const double scale = std::ldexp(1.0, std::ilogb(max_abs_component(b.high - b.low)) - 1);
  return {scale, {(1 / scale) * b.low, (1 / scale) * b.high}};
}

// Grid vertices inside (f < 0), grouped into 6-connected regions; each region gives up to 16 segments from an
// inside vertex to an outside neighbour, spread over its boundary. In the unit frame.
std::vector<std::pair<Point, Point>> seed_segments(const ImplicitShape& shape, const MeshingFrame& frame, int n) {
  const Bounds b = frame.bounds;
  const Vec3d step = (1.0 / n) * (b.high - b.low);
  const auto at = [&](int i, int j, int k) {
    return Vec3d{b.low.x + i * step.x, b.low.y + j * step.y, b.low.z + k * step.z};
  };
  const int m = n + 1;
  const auto id = [m](int i, int j, int k) { return (static_cast<std::size_t>(k) * m + j) * m + i; };
  std::vector<double> value(static_cast<std::size_t>(m) * m * m);
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) value[id(i, j, k)] = shape.evaluate(frame.scale * at(i, j, k));
  std::vector<int> region(value.size(), -1);
  std::vector<std::pair<Point, Point>> seeds;
  const int offsets[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  int regions = 0;
  for (int k0 = 0; k0 < m; ++k0)
    for (int j0 = 0; j0 < m; ++j0)
      for (int i0 = 0; i0 < m; ++i0) {
        if (!(value[id(i0, j0, k0)] < 0) || region[id(i0, j0, k0)] >= 0) continue;
        std::vector<std::pair<Vec3d, Vec3d>> boundary;
        std::deque<std::array<int, 3>> queue{{i0, j0, k0}};
        region[id(i0, j0, k0)] = regions;
        while (!queue.empty()) {
          const auto [i, j, k] = queue.front();
          queue.pop_front();
          for (const auto& o : offsets) {
            const int a = i + o[0], c = j + o[1], d = k + o[2];
            if (a < 0 || c < 0 || d < 0 || a >= m || c >= m || d >= m) continue;
            const std::size_t q = id(a, c, d);
            if (!(value[q] < 0)) {
              boundary.push_back({at(i, j, k), at(a, c, d)});
            } else if (region[q] < 0) {
              region[q] = regions;
              queue.push_back({a, c, d});
            }
          }
        }
        ++regions;
        const std::size_t stride = std::max<std::size_t>(1, boundary.size() / 16);
        for (std::size_t e = 0; e < boundary.size(); e += stride) {
          const auto& [inside, outside] = boundary[e];
          seeds.push_back({Point(inside.x, inside.y, inside.z), Point(outside.x, outside.y, outside.z)});
        }
      }
  return seeds;
}

}  // namespace

PolygonMesh polygonize(const ImplicitShape& shape, const PolygonizeOptions& options) {
  if (const std::string why = unpolygonizable_reason(shape); !why.empty()) throw std::invalid_argument(why);
  const MeshingFrame frame = meshing_frame_of(shape);
  std::vector<std::pair<Point, Point>> seeds = seed_segments(shape, frame, std::max(4, options.seed_grid));
  if (seeds.empty())
    throw std::runtime_error("polygonize: no surface inside the shape's bounds (f never changes sign)");
  const Bounds b = frame.bounds;
  const double scale = frame.scale;
  const Function f = [&shape, scale](const Point& p) { return shape.evaluate(scale * Vec3d{p.x(), p.y(), p.z()}); };
  const CGAL::Bbox_3 box(b.low.x, b.low.y, b.low.z, b.high.x, b.high.y, b.high.z);
  namespace params = CGAL::parameters;
  // CGAL 5.5's Mesh_3 takes Boost.Parameter keywords (name = value).
  SeededDomain domain(
      BaseDomain::create_implicit_mesh_domain(f, box, params::relative_error_bound = options.relative_error),
      std::move(seeds));
  const double size = options.facet_size > 0 ? options.facet_size : shape.feature_size() / 3;
  const double distance = options.facet_distance > 0 ? options.facet_distance : size / 20;
  // Facet criteria only: the cells are not refined (nothing asks for a volume mesh).
  const Criteria criteria(params::facet_angle = options.facet_angle, params::facet_size = size / scale,
                          params::facet_distance = distance / scale);
  const Complex complex = CGAL::make_mesh_3<Complex>(domain, criteria, params::no_perturb(), params::no_exude(),
                                                     params::no_odt(), params::no_lloyd(), params::manifold());

  CGAL::Surface_mesh<Point> surface;
  CGAL::facets_in_complex_3_to_triangle_mesh(complex, surface);
  PolygonMesh mesh;
  std::vector<Index> index(surface.number_of_vertices() + surface.number_of_removed_vertices());
  for (const auto v : surface.vertices()) {
    index[v.idx()] = static_cast<Index>(mesh.positions.size());
    const Point& p = surface.point(v);
    mesh.positions.push_back(scale * Vec3d{p.x(), p.y(), p.z()});
  }
  for (const auto face : surface.faces()) {
    std::vector<Index> corners;
    for (const auto v : CGAL::vertices_around_face(surface.halfedge(face), surface)) corners.push_back(index[v.idx()]);
    mesh.add_face(corners);
  }
  if (mesh.face_count() == 0)  // Mesh_3 found the seeds' crossings but could not start from them
    throw std::runtime_error("polygonize: Mesh_3 made no facet of the surface (is it thinner than the facet size?)");
  // Outward: f increases along the outside; turn every face whose normal points into f < 0.
  std::size_t inward = 0;
  for (std::size_t fi = 0; fi < mesh.face_count(); ++fi) {
    const Index* c = mesh.face_indices.data() + mesh.face_offsets[fi];
    const Vec3d n = cross(mesh.positions[c[1]] - mesh.positions[c[0]], mesh.positions[c[2]] - mesh.positions[c[0]]);
    const Vec3d centre = (1.0 / 3) * (mesh.positions[c[0]] + mesh.positions[c[1]] + mesh.positions[c[2]]);
    const double probe = 1e-3 * size;
    inward +=
        shape.evaluate(centre + probe * normalized_or_zero(n)) < shape.evaluate(centre - probe * normalized_or_zero(n));
  }
  if (2 * inward > mesh.face_count())
    for (std::size_t fi = 0; fi < mesh.face_count(); ++fi)
      std::swap(mesh.face_indices[mesh.face_offsets[fi] + 1], mesh.face_indices[mesh.face_offsets[fi] + 2]);
  return mesh;
}

}  // namespace normals::implicit
