// A 3-vector of float or double: positions, edge vectors and normals.
#pragma once

#include <cmath>

namespace normals {

template <class T>
struct Vec3 {
  T x = 0;
  T y = 0;
  T z = 0;

  constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr const T& operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }

  friend constexpr Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend constexpr Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend constexpr Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
  friend constexpr Vec3 operator*(T s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
  friend constexpr Vec3 operator*(Vec3 a, T s) { return {s * a.x, s * a.y, s * a.z}; }
  constexpr Vec3& operator+=(Vec3 b) {
    x += b.x;
    y += b.y;
    z += b.z;
    return *this;
  }
  friend constexpr bool operator==(Vec3 a, Vec3 b) = default;
};

using Vec3d = Vec3<double>;
using Vec3f = Vec3<float>;

template <class T>
constexpr T dot(Vec3<T> a, Vec3<T> b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

template <class T>
constexpr Vec3<T> cross(Vec3<T> a, Vec3<T> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

template <class T>
constexpr T max_abs_component(Vec3<T> a) {
  const T ax = std::fabs(a.x);
  const T ay = std::fabs(a.y);
  const T az = std::fabs(a.z);
  const T axy = ax > ay ? ax : ay;  // the nested choice, written so that it compiles to max instructions
  return axy > az ? axy : az;       // rather than to a branch on which component is largest
}

// Squared lengths of vectors whose largest component lies in [safe_low, safe_high] neither overflow nor
// underflow, so the fast paths below need no rescaling there.
template <class T>
constexpr T safe_low = sizeof(T) == 4 ? T(0x1p-60) : T(0x1p-500);
template <class T>
constexpr T safe_high = sizeof(T) == 4 ? T(0x1p+60) : T(0x1p+500);

// a * 2^k, exactly, for any k (std::ldexp never overflows in an intermediate step, unlike a * (1 / m)).
template <class T>
Vec3<T> times_power_of_two(Vec3<T> a, int k) {
  return {std::ldexp(a.x, k), std::ldexp(a.y, k), std::ldexp(a.z, k)};
}

// Euclidean length without overflow or underflow, so lengths near 1e300 or 1e-300 in double (1e30, 1e-30 in
// float), subnormal ones included, come out right. Zero for a zero vector; m itself (inf or NaN) if not finite.
template <class T>
T length(Vec3<T> a) {
  const T m = max_abs_component(a);
  if (m > safe_low<T> && m < safe_high<T>) return std::sqrt(dot(a, a));
  if (!(m > 0) || !std::isfinite(m)) return m > 0 ? m : T(0);
  const int k = -std::ilogb(m);
  const Vec3<T> s = times_power_of_two(a, k);
  return std::ldexp(std::sqrt(dot(s, s)), -k);
}

// a / length, the one way this project normalizes (every path that must agree bit for bit uses it): dividing,
// not multiplying by a reciprocal, rounds each component once, so axis-aligned normals come out exact; adding
// +0 turns a -0 component into +0, so equal directions have equal bits.
template <class T>
Vec3<T> divided_by_length(Vec3<T> a, T length) {
  return {a.x / length + T(0), a.y / length + T(0), a.z / length + T(0)};
}

// Unit vector along a, or the zero vector when a is zero or not finite (never NaN). Always inlined: GCC left it a
// call in the fits, with its argument passed through memory (the jet and the quadric 3-5% slower).
template <class T>
[[gnu::always_inline]] inline Vec3<T> normalized_or_zero(Vec3<T> a) {
  const T m = max_abs_component(a);
  if (!(m > safe_low<T> && m < safe_high<T>)) {
    if (!(m > 0) || !std::isfinite(m)) return {};
    a = times_power_of_two(a, -std::ilogb(m));
  }
  return divided_by_length(a, std::sqrt(dot(a, a)));
}

template <class T>
bool is_finite(Vec3<T> a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

}  // namespace normals
