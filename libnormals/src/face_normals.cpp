#include "normals/face_normals.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "face_pass.h"
#include "geometry.h"
#include "parallel.h"

namespace normals {
namespace {

using detail::power_of_two_scale;
using detail::to_double;
using detail::unit_roundoff;

// A normal vector no longer than its own rounding-error bound carries no direction.
FaceNormal from_area_vector(Vec3d area_vector, double error_bound, double inverse_scale_squared) {
  const double m = max_abs_component(area_vector);
  if (!(m > 0) || !std::isfinite(m)) return {};
  // Components far below 1 (a face with one huge and two small extents, after rescaling its edges) would make
  // the squared length subnormal and lose digits: bring the vector near 1 by an exact power of two first.
  const double scale = m < safe_low<double> ? power_of_two_scale(m) : 1.0;
  area_vector = scale * area_vector;
  const double magnitude = std::sqrt(dot(area_vector, area_vector));
  if (!(magnitude > error_bound * scale) || !std::isfinite(magnitude)) return {};
  return {divided_by_length(area_vector, magnitude), 0.5 * (magnitude / scale) * inverse_scale_squared};
}

FaceNormal triangle_normal(Vec3d p0, Vec3d p1, Vec3d p2) {
  const detail::TriangleCross t = detail::triangle_cross(p0, p1, p2);
  const double inverse_scale_squared = 1.0 / (t.scale * t.scale);
  if (detail::decidable_directly(t)) {
    if (!(t.squared_length > t.bound_squared)) return {};
    const double magnitude = std::sqrt(t.squared_length);
    return {divided_by_length(t.cross, magnitude), 0.5 * magnitude * inverse_scale_squared};
  }
  // A subnormal squared length, or non-finite input: the rescaling path.
  return from_area_vector(t.cross, std::sqrt(t.bound_squared), inverse_scale_squared);
}

template <class T>
FaceNormal polygon_normal(std::span<const Vec3<T>> positions, std::span<const Index> corners) {
  const std::size_t n = corners.size();
  if (n < 3) return {};
  const Vec3d origin = to_double(positions[corners[0]]);
  double m = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const double mi = max_abs_component(to_double(positions[corners[i]]) - origin);
    m = mi > m || mi != mi ? mi : m;  // keeps a NaN, rejected below
  }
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
namespace {

// Faces [begin, end), all triangles, in a loop without branches so that it vectorizes: triangle_normal's
// bits where cross_of_edges needs no rescaling (judged_unscaled); the other faces get a NaN normal, to be
// redone carefully by the caller. Returns the degenerate faces among the judged ones and the marked ones.
// Not inlined, and over plain pointers: inlined into a worker lambda, or reading positions through the
// mesh's span of Vec3<double>, GCC 12 leaves the loop scalar. area is null without areas.
template <class T, class Out, bool WithAreas>
[[gnu::noinline]] RunCounts triangle_normals_loop(const T* __restrict coordinates, const Index* __restrict corner,
                                                  std::size_t count, Vec3<Out>* __restrict normal,
                                                  Out* __restrict area) {
  std::size_t degenerate = 0;
  std::size_t marked = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const RunTriangle r = run_triangle(coordinates, corner + 3 * k);
    degenerate += r.zero;
    marked += !(r.zero | r.live);
    const Vec3d unit = divided_by_length(r.t.cross, r.magnitude);
    constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();
    normal[k] = from_double<Out>(select(r.live, unit, select(r.zero, Vec3d{}, Vec3d{not_a_number, 0, 0})));
    if constexpr (WithAreas) area[k] = static_cast<Out>(r.live ? 0.5 * r.magnitude : 0.0);
  }
  return {degenerate, marked};
}

template <class T, class Out, bool WithAreas>
RunCounts triangle_normals(const MeshView<T>& mesh, std::size_t begin, std::size_t end, std::span<Vec3<Out>> normals,
                           std::span<Out> areas) {
  return triangle_normals_loop<T, Out, WithAreas>(flat_coordinates(mesh.positions),
                                                  mesh.face_indices.data() + mesh.face_offsets[begin], end - begin,
                                                  normals.data() + begin, WithAreas ? areas.data() + begin : nullptr);
}

}  // namespace

template <class T, class Out>
std::size_t compute_face_normals(const MeshView<T>& mesh, std::span<Vec3<Out>> normals, std::span<Out> areas,
                                 int threads) {
  check_structure(mesh, "face normals", threads);
  const std::size_t faces = mesh.face_count();
  if (normals.size() != faces) throw std::invalid_argument("face normals: normals.size() != face count");
  if (!areas.empty() && areas.size() != faces) throw std::invalid_argument("face normals: areas.size() != face count");

  std::size_t degenerate[max_workers] = {};
  parallel_for(faces, threads, 1 << 14, [&](int worker, std::size_t begin, std::size_t end) {
    const auto careful = [&](std::size_t f) -> std::size_t {
      const Index first = mesh.face_offsets[f];
      const FaceNormal face =
          face_normal(mesh.positions, mesh.face_indices.subspan(first, mesh.face_offsets[f + 1] - first));
      normals[f] = from_double<Out>(face.normal);
      if (!areas.empty()) areas[f] = static_cast<Out>(face.area);
      return face.normal == Vec3d{};
    };
    const auto fast = [&](std::size_t run_begin, std::size_t run_end) {
      return areas.empty() ? triangle_normals<T, Out, false>(mesh, run_begin, run_end, normals, areas)
                           : triangle_normals<T, Out, true>(mesh, run_begin, run_end, normals, areas);
    };
    const std::size_t local_degenerate = walk_triangle_runs(
        mesh.face_offsets, begin, end, fast, [&](std::size_t f) { return std::isnan(normals[f].x); }, careful);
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
