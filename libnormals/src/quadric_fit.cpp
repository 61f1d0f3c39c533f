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

// The weighted least-squares fit of z by the n functions `row` gives at (x, y), weight 1 / |q|^2 (near points
// matter most: the model is a Taylor expansion about p). The normal equations are summed a block of points at
// a time, one dot product over the block per entry, which vectorizes.
template <int n, class Row>
bool fit(std::span<const Vec3d> local, Row row, std::array<double, n>& x, double relative_pivot = 1e-6) {
  constexpr std::size_t block = 32;
  std::array<std::array<double, n>, n> m{};
  std::array<double, n> r{};
  double a[n][block], wa[n][block], z[block];
  for (std::size_t begin = 0; begin < local.size(); begin += block) {
    const std::size_t count = std::min(block, local.size() - begin);
    for (std::size_t k = 0; k < count; ++k) {
      const Vec3d& q = local[begin + k];
      const std::array<double, n> values = row(q.x, q.y);
      const double w = 1 / (q.x * q.x + q.y * q.y + q.z * q.z);
      for (int i = 0; i < n; ++i) {
        a[i][k] = values[i];
        wa[i][k] = w * values[i];
      }
      z[k] = q.z;
    }
    for (int i = 0; i < n; ++i) {
      double zi = 0;
      for (std::size_t k = 0; k < count; ++k) zi += wa[i][k] * z[k];
      r[i] += zi;
      for (int j = 0; j <= i; ++j) {
        double sum = 0;
        for (std::size_t k = 0; k < count; ++k) sum += wa[i][k] * a[j][k];
        m[i][j] += sum;
      }
    }
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) m[i][j] = m[j][i];
  // 1e-6 by default: the normal equations square the condition number (here at most 1e6); beyond, the fit
  // is too sensitive to where the points happen to lie to be worth more than a lower-order one.
  return solve_normal_equations<n>(m, r, x, relative_pivot);
}

// The neighbours relative to p, times `scale`, in a canonical order and in the frame (t1, t2, n0) of the
// estimate: false where the fit is ill-posed (fewer than 3 points, no extent, no tangent) or p is a sharp
// feature.
bool to_local_frame(Vec3d p, Vec3d n0, std::span<Vec3d> local, Vec3d& t1, Vec3d& t2, double& scale) {
  if (local.size() < 3) return false;
  double extent = 0;
  for (const Vec3d& q : local) extent = std::fmax(extent, max_abs_component(q - p));
  if (!(extent > 0) || !std::isfinite(extent)) return false;
  // Exact power-of-two scale to extent in [0.5, 1): conditions the columns x^2 against x alike at every size.
  scale = std::ldexp(1.0, -std::ilogb(extent) - 1);
  for (Vec3d& q : local) q = scale * (q - p);
  // A canonical order (nearest first, ties by coordinates), so that the sums and the frame do not depend on the
  // order of faces or vertices in the input: the least-squares solve would amplify its rounding.
  std::sort(local.begin(), local.end(), [](const Vec3d& a, const Vec3d& b) {
    const double da = a.x * a.x + a.y * a.y + a.z * a.z, db = b.x * b.x + b.y * b.y + b.z * b.z;
    return da != db ? da < db : std::tie(a.z, a.x, a.y) < std::tie(b.z, b.x, b.y);
  });
  // Tangent t1 towards the nearest neighbour, so that the frame turns with the mesh.
  t1 = normalized_or_zero(local[0] - dot(local[0], n0) * n0);
  if (t1 == Vec3d{}) return false;
  t2 = cross(n0, t1);
  for (Vec3d& d : local) {
    const double height = dot(d, n0);
    if (4 * height * height > dot(d, d)) return false;  // sin 30 degrees: a sharp feature
    d = {dot(d, t1), dot(d, t2), height};
  }
  return true;
}

// The quadric's slopes (dx, dy) at p from points in the local frame: the full quadric from five points, else
// the isotropic one; false when neither is determined.
bool quadric_slopes(std::span<const Vec3d> local, double& dx, double& dy) {
  std::array<double, 5> full;
  if (local.size() >= 5 && fit<5>(
                               local,
                               [](double x, double y) {
                                 return std::array{x * x, x * y, y * y, x, y};
                               },
                               full)) {
    dx = full[3];
    dy = full[4];
    return true;
  }
  std::array<double, 3> isotropic;
  if (fit<3>(
          local,
          [](double x, double y) {
            return std::array{x * x + y * y, x, y};
          },
          isotropic)) {
    dx = isotropic[1];
    dy = isotropic[2];
    return true;
  }
  return false;
}

// The refined normal from the slopes, unless it turns more than 60 degrees from n0.
std::optional<Vec3d> tilted(Vec3d n0, Vec3d t1, Vec3d t2, double dx, double dy) {
  const Vec3d n = normalized_or_zero(n0 - dx * t1 - dy * t2);
  if (!(dot(n, n0) > 0.5)) return std::nullopt;  // cos 60 degrees
  return n;
}

}  // namespace

std::optional<Vec3d> quadric_fit_normal(Vec3d p, Vec3d n0, std::span<Vec3d> neighbours) {
  Vec3d t1, t2;
  double dx = 0, dy = 0, scale;
  if (!to_local_frame(p, n0, neighbours, t1, t2, scale) || !quadric_slopes(neighbours, dx, dy)) return std::nullopt;
  return tilted(n0, t1, t2, dx, dy);
}

std::optional<Vec3d> jet_fit_normal(Vec3d p, Vec3d n0, std::span<Vec3d> neighbours) {
  Vec3d t1, t2;
  double scale;
  if (!to_local_frame(p, n0, neighbours, t1, t2, scale)) return std::nullopt;
  double dx = 0, dy = 0;
  std::array<double, 9> cubic;
  if (neighbours.size() >= 12 && fit<9>(
                                     neighbours,
                                     [](double x, double y) {
                                       const double xx = x * x, yy = y * y;
                                       return std::array{x, y, xx, x * y, yy, xx * x, xx * y, x * yy, yy * y};
                                     },
                                     cubic)) {
    dx = cubic[0];
    dy = cubic[1];
  } else if (!quadric_slopes(neighbours, dx, dy)) {
    return std::nullopt;
  }
  return tilted(n0, t1, t2, dx, dy);
}

// The quartic's monomials span x to x^4 over points at 0.1-1 (scaled): its normal equations' pivots fall to
// ~1e-8 of the largest on well-spread rings (measured: 1e-6 refused a sixth of a uv ellipsoid's vertices), so
// the threshold only refuses the undetermined.
constexpr double quartic_relative_pivot = 1e-12;

std::optional<QuarticModel> fit_quartic_model(Vec3d p, Vec3d n0, std::span<Vec3d> neighbours) {
  QuarticModel model;
  model.p = p;
  model.n0 = n0;
  if (neighbours.size() < 16 || !to_local_frame(p, n0, neighbours, model.t1, model.t2, model.scale) ||
      !fit<14>(neighbours, quartic_terms, model.coefficients, quartic_relative_pivot))
    return std::nullopt;
  return model;
}

std::array<double, 14> quartic_terms(double x, double y) {
  const double xx = x * x, yy = y * y, xy = x * y;
  return {x, y, xx, xy, yy, xx * x, xx * y, x * yy, yy * y, xx * xx, xx * xy, xx * yy, xy * yy, yy * yy};
}

Vec3d QuarticModel::normal() const {
  return normalized_or_zero(n0 - coefficients[0] * t1 - coefficients[1] * t2);
}

Vec3d QuarticModel::lifted(Vec3d q) const {
  const Vec3d d = scale * (q - p);
  const double x = dot(d, t1), y = dot(d, t2);
  const std::array<double, 14> terms = quartic_terms(x, y);
  double z = 0;
  for (int i = 0; i < 14; ++i) z += coefficients[i] * terms[i];
  return p + (1 / scale) * (x * t1 + y * t2 + z * n0);  // exact: scale is a power of two
}

}  // namespace normals::detail
