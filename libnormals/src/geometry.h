// Numerically careful building blocks shared by the normal methods.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "normals/vec3.h"

namespace normals::detail {

constexpr double unit_roundoff = std::numeric_limits<double>::epsilon() / 2;

// The power of two that brings a vector whose largest component is m into [0.5, 1), so that products of two
// or four such components neither overflow nor underflow. Exact: scaling by it changes no bit of a mantissa.
inline double power_of_two_scale(double m) {
  // Inside this range, squared lengths of cross products (m^4) stay normal doubles; skip the cost.
  constexpr double low = 0x1p-240;
  constexpr double high = 0x1p+240;
  if ((m > low && m < high) || !(m > 0) || !std::isfinite(m)) return 1.0;
  // Clamped so that the factor itself is a normal double even for subnormal or near-overflow m.
  return std::ldexp(1.0, std::clamp(-std::ilogb(m) - 1, -1000, 1000));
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
