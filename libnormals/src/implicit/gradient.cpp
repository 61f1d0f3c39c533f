#include "normals/implicit/gradient.h"

#include <array>
#include <cmath>
#include <limits>

namespace normals::implicit {
namespace {

constexpr std::array methods{GradientMethod::analytic, GradientMethod::dual,     GradientMethod::forward,
                             GradientMethod::central,  GradientMethod::central4, GradientMethod::tetrahedral};

int order(GradientMethod method) {
  switch (method) {
    case GradientMethod::forward:
    case GradientMethod::tetrahedral: return 1;
    case GradientMethod::central: return 2;
    case GradientMethod::central4: return 4;
    default: return 0;
  }
}

template <class T>
Vec3<T> finite_difference(const ImplicitShape& shape, Vec3<T> p, GradientMethod method, T h) {
  const auto f = [&](Vec3<T> q) { return shape.evaluate(q); };
  Vec3<T> g{};
  switch (method) {
    case GradientMethod::forward: {
      const T f0 = f(p);
      for (int i = 0; i < 3; ++i) {
        Vec3<T> q = p;
        q[i] += h;
        g[i] = (f(q) - f0) / h;
      }
      return g;
    }
    case GradientMethod::central:
      for (int i = 0; i < 3; ++i) {
        Vec3<T> a = p, b = p;
        a[i] += h;
        b[i] -= h;
        g[i] = (f(a) - f(b)) / (2 * h);
      }
      return g;
    case GradientMethod::central4:
      for (int i = 0; i < 3; ++i) {
        Vec3<T> a = p, b = p, c = p, d = p;
        a[i] += 2 * h;
        b[i] += h;
        c[i] -= h;
        d[i] -= 2 * h;
        g[i] = (-f(a) + 8 * f(b) - 8 * f(c) + f(d)) / (12 * h);
      }
      return g;
    case GradientMethod::tetrahedral: {
      // Vertices of a regular tetrahedron: (1,-1,-1), (-1,-1,1), (-1,1,-1), (1,1,1); sum v v^T = 4 I.
      constexpr T v[4][3] = {{1, -1, -1}, {-1, -1, 1}, {-1, 1, -1}, {1, 1, 1}};
      for (const auto& k : v) {
        const T value = f({p.x + k[0] * h, p.y + k[1] * h, p.z + k[2] * h});
        g += Vec3<T>{k[0] * value, k[1] * value, k[2] * value};
      }
      return T(1) / (4 * h) * g;
    }
    default: return g;
  }
}

}  // namespace

std::string_view to_string(GradientMethod method) {
  switch (method) {
    case GradientMethod::analytic: return "analytic";
    case GradientMethod::dual: return "dual";
    case GradientMethod::forward: return "forward";
    case GradientMethod::central: return "central";
    case GradientMethod::central4: return "central4";
    case GradientMethod::tetrahedral: return "tetrahedral";
  }
  return "unknown";
}

std::optional<GradientMethod> parse_gradient_method(std::string_view name) {
  for (const GradientMethod m : methods)
    if (to_string(m) == name) return m;
  return std::nullopt;
}

std::span<const GradientMethod> all_gradient_methods() {
  return methods;
}

int evaluations_per_normal(GradientMethod method) {
  switch (method) {
    case GradientMethod::forward:
    case GradientMethod::tetrahedral: return 4;
    case GradientMethod::central: return 6;
    case GradientMethod::central4: return 12;
    default: return 1;
  }
}

template <class T>
double automatic_step(GradientMethod method, const ImplicitShape& shape, Vec3<T> p) {
  const int k = order(method);
  if (k == 0) return 0;
  const double eps = std::numeric_limits<T>::epsilon();
  const double feature = shape.feature_size();
  const double magnitude = max_abs_component(Vec3d{p.x, p.y, p.z});
  // Truncation ~ (h / L)^k, round-off ~ eps |f| / h with |f| ~ max(|p|, L): balanced at this h.
  return feature * std::pow(eps * std::max(1.0, magnitude / feature), 1.0 / (k + 1));
}

template <class T>
ImplicitNormal<T> implicit_normal(const ImplicitShape& shape, Vec3<T> p, const GradientOptions& options) {
  ImplicitNormal<T> result;
  const Vec3d pd{p.x, p.y, p.z};
  double h = 0;
  if (options.method == GradientMethod::analytic) {
    const Vec3d g = shape.analytic(pd).gradient;
    result.gradient = {static_cast<T>(g.x), static_cast<T>(g.y), static_cast<T>(g.z)};
  } else if (options.method == GradientMethod::dual) {
    const Vec3<Dual<T>> q{Dual<T>(p.x, {1, 0, 0}), Dual<T>(p.y, {0, 1, 0}), Dual<T>(p.z, {0, 0, 1})};
    result.gradient = shape.evaluate(q).d;
  } else {
    h = options.step.value_or(automatic_step(options.method, shape, p));
    result.gradient = finite_difference(shape, p, options.method, static_cast<T>(h));
  }
  const double eps = std::numeric_limits<T>::epsilon();
  const Vec3d g{result.gradient.x, result.gradient.y, result.gradient.z};
  const double magnitude = length(g);
  // No direction: the documented zero normal, flagged.
  if (!is_finite(g) || !(magnitude > std::sqrt(eps))) {
    result.normal = {};
    result.status = GradientStatus::singular;
    return result;
  }
  const Vec3d n = (1 / magnitude) * g;
  result.normal = {static_cast<T>(n.x), static_cast<T>(n.y), static_cast<T>(n.z)};
  const double crease_band = h > 0 ? 4 * h : std::sqrt(eps) * shape.feature_size();
  if (shape.crease_margin(pd) <= crease_band || (shape.is_distance() && std::fabs(magnitude - 1) > 1e-3))
    result.status = GradientStatus::crease;
  return result;
}

template double automatic_step(GradientMethod, const ImplicitShape&, Vec3<float>);
template double automatic_step(GradientMethod, const ImplicitShape&, Vec3<double>);
template ImplicitNormal<float> implicit_normal(const ImplicitShape&, Vec3<float>, const GradientOptions&);
template ImplicitNormal<double> implicit_normal(const ImplicitShape&, Vec3<double>, const GradientOptions&);

}  // namespace normals::implicit
