// Forward-mode automatic differentiation with three partials: the value and gradient of f in one pass.
#pragma once

#include <cmath>

#include "normals/vec3.h"

namespace normals::implicit {

template <class T>
struct Dual {
  T value{};
  Vec3<T> d{};  // partial derivatives with respect to x, y, z

  constexpr Dual() = default;
  constexpr Dual(T v) : value(v) {}  // a constant: implicit, so literals mix in
  constexpr Dual(T v, Vec3<T> derivative) : value(v), d(derivative) {}

  friend constexpr Dual operator+(Dual a, Dual b) { return {a.value + b.value, a.d + b.d}; }
  friend constexpr Dual operator-(Dual a, Dual b) { return {a.value - b.value, a.d - b.d}; }
  friend constexpr Dual operator-(Dual a) { return {-a.value, -a.d}; }
  friend constexpr Dual operator*(Dual a, Dual b) { return {a.value * b.value, b.value * a.d + a.value * b.d}; }
  friend constexpr Dual operator/(Dual a, Dual b) {
    const T inverse = T(1) / b.value;
    return {a.value * inverse, inverse * (a.d - (a.value * inverse) * b.d)};
  }
  friend constexpr bool operator<(Dual a, Dual b) { return a.value < b.value; }
  friend constexpr bool operator>(Dual a, Dual b) { return a.value > b.value; }
};

// The scalar functions the shapes use, for plain scalars and duals alike.
template <class T>
T value_of(T x) {
  return x;
}
template <class T>
T value_of(Dual<T> x) {
  return x.value;
}

template <class T>
Dual<T> sqrt(Dual<T> x) {
  const T s = std::sqrt(x.value);
  // At 0 the derivative is infinite; the shapes never take sqrt(0) except at singular points (a cone's apex),
  // where a zero derivative is the documented "no direction" the caller flags.
  return {s, s > 0 ? (T(0.5) / s) * x.d : Vec3<T>{}};
}
template <class T>
Dual<T> abs(Dual<T> x) {
  return x.value < 0 ? -x : x;
}
template <class T>
Dual<T> exp(Dual<T> x) {
  const T e = std::exp(x.value);
  return {e, e * x.d};
}
template <class T>
Dual<T> min(Dual<T> a, Dual<T> b) {
  return b.value < a.value ? b : a;
}
template <class T>
Dual<T> max(Dual<T> a, Dual<T> b) {
  return a.value < b.value ? b : a;
}
using std::abs;
using std::exp;
using std::sqrt;
template <class T>
T min(T a, T b) {
  return b < a ? b : a;
}
template <class T>
T max(T a, T b) {
  return a < b ? b : a;
}

}  // namespace normals::implicit
