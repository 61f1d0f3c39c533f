#include "quadric_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <vector>

namespace normals::detail {
namespace {

// Solves the symmetric positive definite system m x = r (n unknowns) by Cholesky, from m's lower triangle
// (its entries below the diagonal become the factor's, whose diagonal is kept as reciprocals apart; the upper
// triangle is never read); false when a pivot falls below `relative` of the largest diagonal entry (the points
// do not determine the model). Each column is scaled by the reciprocal of its pivot's root, computed once: a
// division per entry was the solve's critical path.
template <int n>
bool solve_normal_equations(std::array<std::array<double, n>, n>& m, const std::array<double, n>& r,
                            std::array<double, n>& x, double relative) {
  double largest = 0;
  for (int i = 0; i < n; ++i) largest = std::fmax(largest, m[i][i]);
  if (!(largest > 0)) return false;
  std::array<double, n> inverse_root;
#pragma GCC unroll 16  // whole (n is at most 14), so that the triangular loops' bounds are constants
  for (int j = 0; j < n; ++j) {
    double pivot = m[j][j];
    for (int k = 0; k < j; ++k) pivot -= m[j][k] * m[j][k];
    if (!(pivot > relative * largest)) return false;
    inverse_root[j] = 1 / std::sqrt(pivot);
    for (int i = j + 1; i < n; ++i) {
      double value = m[i][j];
      for (int k = 0; k < j; ++k) value -= m[i][k] * m[j][k];
      m[i][j] = value * inverse_root[j];
    }
  }
  for (int i = 0; i < n; ++i) {  // forward: L y = r
    double value = r[i];
    for (int k = 0; k < i; ++k) value -= m[i][k] * x[k];
    x[i] = value * inverse_root[i];
  }
  for (int i = n - 1; i >= 0; --i) {  // backward: L^T x = y
    double value = x[i];
    for (int k = i + 1; k < n; ++k) value -= m[k][i] * x[k];
    x[i] = value * inverse_root[i];
  }
  return true;
}

// One function of a height model's basis: x^a y^b, plus x^a2 y^b2 where a2 >= 0 (the isotropic quadric's
// x^2 + y^2).
struct BasisFunction {
  int a, b, a2 = -1, b2 = -1;
};

// The position of x^a y^b in the graded order 1; x, y; x^2, x y, y^2; x^3, ...
constexpr int graded_index(int a, int b) {
  return (a + b) * (a + b + 1) / 2 + b;
}

// The first `count` monomials of degree 1 on, in graded order: the jet's basis (9) and the quartic's (14, the
// order of quartic_terms).
template <int count>
constexpr std::array<BasisFunction, count> graded_monomials() {
  std::array<BasisFunction, count> basis{};
  int k = 0;
  for (int d = 1; k < count; ++d)
    for (int b = 0; b <= d && k < count; ++b) basis[k++] = {d - b, b};
  return basis;
}

// The weighted moments of the points, weight w = 1 / |q|^2 (near points matter most: the model is a Taylor
// expansion about p), in graded order: sum w x^a y^b for a + b <= 2 degree (the normal equations' entries)
// and sum w z x^a y^b for a + b <= degree (their right-hand side).
template <int degree>
struct Moments {
  std::array<double, graded_index(0, 2 * degree + 1)> weight{};
  std::array<double, graded_index(0, degree + 1)> height{};
};

template <int degree>
Moments<degree> moments_of(std::span<const Vec3d> local) {
  constexpr int top = 2 * degree;
  Moments<degree> sums;
  for (const Vec3d& q : local) {
    std::array<double, top + 1> wx, y;  // w x^a and y^b
    wx[0] = 1 / (q.x * q.x + q.y * q.y + q.z * q.z);
    y[0] = 1;
#pragma GCC unroll 16
    for (int k = 1; k <= top; ++k) {
      wx[k] = wx[k - 1] * q.x;
      y[k] = y[k - 1] * q.y;
    }
#pragma GCC unroll 16  // whole, with the loop below, so that every index is a constant
    for (int d = 0; d <= top; ++d)
#pragma GCC unroll 16
      for (int b = 0; b <= d; ++b) {
        const double term = wx[d - b] * y[b];
        sums.weight[graded_index(d - b, b)] += term;
        if (d <= degree) sums.height[graded_index(d - b, b)] += term * q.z;
      }
  }
  return sums;
}

// The entries of the normal equations as moments: entry (i, j) is sum w f_i f_j, the moment of the product
// of two basis functions (or the sum of up to four, for the isotropic quadric's x^2 + y^2), and the right-hand
// side i is sum w z f_i. Computed at compile time, so that assembling the equations is loads and additions.
template <int n>
struct MomentIndices {
  std::array<std::array<std::array<int, 4>, n>, n> entry{};  // moment indices, -1 where unused
  std::array<std::array<int, 2>, n> height{};
};

template <int n>
constexpr MomentIndices<n> moment_indices(const std::array<BasisFunction, n>& basis) {
  MomentIndices<n> indices;
  for (int i = 0; i < n; ++i) {
    const BasisFunction& f = basis[i];
    indices.height[i] = {graded_index(f.a, f.b), f.a2 >= 0 ? graded_index(f.a2, f.b2) : -1};
    for (int j = 0; j < n; ++j) {
      const BasisFunction& g = basis[j];
      const bool fi = f.a2 >= 0, gj = g.a2 >= 0;
      indices.entry[i][j] = {graded_index(f.a + g.a, f.b + g.b), gj ? graded_index(f.a + g.a2, f.b + g.b2) : -1,
                             fi ? graded_index(f.a2 + g.a, f.b2 + g.b) : -1,
                             fi && gj ? graded_index(f.a2 + g.a2, f.b2 + g.b2) : -1};
    }
  }
  return indices;
}

// The weighted least-squares fit of z by the n basis functions (polynomials of `degree` at most). The normal
// equations are assembled from the points' moments: each entry sum w f_i f_j is a moment (or a sum of a few),
// so a point costs one product per moment (28 for the cubic) instead of one per entry and point, summed as
// independent accumulators rather than one chain of dependent additions per entry (a third of the jet's time).
template <int n, int degree, std::array<BasisFunction, n> basis>
bool fit(std::span<const Vec3d> local, std::array<double, n>& x, double relative_pivot = 1e-6) {
  static constexpr MomentIndices<n> indices = moment_indices<n>(basis);
  const Moments<degree> sums = moments_of<degree>(local);
  std::array<std::array<double, n>, n> m;
  std::array<double, n> r;
#pragma GCC unroll 16  // whole, with the loops below, so that every index is a constant
  for (int i = 0; i < n; ++i) {
    r[i] = sums.height[indices.height[i][0]];
    if (indices.height[i][1] >= 0) r[i] += sums.height[indices.height[i][1]];
#pragma GCC unroll 16
    for (int j = 0; j <= i; ++j) {  // the lower triangle: all the solve reads
      const std::array<int, 4>& e = indices.entry[i][j];
      const auto moment = [&](int k) { return e[k] >= 0 ? sums.weight[e[k]] : 0.0; };
      m[i][j] = (moment(0) + moment(1)) + (moment(2) + moment(3));
    }
  }
  // 1e-6 by default: the normal equations square the condition number (here at most 1e6); beyond, the fit
  // is too sensitive to where the points happen to lie to be worth more than a lower-order one.
  return solve_normal_equations<n>(m, r, x, relative_pivot);
}

// A canonical order (nearest first, ties by coordinates), so that the sums and the frame do not depend on the
// order of faces or vertices in the input: the least-squares solve would amplify its rounding. Each point goes
// straight to its rank among the squared lengths, counted branch-free (which of two lengths is smaller is as
// unpredictable as the mesh, and a comparison sort's branches on it were a tenth of the jet's time); only
// where two lengths tie do the coordinates decide, by a sort.
void sort_canonically(std::span<Vec3d> points) {
  constexpr std::size_t on_stack = 64;  // rings are smaller: a larger one allocates
  const std::size_t n = points.size();
  std::array<double, on_stack> small_lengths;
  std::array<Vec3d, on_stack> small_copy;
  std::vector<double> large_lengths(n > on_stack ? n : 0);
  std::vector<Vec3d> large_copy(n > on_stack ? n : 0);
  const std::span<double> lengths = n > on_stack ? std::span(large_lengths) : std::span(small_lengths).first(n);
  const std::span<Vec3d> copy = n > on_stack ? std::span(large_copy) : std::span(small_copy).first(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3d& q = points[k];
    lengths[k] = q.x * q.x + q.y * q.y + q.z * q.z;
    copy[k] = q;
  }
  std::size_t ties = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double length = lengths[i];
    std::size_t rank = 0, equal = 0;
    for (std::size_t j = 0; j < n; ++j) {
      rank += lengths[j] < length;
      equal += lengths[j] == length;
    }
    ties += equal - 1;                     // itself
    points[rank + (equal - 1)] = copy[i];  // unique when equal == 1; overwritten below otherwise
  }
  if (ties == 0) return;
  std::copy(copy.begin(), copy.end(), points.begin());
  std::sort(points.begin(), points.end(), [](const Vec3d& a, const Vec3d& b) {
    const double la = a.x * a.x + a.y * a.y + a.z * a.z, lb = b.x * b.x + b.y * b.y + b.z * b.z;
    return std::tie(la, a.z, a.x, a.y) < std::tie(lb, b.z, b.x, b.y);
  });
}

// The neighbours relative to p, times `scale`, in a canonical order and in the frame (t1, t2, n0) of the
// estimate: false where the fit is ill-posed (fewer than 3 points, no extent, no tangent) or p is a sharp
// feature.
bool to_local_frame(Vec3d p, Vec3d n0, std::span<Vec3d> local, Vec3d& t1, Vec3d& t2, double& scale) {
  if (local.size() < 3) return false;
  double extent = 0;
  for (const Vec3d& q : local) {
    const double e = max_abs_component(q - p);
    extent = e > extent ? e : extent;  // std::fmax's answer (a NaN never wins), without its library call
  }
  if (!(extent > 0) || !std::isfinite(extent)) return false;
  // Exact power-of-two scale to extent in [0.5, 1): conditions the columns x^2 against x alike at every size.
  scale = std::ldexp(1.0, -std::ilogb(extent) - 1);
  for (Vec3d& q : local) q = scale * (q - p);
  sort_canonically(local);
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

// The quadric's bases: the full one, and the isotropic z = a (x^2 + y^2) + d x + e y.
constexpr std::array<BasisFunction, 5> full_quadric{{{2, 0}, {1, 1}, {0, 2}, {1, 0}, {0, 1}}};
constexpr std::array<BasisFunction, 3> isotropic_quadric{{{2, 0, 0, 2}, {1, 0}, {0, 1}}};

// The quadric's slopes (dx, dy) at p from points in the local frame: the full quadric from five points, else
// the isotropic one; false when neither is determined.
bool quadric_slopes(std::span<const Vec3d> local, double& dx, double& dy) {
  std::array<double, 5> full;
  if (local.size() >= 5 && fit<5, 2, full_quadric>(local, full)) {
    dx = full[3];
    dy = full[4];
    return true;
  }
  std::array<double, 3> isotropic;
  if (fit<3, 2, isotropic_quadric>(local, isotropic)) {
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
  if (neighbours.size() >= 12 && fit<9, 3, graded_monomials<9>()>(neighbours, cubic)) {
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
      !fit<14, 4, graded_monomials<14>()>(neighbours, model.coefficients, quartic_relative_pivot))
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
