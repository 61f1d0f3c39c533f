#include "quadric_fit.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <vector>

#include "geometry.h"

namespace normals::detail {
namespace {

// Solves the symmetric positive definite system m x = r (n unknowns) for its last `solved` unknowns (the fits
// need only their slopes, which their bases put last; the quartic model needs all) by an L D L^T factorization
// of m's lower triangle (the upper triangle is never read); false when a pivot falls below `relative` of the
// largest diagonal entry (the points do not determine the model). r is the factorization's row n, so that the
// forward substitution runs beside it. Each pivot's chain from the one before is a reciprocal, a product and a
// difference: a Cholesky factor's square root and scaled entries on that chain were a fifth of the jet's time.
// V: double, or a vector of them solving one system a lane by the same operations (so each lane's bits are
// those of the system solved alone); its answer is then a mask, a lane's failures leaving its x unspecified.
// Always inlined, as assemble is: with the vector form beside them, GCC left the quartic's solve a call, and
// its fit took 1.5x as long (41k icosphere: 38.6 -> 58.9 ms).
template <class V, int n, int solved>
[[gnu::always_inline]] inline auto solve_normal_equations(const std::array<std::array<V, n>, n>& m,
                                                          const std::array<V, n>& r, std::array<V, n>& x,
                                                          double relative) {
  constexpr bool scalar = std::is_same_v<V, double>;
  V largest{};
  for (int i = 0; i < n; ++i) largest = m[i][i] > largest ? m[i][i] : largest;  // std::fmax, inline
  auto ok = largest > 0;
  if constexpr (scalar)
    if (!ok) return false;
  std::array<std::array<V, n>, n + 1> product;  // L[i][j] d[j]; row n: z, where L z = r
  std::array<std::array<V, n>, n + 1> factor;   // L[i][j]; row n: D^-1 z
  std::array<V, n> inverse;                     // 1 / d[j]
#pragma GCC unroll 16  // whole (n is at most 14), so that the triangular loops' bounds are constants
  for (int j = 0; j < n; ++j) {
    V pivot = m[j][j];
    for (int k = 0; k < j; ++k) pivot -= (product[j][k] * product[j][k]) * inverse[k];
    if constexpr (scalar) {
      if (!(pivot > relative * largest)) return false;
    } else {
      ok &= pivot > relative * largest;
    }
    inverse[j] = 1 / pivot;
    for (int i = j + 1; i <= n; ++i) {
      V value = i < n ? m[i][j] : r[j];
      for (int k = 0; k < j; ++k) value -= product[i][k] * factor[j][k];
      product[i][j] = value;
      factor[i][j] = value * inverse[j];
    }
  }
  for (int i = n - 1; i >= n - solved; --i) {  // backward: L^T x = D^-1 z
    V value = factor[n][i];
    for (int k = i + 1; k < n; ++k) value -= factor[k][i] * x[k];
    x[i] = value;
  }
  return ok;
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

// The first `count` monomials of degree 1 on, in graded order: the quartic's basis (14, the order of
// quartic_terms).
template <int count>
constexpr std::array<BasisFunction, count> graded_monomials() {
  std::array<BasisFunction, count> basis{};
  int k = 0;
  for (int d = 1; k < count; ++d)
    for (int b = 0; b <= d && k < count; ++b) basis[k++] = {d - b, b};
  return basis;
}

// The jet's basis: the monomials of degree 2 and 3, then the slopes x and y, last so that the solve stops
// at them.
constexpr std::array<BasisFunction, 9> cubic_basis() {
  const std::array<BasisFunction, 9> graded = graded_monomials<9>();
  std::array<BasisFunction, 9> basis{};
  for (int k = 0; k < 9; ++k) basis[k] = graded[(k + 2) % 9];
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

// Four points at a time, one per lane of a vector type (plain IEEE arithmetic per lane whatever the machine's
// vector width, so the sums are the same bits everywhere): the moments were a seventh of the jet's time on one
// lane, and the compiler does not vectorize them by itself.
using Lanes = double __attribute__((vector_size(4 * sizeof(double))));
constexpr std::size_t lane_count = 4;

Lanes load_lanes(const double* values) {
  Lanes lanes;
  std::memcpy(&lanes, values, sizeof(lanes));
  return lanes;
}

// The neighbours in the local frame (tangent coordinates x, y and height z) in canonical order, one array per
// coordinate, so that the moments load whole lanes; padded to whole lanes by points (1, 0, 0) of weight 0.
// Storage on the stack for rings of up to 64 points; a larger one allocates. Not copyable: the arrays point
// into it.
class LocalPoints {
 public:
  explicit LocalPoints(std::size_t count) : count_(count), padded_((count + lane_count - 1) / lane_count * lane_count) {
    double* base = small_.data();
    if (arrays * padded_ > small_.size()) {
      large_.resize(arrays * padded_);
      base = large_.data();
    }
    for (int a = 0; a < arrays; ++a) array_[a] = base + a * padded_;
    for (std::size_t k = 0; k < padded_; ++k) {
      const bool inside = k < count;
      if (!inside) x()[k] = 1, y()[k] = 0, z()[k] = 0;
      present()[k] = inside ? 1.0 : 0.0;
    }
  }
  LocalPoints(const LocalPoints&) = delete;
  LocalPoints& operator=(const LocalPoints&) = delete;

  std::size_t size() const { return count_; }
  std::size_t padded_size() const { return padded_; }
  double* x() const { return array_[0]; }
  double* y() const { return array_[1]; }
  double* z() const { return array_[2]; }
  double* present() const { return array_[3]; }  // 1 for a point, 0 for padding

 private:
  static constexpr int arrays = 4;
  std::size_t count_, padded_;
  std::array<double, arrays * 64> small_;  // left uninitialized: every entry used is written
  std::vector<double> large_;
  std::array<double*, arrays> array_;
};

// The moments whose y power b lies in [b_first, b_last], into `sums`; the others are left as they are. Only the
// moments the fits read (every basis function has degree 1 or more): weights of degree 2 on, heights of degree
// 1 on.
template <int degree, int b_first, int b_last>
void add_moments(const LocalPoints& local, Moments<degree>& sums) {
  constexpr int top = 2 * degree;
  std::array<Lanes, graded_index(0, top + 1)> weight{};  // lane l sums the points l, l + 4, l + 8, ...
  std::array<Lanes, graded_index(0, degree + 1)> height{};
  for (std::size_t first = 0; first < local.padded_size(); first += lane_count) {
    const Lanes x = load_lanes(local.x() + first), y = load_lanes(local.y() + first);
    const Lanes z = load_lanes(local.z() + first);
    std::array<Lanes, top + 1> wx, yb;  // w x^a and y^b
    wx[0] = load_lanes(local.present() + first) / (x * x + y * y + z * z);
    yb[0] = Lanes{} + 1;
#pragma GCC unroll 16
    for (int k = 1; k <= top; ++k) {
      wx[k] = wx[k - 1] * x;
      yb[k] = yb[k - 1] * y;
    }
#pragma GCC unroll 16  // whole, with the loop below, so that every index is a constant
    for (int d = 1; d <= top; ++d)
#pragma GCC unroll 16
      for (int b = b_first; b <= (d < b_last ? d : b_last); ++b) {
        const Lanes term = wx[d - b] * yb[b];
        if (d >= 2) weight[graded_index(d - b, b)] += term;
        if (d <= degree) height[graded_index(d - b, b)] += term * z;
      }
  }
  const auto total = [](Lanes v) { return (v[0] + v[1]) + (v[2] + v[3]); };
#pragma GCC unroll 16
  for (int d = 1; d <= top; ++d)
#pragma GCC unroll 16
    for (int b = b_first; b <= (d < b_last ? d : b_last); ++b) {
      if (d >= 2) sums.weight[graded_index(d - b, b)] = total(weight[graded_index(d - b, b)]);
      if (d <= degree) sums.height[graded_index(d - b, b)] = total(height[graded_index(d - b, b)]);
    }
}

// In passes over the points by ranges of the y power, each with at most 18 sums: the cubic's 34 (the quartic's
// 56) in one pass did not fit the 32 vector registers, and the spilled sums made the pass 1.15x slower than two
// (41k-vertex jet, micro-benchmark).
template <int degree>
Moments<degree> moments_of(const LocalPoints& local) {
  Moments<degree> sums;
  if constexpr (degree == 3) {
    add_moments<degree, 0, 1>(local, sums);
    add_moments<degree, 2, 6>(local, sums);
  } else if constexpr (degree == 4) {
    add_moments<degree, 0, 0>(local, sums);
    add_moments<degree, 1, 1>(local, sums);
    add_moments<degree, 2, 3>(local, sums);
    add_moments<degree, 4, 8>(local, sums);
  } else {
    add_moments<degree, 0, 2 * degree>(local, sums);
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

// The normal equations of the weighted least-squares fit of z by the n basis functions (polynomials of
// `degree` at most), assembled from the points' moments: each entry sum w f_i f_j is a moment (or a sum of a
// few), so a point costs one product per moment (28 for the cubic) instead of one per entry and point, summed
// as independent accumulators rather than one chain of dependent additions per entry (a third of the jet's
// time). m: its lower triangle, all the solve reads.
template <int n, int degree, std::array<BasisFunction, n> basis>
[[gnu::always_inline]] inline void assemble(const LocalPoints& local, std::array<std::array<double, n>, n>& m,
                                            std::array<double, n>& r) {
  static constexpr MomentIndices<n> indices = moment_indices<n>(basis);
  const Moments<degree> sums = moments_of<degree>(local);
#pragma GCC unroll 16  // whole, with the loops below, so that every index is a constant
  for (int i = 0; i < n; ++i) {
    r[i] = sums.height[indices.height[i][0]];
    if (indices.height[i][1] >= 0) r[i] += sums.height[indices.height[i][1]];
#pragma GCC unroll 16
    for (int j = 0; j <= i; ++j) {
      const std::array<int, 4>& e = indices.entry[i][j];
      const auto moment = [&](int k) { return e[k] >= 0 ? sums.weight[e[k]] : 0.0; };
      m[i][j] = (moment(0) + moment(1)) + (moment(2) + moment(3));
    }
  }
}

// The fits' pivot threshold (the quartic model's apart): the normal equations square the condition number
// (here at most 1e6); beyond, the fit is too sensitive to where the points happen to lie to be worth more than
// a lower-order one.
constexpr double fit_relative_pivot = 1e-6;

// The fit itself: its last `solved` coefficients (the others of x are left as they were).
template <int n, int degree, std::array<BasisFunction, n> basis, int solved = 2>
bool fit(const LocalPoints& local, std::array<double, n>& x, double relative_pivot = fit_relative_pivot) {
  std::array<std::array<double, n>, n> m;
  std::array<double, n> r;
  assemble<n, degree, basis>(local, m, r);
  return solve_normal_equations<double, n, solved>(m, r, x, relative_pivot);
}

// A canonical order of the scaled points d (nearest first, ties by coordinates), so that the sums and the
// frame do not depend on the order of faces or vertices in the input: the least-squares solve would amplify
// its rounding. Each point goes straight to its rank among the squared lengths, counted branch-free (which of
// two lengths is smaller is as unpredictable as the mesh, and a comparison sort's branches on it were a tenth
// of the jet's time), eight points at a time against each length in turn, so that the counts stay in vector
// registers (a count per point, summed over a loop of all the others, took 1.35x as long: 75 against 55 ns for
// 19 points); only where two lengths tie do the coordinates decide, by a sort. `lengths` holds each point's
// squared length; `order` receives the indices of the points in canonical order.
void canonical_order(std::span<const Vec3d> d, std::span<const double> lengths, std::span<std::uint32_t> order) {
  const auto by_length_then_coordinates = [&](std::uint32_t a, std::uint32_t b) {
    return std::tie(lengths[a], d[a].z, d[a].x, d[a].y) < std::tie(lengths[b], d[b].z, d[b].x, d[b].y);
  };
  // Counting ranks is quadratic: beyond a few hundred points (a ring through a vertex of a huge fan) the
  // same order by a sort.
  constexpr std::size_t counted_at_most = 256;
  if (d.size() > counted_at_most) {
    for (std::size_t k = 0; k < d.size(); ++k) order[k] = static_cast<std::uint32_t>(k);
    std::sort(order.begin(), order.end(), by_length_then_coordinates);
    return;
  }
  using Wide = double __attribute__((vector_size(8 * sizeof(double))));
  using WideCount = std::int64_t __attribute__((vector_size(8 * sizeof(std::int64_t))));
  constexpr std::size_t width = 8, on_stack = 64;
  const std::size_t n = d.size(), padded = (n + width - 1) / width * width;
  double small[on_stack];
  std::vector<double> large(padded > on_stack ? padded : 0);
  double* padded_lengths = padded > on_stack ? large.data() : small;
  for (std::size_t i = 0; i < padded; ++i) padded_lengths[i] = i < n ? lengths[i] : 0.0;
  // Each point goes to the count of lengths below its own: points of equal length get the same rank, so
  // the ranks are distinct (each of 0 .. n-1 taken once) exactly when there is no tie (counting the equal
  // lengths as well made the whole jet 1.04x slower: 22.8 -> 23.8 ms on the 41k icosphere).
  std::uint64_t taken_small = 0;
  std::vector<std::uint8_t> taken_large(n > 64 ? n : 0);
  std::size_t distinct = 0;
  for (std::size_t first = 0; first < n; first += width) {
    Wide mine;
    std::memcpy(&mine, padded_lengths + first, sizeof mine);
    WideCount below{};
    for (std::size_t j = 0; j < n; ++j) below -= Wide{} + lengths[j] < mine;  // -1 in each lane where it holds
    for (std::size_t lane = 0; lane < width && first + lane < n; ++lane) {
      const auto rank = static_cast<std::size_t>(below[lane]);
      order[rank] = static_cast<std::uint32_t>(first + lane);
      if (n <= 64) {
        taken_small |= std::uint64_t{1} << rank;
      } else {
        distinct += taken_large[rank] == 0;
        taken_large[rank] = 1;
      }
    }
  }
  if (n <= 64) distinct = static_cast<std::size_t>(std::popcount(taken_small));
  if (distinct == n) return;
  for (std::size_t k = 0; k < n; ++k) order[k] = static_cast<std::uint32_t>(k);
  std::sort(order.begin(), order.end(), by_length_then_coordinates);
}

// The neighbours relative to p, times `scale`, in a canonical order and in the frame (t1, t2, n0) of the
// estimate, into `local` (as many points as neighbours): false where the fit is ill-posed (fewer than 3
// points, no extent, no tangent) or p is a sharp feature. `neighbours` is scratch: overwritten.
bool to_local_frame(Vec3d p, Vec3d n0, std::span<Vec3d> neighbours, LocalPoints& local, Vec3d& t1, Vec3d& t2,
                    double& scale) {
  const std::size_t n = neighbours.size();
  if (n < 3) return false;
  double extent = 0;
  for (const Vec3d& q : neighbours) {
    const double e = max_abs_component(q - p);
    extent = e > extent ? e : extent;  // std::fmax's answer (a NaN never wins), without its library call
  }
  if (!(extent > 0) || !std::isfinite(extent)) return false;
  // Exact power-of-two scale to extent in [0.5, 1): conditions the columns x^2 against x alike at every size.
  // Clamped below 2^-1000 (subnormal differences), where the unclamped factor overflowed to infinity and
  // the points became NaN.
  scale = unit_scale(extent);
  constexpr std::size_t on_stack = 64;  // rings are smaller: a larger one allocates
  double small_lengths[on_stack];
  std::uint32_t small_order[on_stack];
  std::vector<double> large_lengths(n > on_stack ? n : 0);
  std::vector<std::uint32_t> large_order(n > on_stack ? n : 0);
  const std::span<double> lengths = n > on_stack ? std::span(large_lengths) : std::span(small_lengths).first(n);
  const std::span<std::uint32_t> order = n > on_stack ? std::span(large_order) : std::span(small_order).first(n);
  bool all_finite = true;
  for (std::size_t k = 0; k < n; ++k) {
    // Component by component: a Vec3d assembled on the stack was read back as one vector, a stalled load
    // per point.
    Vec3d& q = neighbours[k];
    const double x = scale * (q.x - p.x), y = scale * (q.y - p.y), z = scale * (q.z - p.z);
    q.x = x;
    q.y = y;
    q.z = z;
    lengths[k] = x * x + y * y + z * z;
    all_finite &= lengths[k] <= 3;  // every coordinate below 1 after scaling: false only for a NaN
  }
  // A neighbour with a NaN coordinate (the library's callers may pass one; the extent above passes over it)
  // has a NaN length, which the canonical order's rank counting cannot place: it wrote outside its array.
  if (!all_finite) return false;
  canonical_order(neighbours, lengths, order);
  // Tangent t1 towards the nearest neighbour, so that the frame turns with the mesh.
  const Vec3d nearest = neighbours[order[0]];
  t1 = normalized_or_zero(nearest - dot(nearest, n0) * n0);
  if (t1 == Vec3d{}) return false;
  t2 = cross(n0, t1);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3d d = neighbours[order[k]];
    const double height = dot(d, n0);
    // lengths holds dot(d, d), the same bits.
    if (4 * height * height > lengths[order[k]]) return false;  // sin 30 degrees: a sharp feature
    local.x()[k] = dot(d, t1);
    local.y()[k] = dot(d, t2);
    local.z()[k] = height;
  }
  return true;
}

// The quadric's bases: the full one, and the isotropic z = a (x^2 + y^2) + d x + e y.
constexpr std::array<BasisFunction, 5> full_quadric{{{2, 0}, {1, 1}, {0, 2}, {1, 0}, {0, 1}}};
constexpr std::array<BasisFunction, 3> isotropic_quadric{{{2, 0, 0, 2}, {1, 0}, {0, 1}}};

// The quadric's slopes (dx, dy) at p from points in the local frame: the full quadric from five points, else
// the isotropic one; false when neither is determined.
bool quadric_slopes(const LocalPoints& local, double& dx, double& dy) {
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
  LocalPoints local(neighbours.size());
  if (!to_local_frame(p, n0, neighbours, local, t1, t2, scale) || !quadric_slopes(local, dx, dy)) return std::nullopt;
  return tilted(n0, t1, t2, dx, dy);
}

namespace {

// The jet's frame and, from 12 points on, its cubic's equations, into `system` (true); false where the answer
// is already known, in `immediate`: the quadric over fewer points, or nullopt (ill-posed, a sharp feature).
// `local` receives the points in the frame.
bool prepare_jet(Vec3d p, Vec3d n0, std::span<Vec3d> neighbours, LocalPoints& local, JetSystem& system,
                 std::optional<Vec3d>& immediate) {
  double scale;
  system.n0 = n0;
  immediate = std::nullopt;
  if (!to_local_frame(p, n0, neighbours, local, system.t1, system.t2, scale)) return false;
  if (local.size() < 12) {
    double dx = 0, dy = 0;
    if (quadric_slopes(local, dx, dy)) immediate = tilted(n0, system.t1, system.t2, dx, dy);
    return false;
  }
  assemble<9, 3, cubic_basis()>(local, system.m, system.r);
  return true;
}

}  // namespace

bool prepare_jet_system(Vec3d p, Vec3d n0, std::span<Vec3d> neighbours, JetSystem& system,
                        std::optional<Vec3d>& immediate) {
  LocalPoints local(neighbours.size());
  return prepare_jet(p, n0, neighbours, local, system, immediate);
}

void solve_jet_systems(std::span<JetSystem* const> systems) {
  using Wide = double __attribute__((vector_size(jet_batch * sizeof(double))));
  if (systems.size() > jet_batch) throw std::logic_error("solve_jet_systems: more systems than lanes");
  // Lanes without a system solve the identity, which passes every pivot test.
  std::array<std::array<Wide, 9>, 9> m{};
  std::array<Wide, 9> r{}, x{};
  for (int i = 0; i < 9; ++i) m[i][i] += 1;
  for (std::size_t lane = 0; lane < systems.size(); ++lane) {
    const JetSystem& s = *systems[lane];
    for (int i = 0; i < 9; ++i) {
      for (int j = 0; j <= i; ++j) m[i][j][lane] = s.m[i][j];
      r[i][lane] = s.r[i];
    }
  }
  const auto ok = solve_normal_equations<Wide, 9, 2>(m, r, x, fit_relative_pivot);
  for (std::size_t lane = 0; lane < systems.size(); ++lane) {
    JetSystem& s = *systems[lane];
    s.solved = ok[lane] != 0;
    s.dx = x[7][lane];
    s.dy = x[8][lane];
  }
}

std::optional<Vec3d> jet_system_normal(const JetSystem& system) {
  return tilted(system.n0, system.t1, system.t2, system.dx, system.dy);
}

// One system solved alone in double (a vector of them, for one, took 1.2x as long): the operations of each of
// solve_jet_systems' lanes, so the same bits.
std::optional<Vec3d> jet_fit_normal(Vec3d p, Vec3d n0, std::span<Vec3d> neighbours) {
  JetSystem system;
  std::optional<Vec3d> immediate;
  LocalPoints local(neighbours.size());
  if (!prepare_jet(p, n0, neighbours, local, system, immediate)) return immediate;
  std::array<double, 9> cubic;
  double dx = 0, dy = 0;
  if (solve_normal_equations<double, 9, 2>(system.m, system.r, cubic, fit_relative_pivot)) {
    dx = cubic[7];
    dy = cubic[8];
  } else if (!quadric_slopes(local, dx, dy)) {
    return std::nullopt;
  }
  return tilted(n0, system.t1, system.t2, dx, dy);
}

// The quartic's monomials span x to x^4 over points at 0.1-1 (scaled): its normal equations' pivots fall to
// ~1e-8 of the largest on well-spread rings (measured: 1e-6 refused a sixth of a uv ellipsoid's vertices), so
// the threshold only refuses the undetermined.
constexpr double quartic_relative_pivot = 1e-12;

std::optional<QuarticModel> fit_quartic_model(Vec3d p, Vec3d n0, std::span<Vec3d> neighbours) {
  QuarticModel model;
  model.p = p;
  model.n0 = n0;
  if (neighbours.size() < 16) return std::nullopt;
  LocalPoints local(neighbours.size());
  if (!to_local_frame(p, n0, neighbours, local, model.t1, model.t2, model.scale) ||
      !fit<14, 4, graded_monomials<14>(), 14>(local, model.coefficients, quartic_relative_pivot))
    return std::nullopt;
  return model;
}

Vec3d QuarticModel::normal() const {
  return normalized_or_zero(n0 - coefficients[0] * t1 - coefficients[1] * t2);
}

// Eight points at a time, one per vector lane, each by the same operations in the same order as alone (each
// lane's arithmetic is its own), so a point's bits do not depend on the points beside it: the 14-term sum is a
// chain of dependent additions that one point at a time left waiting (a quarter of an estimate).
void QuarticModel::lift(std::span<Vec3d> points) const {
  using Wide = double __attribute__((vector_size(8 * sizeof(double))));
  constexpr std::size_t width = 8;
  const double inverse = 1 / scale;  // exact: scale is a power of two
  for (std::size_t first = 0; first < points.size(); first += width) {
    const std::size_t count = std::min(width, points.size() - first);
    Wide qx{}, qy{}, qz{};
    for (std::size_t lane = 0; lane < count; ++lane) {
      qx[lane] = points[first + lane].x;
      qy[lane] = points[first + lane].y;
      qz[lane] = points[first + lane].z;
    }
    const Wide dx = scale * (qx - p.x), dy = scale * (qy - p.y), dz = scale * (qz - p.z);
    const Wide x = dx * t1.x + dy * t1.y + dz * t1.z, y = dx * t2.x + dy * t2.y + dz * t2.z;  // dot's order
    const std::array<Wide, 14> terms = quartic_terms(x, y);
    Wide z{};
    for (int i = 0; i < 14; ++i) z += coefficients[i] * terms[i];
    const Wide mx = p.x + inverse * (x * t1.x + y * t2.x + z * n0.x);
    const Wide my = p.y + inverse * (x * t1.y + y * t2.y + z * n0.y);
    const Wide mz = p.z + inverse * (x * t1.z + y * t2.z + z * n0.z);
    for (std::size_t lane = 0; lane < count; ++lane) points[first + lane] = {mx[lane], my[lane], mz[lane]};
  }
}

}  // namespace normals::detail
