#include "quadric_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

namespace normals::detail {
namespace {

// Solves the symmetric positive definite system m x = r (n unknowns) by Cholesky; false when a pivot falls
// below `relative` of the largest diagonal entry (the points do not determine the model).
template <int n>
bool solve_normal_equations(std::array<std::array<double, n>, n> m, std::array<double, n> r, std::array<double, n>& x,
                            double relative) {
  double largest = 0;
  for (int i = 0; i < n; ++i) largest = std::fmax(largest, m[i][i]);
  if (!(largest > 0)) return false;
  for (int j = 0; j < n; ++j) {
    double pivot = m[j][j];
    for (int k = 0; k < j; ++k) pivot -= m[j][k] * m[j][k];
    if (!(pivot > relative * largest)) return false;
    const double root = std::sqrt(pivot);
    m[j][j] = root;
    for (int i = j + 1; i < n; ++i) {
      double value = m[i][j];
      for (int k = 0; k < j; ++k) value -= m[i][k] * m[j][k];
      m[i][j] = value / root;
    }
  }
  for (int i = 0; i < n; ++i) {  // forward: L y = r
    double value = r[i];
    for (int k = 0; k < i; ++k) value -= m[i][k] * x[k];
    x[i] = value / m[i][i];
  }
  for (int i = n - 1; i >= 0; --i) {  // backward: L^T x = y
    double value = x[i];
    for (int k = i + 1; k < n; ++k) value -= m[k][i] * x[k];
    x[i] = value / m[i][i];
  }
  return true;
}

template <int n, class Row>
bool fit(std::span<const Vec3d> local, Row row, std::array<double, n>& x) {
  std::array<std::array<double, n>, n> m{};
  std::array<double, n> r{};
  for (const Vec3d& q : local) {
    const std::array<double, n> a = row(q.x, q.y);
    const double w = 1 / (q.x * q.x + q.y * q.y + q.z * q.z);
    for (int i = 0; i < n; ++i) {
      r[i] += w * a[i] * q.z;
      for (int j = 0; j <= i; ++j) m[i][j] += w * a[i] * a[j];
    }
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) m[i][j] = m[j][i];
  // 1e-6: the normal equations square the condition number (here at most 1e6); beyond, the fit is too
  // sensitive to where the points happen to lie to be worth more than the isotropic one.
  return solve_normal_equations<n>(m, r, x, 1e-6);
}

}  // namespace

std::optional<Vec3d> quadric_fit_normal(Vec3d p, Vec3d n0, std::span<Vec3d> neighbours) {
  if (neighbours.size() < 3) return std::nullopt;
  double extent = 0;
  for (const Vec3d& q : neighbours) extent = std::fmax(extent, max_abs_component(q - p));
  if (!(extent > 0) || !std::isfinite(extent)) return std::nullopt;
  // Exact power-of-two scale to extent in [0.5, 1): conditions the columns x^2 against x alike at every size.
  const double scale = std::ldexp(1.0, -std::ilogb(extent) - 1);

  const std::span<Vec3d> local = neighbours;
  for (Vec3d& q : local) q = scale * (q - p);
  // A canonical order (nearest first, ties by coordinates), so that the sums and the frame do not depend on the
  // order of faces or vertices in the input: the least-squares solve would amplify its rounding.
  std::sort(local.begin(), local.end(), [](Vec3d a, Vec3d b) {
    return std::tuple(dot(a, a), a.z, a.x, a.y) < std::tuple(dot(b, b), b.z, b.x, b.y);
  });
  // Tangent t1 towards the nearest neighbour, so that the frame turns with the mesh.
  const Vec3d t1 = normalized_or_zero(local[0] - dot(local[0], n0) * n0);
  if (t1 == Vec3d{}) return std::nullopt;
  const Vec3d t2 = cross(n0, t1);
  for (Vec3d& d : local) {
    const double height = dot(d, n0);
    if (2 * std::fabs(height) > length(d)) return std::nullopt;  // sin 30 degrees: a sharp feature
    d = {dot(d, t1), dot(d, t2), height};
  }

  double dx = 0, dy = 0;
  std::array<double, 5> full;
  std::array<double, 3> isotropic;
  if (local.size() >= 5 && fit<5>(
                               local,
                               [](double x, double y) {
                                 return std::array{x * x, x * y, y * y, x, y};
                               },
                               full)) {
    dx = full[3];
    dy = full[4];
  } else if (fit<3>(
                 local,
                 [](double x, double y) {
                   return std::array{x * x + y * y, x, y};
                 },
                 isotropic)) {
    dx = isotropic[1];
    dy = isotropic[2];
  } else {
    return std::nullopt;
  }
  const Vec3d n = normalized_or_zero(n0 - dx * t1 - dy * t2);
  if (!(dot(n, n0) > 0.5)) return std::nullopt;  // cos 60 degrees
  return n;
}

}  // namespace normals::detail
