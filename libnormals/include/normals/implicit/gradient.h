// Normals of an implicit surface: the normalized gradient of f, by a method chosen by name.
//
//   analytic     the shape's closed-form gradient (implicit_shape.h), the counterpart of `exact`
//   dual         forward-mode automatic differentiation: value and gradient in one evaluation, exact to rounding
//   forward      (f(p + h e_i) - f(p)) / h: 4 evaluations, first order
//   central      (f(p + h e_i) - f(p - h e_i)) / 2h: 6 evaluations, second order
//   central4     the fourth-order five-point stencil per axis: 12 evaluations
//   tetrahedral  sum_k f(p + h v_k) v_k / 4h over the tetrahedron's vertices v_k: 4 evaluations, but first order
//                (its h^2 term cancels only for a diagonal Hessian)
//
// Step rule (when GradientOptions::step is not given): h = L * (eps * max(1, |p|_inf / L))^(1/(k+1)), with L
// the shape's feature size, eps the scalar type's epsilon and k the method's order (1, 2, 4): the step that
// balances truncation ((h / L)^k) against round-off (eps |f| / h), where the round-off of f grows with the
// point's magnitude (a surface far from the origin) and the truncation is set by the feature size.
//
// Stability policy (never NaN): where |grad f| is zero, below sqrt(eps) (the shapes here have |grad f| of
// order 1 near their surface), or not finite
// (a cone's apex, a point equidistant from two features) the normal is zero and the status `singular`. Near a
// CSG crease (the two sides of a min or max within 4h of each other, or within sqrt(eps) L for the exact
// methods) the result is one side's normal (dual, analytic) or a blend (finite differences), flagged `crease`;
// a distance's |grad f| departing from 1 by more than 1e-3 flags it too.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "normals/implicit/implicit_shape.h"

namespace normals::implicit {

enum class GradientMethod { analytic, dual, forward, central, central4, tetrahedral };
std::string_view to_string(GradientMethod method);
std::optional<GradientMethod> parse_gradient_method(std::string_view name);
std::span<const GradientMethod> all_gradient_methods();
int evaluations_per_normal(GradientMethod method);  // f evaluations (analytic: 1 closed-form pass)

struct GradientOptions {
  GradientMethod method = GradientMethod::dual;  // exact to rounding, one pass
  std::optional<double> step;                    // finite differences only; default: the rule above
};

enum class GradientStatus : std::uint8_t { ok, crease, singular };

template <class T>
struct ImplicitNormal {
  Vec3<T> normal;  // unit, or zero when singular
  Vec3<T> gradient;
  GradientStatus status = GradientStatus::ok;
};

// The step the rule gives for this method, shape, point and precision (T = float or double).
template <class T>
double automatic_step(GradientMethod method, const ImplicitShape& shape, Vec3<T> p);

// T = float or double: the precision every evaluation runs in.
template <class T>
ImplicitNormal<T> implicit_normal(const ImplicitShape& shape, Vec3<T> p, const GradientOptions& options = {});

}  // namespace normals::implicit
