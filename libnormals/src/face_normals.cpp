#include "normals/face_normals.h"

#include <algorithm>
#include <stdexcept>

#include "face_pass.h"
#include "geometry.h"
#include "parallel.h"

namespace normals {
namespace {

using detail::power_of_two_scale;
using detail::to_double;
using detail::unit_roundoff;

// A normal vector whose length is within `bound` of zero carries no direction: its rounding error can be as
// large as itself. The bound is a generous multiple of the forward error of the cross products.
FaceNormal from_area_vector(Vec3d area_vector, double error_bound, double inverse_scale_squared) {
  const double magnitude = length(area_vector);
  if (!(magnitude > error_bound) || !std::isfinite(magnitude)) return {};
  return {normalized_or_zero(area_vector), 0.5 * magnitude * inverse_scale_squared};
}

FaceNormal triangle_normal(Vec3d p0, Vec3d p1, Vec3d p2) {
  Vec3d e0 = p1 - p0;  // opposite p2
  Vec3d e1 = p2 - p1;  // opposite p0
  Vec3d e2 = p0 - p2;  // opposite p1
  const double m = std::fmax(max_abs_component(e0), std::fmax(max_abs_component(e1), max_abs_component(e2)));
  if (!(m > 0) || !std::isfinite(m)) return {};
  const double scale = power_of_two_scale(m);
  e0 = scale * e0;
  e1 = scale * e1;
  e2 = scale * e2;
  const double l0 = dot(e0, e0);
  const double l1 = dot(e1, e1);
  const double l2 = dot(e2, e2);
  // Cross the two shortest edges, i.e. at the corner opposite the longest one: the smallest rounding error.
  Vec3d a, b;
  double la, lb;
  if (l0 >= l1 && l0 >= l2) {  // corner p2: edges p2->p0 and p2->p1
    a = e2, b = -e1, la = l2, lb = l1;
  } else if (l1 >= l2) {  // corner p0: edges p0->p1 and p0->p2
    a = e0, b = -e2, la = l0, lb = l2;
  } else {  // corner p1: edges p1->p2 and p1->p0
    a = e1, b = -e0, la = l1, lb = l0;
  }
  const Vec3d n = cross(a, b);
  const double bound = 32 * unit_roundoff * std::sqrt(la) * std::sqrt(lb);
  return from_area_vector(n, bound, 1.0 / (scale * scale));
}

template <class T>
FaceNormal polygon_normal(std::span<const Vec3<T>> positions, std::span<const Index> corners) {
  const std::size_t n = corners.size();
  if (n < 3) return {};
  const Vec3d origin = to_double(positions[corners[0]]);
  double m = 0;
  for (std::size_t i = 1; i < n; ++i) m = std::fmax(m, max_abs_component(to_double(positions[corners[i]]) - origin));
  if (!(m > 0) || !std::isfinite(m)) return {};
  const double scale = power_of_two_scale(m);
  // Newell's vector as the fan sum about p0: exact for concave polygons, and relative to p0 so that a mesh
  // far from the origin loses no more digits than its edges carry.
  Vec3d sum{};
  double magnitude_sum = 0;
  Vec3d previous = scale * (to_double(positions[corners[1]]) - origin);
  for (std::size_t i = 2; i < n; ++i) {
    const Vec3d current = scale * (to_double(positions[corners[i]]) - origin);
    sum += cross(previous, current);
    magnitude_sum += length(previous) * length(current);
    previous = current;
  }
  const double bound = 4 * static_cast<double>(n + 8) * unit_roundoff * magnitude_sum;
  return from_area_vector(sum, bound, 1.0 / (scale * scale));
}

}  // namespace

template <class T>
FaceNormal face_normal(std::span<const Vec3<T>> positions, std::span<const Index> corners) {
  if (corners.size() == 3)
    return triangle_normal(to_double(positions[corners[0]]), to_double(positions[corners[1]]),
                           to_double(positions[corners[2]]));
  return polygon_normal(positions, corners);
}

namespace detail {

template <class T, class Out>
std::size_t compute_face_normals(const MeshView<T>& mesh, std::span<Vec3<Out>> normals, std::span<Out> areas,
                                 int threads) {
  check_structure(mesh, "face normals");
  const std::size_t faces = mesh.face_count();
  if (normals.size() != faces) throw std::invalid_argument("face normals: normals.size() != face count");
  if (!areas.empty() && areas.size() != faces) throw std::invalid_argument("face normals: areas.size() != face count");

  std::size_t degenerate[max_workers] = {};
  parallel_for(faces, threads, 1 << 14, [&](int worker, std::size_t begin, std::size_t end) {
    std::size_t local_degenerate = 0;
    for (std::size_t f = begin; f < end; ++f) {
      const Index first = mesh.face_offsets[f];
      const FaceNormal face =
          face_normal(mesh.positions, mesh.face_indices.subspan(first, mesh.face_offsets[f + 1] - first));
      normals[f] = from_double<Out>(face.normal);
      if (!areas.empty()) areas[f] = static_cast<Out>(face.area);
      local_degenerate += face.normal == Vec3d{};
    }
    degenerate[worker] = local_degenerate;
  });
  std::size_t total = 0;
  for (const std::size_t d : degenerate) total += d;
  return total;
}

template std::size_t compute_face_normals(const MeshView<float>&, std::span<Vec3<float>>, std::span<float>, int);
template std::size_t compute_face_normals(const MeshView<float>&, std::span<Vec3<double>>, std::span<double>, int);
template std::size_t compute_face_normals(const MeshView<double>&, std::span<Vec3<double>>, std::span<double>, int);

}  // namespace detail

template <class T>
std::size_t per_face_normals(const MeshView<T>& mesh, std::span<Vec3<T>> normals, std::span<T> areas,
                             const FaceNormalsOptions& options) {
  return detail::compute_face_normals(mesh, normals, areas, options.threads);
}

template FaceNormal face_normal(std::span<const Vec3<float>>, std::span<const Index>);
template FaceNormal face_normal(std::span<const Vec3<double>>, std::span<const Index>);
template std::size_t per_face_normals(const MeshView<float>&, std::span<Vec3<float>>, std::span<float>,
                                      const FaceNormalsOptions&);
template std::size_t per_face_normals(const MeshView<double>&, std::span<Vec3<double>>, std::span<double>,
                                      const FaceNormalsOptions&);

}  // namespace normals
