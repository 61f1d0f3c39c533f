// Numerically careful building blocks shared by the normal methods.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "normals/mesh.h"
#include "normals/vec3.h"

namespace normals::detail {

constexpr double unit_roundoff = std::numeric_limits<double>::epsilon() / 2;

// The power of two 2^-(ilogb(m) + 1), which brings m > 0 into [0.5, 1), clamped so that the factor itself is
// a normal double: for a subnormal m (below 2^-1000) the product stays below 0.5 instead of the factor
// overflowing to infinity. Exact: scaling by it changes no bit of a mantissa.
inline double unit_scale(double m) {
  return std::ldexp(1.0, std::clamp(-std::ilogb(m) - 1, -1000, 1000));
}

// The power of two that brings a vector whose largest component is m into [0.5, 1), so that products of two
// or four such components neither overflow nor underflow. Exact: scaling by it changes no bit of a mantissa.
inline double power_of_two_scale(double m) {
  // Inside this range, squared lengths of cross products (m^4), even times a rounding bound (2^-94), stay
  // normal doubles; skip the cost.
  constexpr double low = 0x1p-200;
  constexpr double high = 0x1p+240;
  if ((m > low && m < high) || !(m > 0) || !std::isfinite(m)) return 1.0;
  return unit_scale(m);
}

inline Vec3d to_double(Vec3d a) {
  return a;
}
inline Vec3d to_double(Vec3f a) {
  return {a.x, a.y, a.z};
}

template <class T>
Vec3<T> from_double(Vec3d a) {
  return {static_cast<T>(a.x), static_cast<T>(a.y), static_cast<T>(a.z)};
}

inline double max3(double a, double b, double c) {
  const double ab = a > b ? a : b;
  return ab > c ? ab : c;
}

// Squared lengths at or above this are normal doubles with room to spare: the fast paths compare them
// directly; below it they defer to the careful, rescaling ones.
constexpr double normal_squared_floor = 0x1p-1000;

// Position i of a flat coordinate array (x0 y0 z0 x1 ...), in double: GCC 12 does not vectorize loads of
// Vec3<double> members through a Vec3 pointer, but does through a flat one.
template <class T>
Vec3d load_position(const T* coordinates, Index i) {
  const std::size_t at = 3 * std::size_t{i};
  return {static_cast<double>(coordinates[at]), static_cast<double>(coordinates[at + 1]),
          static_cast<double>(coordinates[at + 2])};
}

template <class T>
const T* flat_coordinates(std::span<const Vec3<T>> positions) {
  static_assert(sizeof(Vec3<T>) == 3 * sizeof(T));
  return &positions.data()->x;
}

// Whether every face is a triangle (then the corners of face f are 3f..3f+2).
template <class T>
bool all_triangles(const MeshView<T>& mesh) {
  return mesh.corner_count() == 3 * mesh.face_count() &&
         std::adjacent_find(mesh.face_offsets.begin(), mesh.face_offsets.end(),
                            [](Index a, Index b) { return b - a != 3; }) == mesh.face_offsets.end();
}

// The end of the run of triangles starting at face f (f itself when it is no triangle), at most `end`: the
// stretch the fast loops take in one go.
inline std::size_t triangle_run_end(std::span<const Index> face_offsets, std::size_t f, std::size_t end) {
  while (f < end && face_offsets[f + 1] - face_offsets[f] == 3) ++f;
  return f;
}

// Component-wise, so that compilers see selects of doubles (which they vectorize) rather than struct copies.
inline double select(bool condition, double a, double b) {
  return condition ? a : b;
}
inline Vec3d select(bool condition, Vec3d a, Vec3d b) {
  return {select(condition, a.x, b.x), select(condition, a.y, b.y), select(condition, a.z, b.z)};
}

// A triangle's edges and the cross product it is judged by: the two shortest edges, at the corner opposite
// the longest one, give the smallest rounding error.
struct TriangleCross {
  Vec3d cross;             // of the two shortest edges: twice the area vector, in scaled units
  double squared_length;   // dot(cross, cross)
  double bound_squared;    // |cross| <= sqrt(bound_squared) is rounding noise: no direction
  Vec3d edges[3];          // scaled e0 = p1 - p0, e1 = p2 - p1, e2 = p0 - p2
  double edge_squared[3];  // their squared lengths
  double longest_squared;  // the largest of them
  double scale = 1;        // the power of two the edges were multiplied by (1 in the common case)
};

// From the edges as they are. Branch-free (selects), so that loops over faces vectorize; which edge is
// longest is a coin toss from face to face, and a branch on it would be mispredicted half the time.
// Scalar by scalar: GCC 12 copies whole Vec3d members through the stack otherwise, and the wide reload of two
// narrow stores stalls the loop (store forwarding fails) on every face.
inline TriangleCross cross_of_edges(Vec3d e0, Vec3d e1, Vec3d e2) {
  TriangleCross t;
  const double l0 = e0.x * e0.x + e0.y * e0.y + e0.z * e0.z;
  const double l1 = e1.x * e1.x + e1.y * e1.y + e1.z * e1.z;
  const double l2 = e2.x * e2.x + e2.y * e2.y + e2.z * e2.z;
  const bool longest_is_0 = (l0 >= l1) & (l0 >= l2);
  const bool longest_is_1 = !longest_is_0 & (l1 >= l2);
  // a: the edge after the longest, b: the one before; cross(b, a) = cross(a, -b), oriented like the triangle.
  const double ax = select(longest_is_0, e2.x, select(longest_is_1, e0.x, e1.x));
  const double ay = select(longest_is_0, e2.y, select(longest_is_1, e0.y, e1.y));
  const double az = select(longest_is_0, e2.z, select(longest_is_1, e0.z, e1.z));
  const double bx = select(longest_is_0, e1.x, select(longest_is_1, e2.x, e0.x));
  const double by = select(longest_is_0, e1.y, select(longest_is_1, e2.y, e0.y));
  const double bz = select(longest_is_0, e1.z, select(longest_is_1, e2.z, e0.z));
  const double la_lb = select(longest_is_0, l2 * l1, select(longest_is_1, l0 * l2, l1 * l0));
  t.cross.x = by * az - bz * ay;
  t.cross.y = bz * ax - bx * az;
  t.cross.z = bx * ay - by * ax;
  t.squared_length = t.cross.x * t.cross.x + t.cross.y * t.cross.y + t.cross.z * t.cross.z;
  constexpr double relative_bound = 32 * unit_roundoff;
  t.bound_squared = relative_bound * relative_bound * la_lb;
  t.edges[0].x = e0.x;
  t.edges[0].y = e0.y;
  t.edges[0].z = e0.z;
  t.edges[1].x = e1.x;
  t.edges[1].y = e1.y;
  t.edges[1].z = e1.z;
  t.edges[2].x = e2.x;
  t.edges[2].y = e2.y;
  t.edges[2].z = e2.z;
  t.edge_squared[0] = l0;
  t.edge_squared[1] = l1;
  t.edge_squared[2] = l2;
  t.longest_squared = select(longest_is_0, l0, select(longest_is_1, l1, l2));
  return t;
}

// With the edges rescaled by an exact power of two when their largest component lies outside the range where
// m^4 (times a rounding bound) stays a normal double.
inline TriangleCross triangle_cross(Vec3d p0, Vec3d p1, Vec3d p2) {
  Vec3d e0 = p1 - p0;  // opposite p2
  Vec3d e1 = p2 - p1;  // opposite p0
  Vec3d e2 = p0 - p2;  // opposite p1
  const double m = max3(max_abs_component(e0), max_abs_component(e1), max_abs_component(e2));
  const double scale = power_of_two_scale(m);
  if (scale != 1) {
    e0 = scale * e0;
    e1 = scale * e1;
    e2 = scale * e2;
  }
  TriangleCross t = cross_of_edges(e0, e1, e2);
  t.scale = scale;
  return t;
}

// Whether the comparisons of squared_length against bound_squared are exact enough to decide degeneracy
// directly: finite and not down among the subnormals (where the careful path rescales the cross product).
inline bool decidable_directly(const TriangleCross& t) {
  return (t.squared_length < std::numeric_limits<double>::infinity()) &
         ((t.squared_length >= normal_squared_floor) | (t.bound_squared >= normal_squared_floor));
}

// Whether cross_of_edges on unscaled edges gives triangle_cross's bits and a direct decision: the longest
// edge's squared length brackets the largest component m (m^2 <= longest <= 3 m^2) inside the range where
// triangle_cross does not rescale, and rescaling by a power of two is exact while nothing overflows or
// underflows. The fast loops take such faces; the others go the careful way.
inline bool judged_unscaled(const TriangleCross& t) {
  return (t.longest_squared > 0x1p-398) & (t.longest_squared < 0x1p+480) & decidable_directly(t);
}

// One triangle of the branch-free runs (face normals and face terms, so both have the same bits): the cross of
// its two shortest edges, and whether the loop decides the face itself (judged_unscaled) as degenerate
// (zero) or not (live); magnitude is |cross| for a live face and 1 otherwise, so that
// divided_by_length(t.cross, magnitude) is triangle_normal's unit normal. Neither flag: rescaling needed,
// the face goes the careful way.
struct RunTriangle {
  TriangleCross t;
  bool zero;
  bool live;
  double magnitude;
};

// Always inlined: the vectorized face loops call it once a face, and GCC's limit on how much a translation
// unit may grow by inlining once left it a call (angle's loop 3x slower after an unrelated addition).
template <class T>
[[gnu::always_inline]] inline RunTriangle run_triangle(const T* __restrict coordinates,
                                                       const Index* __restrict corners) {
  const Vec3d p0 = load_position(coordinates, corners[0]);
  const Vec3d p1 = load_position(coordinates, corners[1]);
  const Vec3d p2 = load_position(coordinates, corners[2]);
  RunTriangle r;
  r.t = cross_of_edges(p1 - p0, p2 - p1, p0 - p2);
  const bool judged = judged_unscaled(r.t);
  r.zero = judged & !(r.t.squared_length > r.t.bound_squared);
  r.live = judged & !r.zero;
  r.magnitude = std::sqrt(r.live ? r.t.squared_length : 1.0);
  return r;
}

// What a fast loop over a run of triangles found: degenerate faces among those it judged, and faces it left
// marked for the careful way.
struct RunCounts {
  std::size_t degenerate = 0;
  std::size_t marked = 0;
};

// Walks faces [begin, end) as the fast loops do: each run of triangles through fast(run_begin, run_end),
// which returns its RunCounts and marks the faces it could not judge (marked(f)), redone by careful(f)
// (which returns 1 for a degenerate face), as is every polygon. The marks are looked for only in runs with
// some. Returns the number of degenerate faces.
template <class Fast, class Marked, class Careful>
std::size_t walk_triangle_runs(std::span<const Index> face_offsets, std::size_t begin, std::size_t end,
                               const Fast& fast, const Marked& marked, const Careful& careful) {
  std::size_t degenerate = 0;
  for (std::size_t f = begin; f < end;) {
    const std::size_t run_end = triangle_run_end(face_offsets, f, end);
    if (run_end == f) {
      degenerate += careful(f++);
      continue;
    }
    const RunCounts counts = fast(f, run_end);
    degenerate += counts.degenerate;
    for (std::size_t g = f; g < run_end && counts.marked > 0; ++g)
      if (marked(g)) degenerate += careful(g);
    f = run_end;
  }
  return degenerate;
}

// atan2(s, c) for s >= 0, in [0, pi], with a relative error of a few units in the last place: Cephes' rational
// approximation of atan on [0, tan(pi/8)] after an exact-enough reduction, with one division for the
// reduction and one for the approximation. Several times cheaper than std::atan2, and needs no branches.
// Requires s and c finite, not both zero.
[[gnu::always_inline]] inline double corner_angle(double s, double c) {
  constexpr double quarter_pi = 0x1.921fb54442d18p-1;
  constexpr double half_pi = 0x1.921fb54442d18p+0;
  constexpr double pi = 0x1.921fb54442d18p+1;
  constexpr double pi_low = 1.2246467991473532e-16;  // pi - double(pi)
  const double ac = std::fabs(c);
  const bool steep = s > ac;  // beyond pi/4 from the c axis: atan2 = pi/2 - atan(ac / s)
  const double lo = s < ac ? s : ac;
  const double hi = s < ac ? ac : s;
  // t = lo / hi in [0, 1]; beyond tan(pi/8), atan t = pi/4 + atan((lo - hi) / (lo + hi)).
  const bool upper = lo > 0.41421356237309504880 * hi;
  const double x = (upper ? lo - hi : lo) / (upper ? hi + lo : hi);
  const double z = x * x;
  const double p =
      (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z - 7.500855792314704667340e1) * z -
       1.228866684490136173410e2) *
          z -
      6.485021904942025371773e1;
  const double q =
      ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z + 4.328810604912902668951e2) * z +
       4.853903996359136964868e2) *
          z +
      1.945506571482613964425e2;
  double a = x + x * (z * p / q);
  a = upper ? quarter_pi + (a + 0.25 * pi_low) : a;
  a = steep ? half_pi + (0.5 * pi_low - a) : a;
  return c < 0 ? pi + (pi_low - a) : a;
}

// The angle between a and b in [0, pi]: atan2(|a x b|, a.b) is accurate for every angle, where acos of the
// normalized dot product loses half the digits near 0 and pi. Zero for a zero vector.
inline double angle_between(Vec3d a, Vec3d b) {
  const double ma = max_abs_component(a);
  const double mb = max_abs_component(b);
  const double scale = power_of_two_scale(ma > mb ? ma : mb);
  a = scale * a;
  b = scale * b;
  return std::atan2(length(cross(a, b)), dot(a, b));
}

}  // namespace normals::detail
