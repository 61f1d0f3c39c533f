// Implicit surfaces: every gradient method against the exact normals of the sphere and torus, the step rule
// under translation and scale, the singular and crease flags, CSG normals derived by hand.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "normals/implicit/gradient.h"
#include "normals/surfaces/tessellate.h"
#include "test_support.h"

namespace normals::implicit {
namespace {

using testing::angle_between;

GradientOptions by(GradientMethod method) {
  GradientOptions options;
  options.method = method;
  return options;
}

// Worst angle (radians) of a method over the vertices of an irregular tessellation of the parametric surface
// of the same name, the shape placed by scale and offset.
template <class T>
double worst_error(const std::string& name, GradientMethod method, double scale = 1, double offset = 0) {
  const auto t = surfaces::tessellate(*surfaces::make_surface(name),
                                      {.kind = surfaces::Tessellation::irregular, .resolution = 40});
  const ImplicitShape base = make_implicit_shape(name);
  const ImplicitShape shape(ImplicitNode{
      NodeKind::transform, {offset, offset, offset, 1, 0, 0, 0, 1, 0, 0, 0, 1, scale, scale, scale}, {base.root()}});
  double worst = 0;
  for (std::size_t v = 0; v < t.mesh.vertex_count(); ++v) {
    const Vec3d p = scale * t.mesh.positions[v] + Vec3d{offset, offset, offset};
    const auto n =
        implicit_normal(shape, Vec3<T>{static_cast<T>(p.x), static_cast<T>(p.y), static_cast<T>(p.z)}, by(method));
    EXPECT_EQ(n.status, GradientStatus::ok);
    worst = std::max(worst, angle_between({n.normal.x, n.normal.y, n.normal.z}, t.vertex_normals[v]));
  }
  return worst;
}

struct Bound {
  GradientMethod method;
  double in_double, in_float;
};

// Measured on this machine (sphere / torus, worst over ~700 points), the bounds about 3x above.
//   analytic 8.3e-17 / 6.9e-16 double, 4.9e-8 / 1.5e-7 float;  dual 8.3e-17 / 7.7e-16, 5.3e-8 / 3.0e-7
//   forward 2.7e-8 / 3.5e-8, 5.6e-4 / 8.0e-4;  central 2.9e-11 / 5.9e-11, 1.7e-5 / 3.7e-5
//   central4 3.9e-13 / 1.6e-11, 3.4e-6 / 1.5e-4;  tetrahedral 1.1e-8 / 2.8e-8, 2.5e-4 / 6.1e-4
const Bound bounds[] = {{GradientMethod::analytic, 2e-15, 5e-7}, {GradientMethod::dual, 2e-15, 1e-6},
                        {GradientMethod::forward, 1e-7, 3e-3},   {GradientMethod::central, 2e-10, 2e-4},
                        {GradientMethod::central4, 5e-11, 5e-4}, {GradientMethod::tetrahedral, 1e-7, 2e-3}};

TEST(Implicit, EveryMethodReachesItsBoundOnTheSphereAndTorusInFloatAndDouble) {
  for (const std::string name : {"sphere", "torus"})
    for (const Bound& b : bounds) {
      EXPECT_LT(worst_error<double>(name, b.method), b.in_double) << name << " " << to_string(b.method);
      EXPECT_LT(worst_error<float>(name, b.method), b.in_float) << name << " " << to_string(b.method);
    }
}

TEST(Implicit, TheStepRuleKeepsAccuracyFarFromTheOriginAndAtAnyScale) {
  for (const std::string name : {"sphere", "torus"}) {
    for (const Bound& b : bounds) {
      // Scaled by 1e-3 and 1e3: the feature size scales the step; the same bounds hold.
      EXPECT_LT(worst_error<double>(name, b.method, 1e-3), b.in_double) << name << " " << to_string(b.method);
      EXPECT_LT(worst_error<double>(name, b.method, 1e3), b.in_double) << name << " " << to_string(b.method);
    }
    // Centred at (1e3, 1e3, 1e3): the points themselves round by 1e-13; a fixed step of 1e-5 would give 5e-6
    // for central, the rule 5e-10 (measured; 1.1e-9 on the torus).
    EXPECT_LT(worst_error<double>(name, GradientMethod::dual, 1, 1e3), 1e-12) << name;
    EXPECT_LT(worst_error<double>(name, GradientMethod::central, 1, 1e3), 5e-9) << name;
    EXPECT_LT(worst_error<double>(name, GradientMethod::central4, 1, 1e3), 5e-10) << name;
    EXPECT_LT(worst_error<double>(name, GradientMethod::forward, 1, 1e3), 2e-6) << name;
  }
  EXPECT_NEAR(automatic_step(GradientMethod::central, make_implicit_shape("sphere"), Vec3d{0, 0, 1}),
              std::cbrt(std::numeric_limits<double>::epsilon()), 1e-12);
}

TEST(Implicit, TheConeApexIsSingularAndGivesAZeroNormal) {
  const ImplicitShape cone = make_implicit_shape("double_cone");
  for (const GradientMethod m : {GradientMethod::analytic, GradientMethod::dual, GradientMethod::central}) {
    const auto n = implicit_normal(cone, Vec3d{0, 0, 0}, by(m));
    EXPECT_EQ(n.status, GradientStatus::singular) << to_string(m);
    EXPECT_EQ(n.normal, (Vec3d{})) << to_string(m);
  }
  // Forward differences see an arbitrary finite direction there; it is still flagged when it is tiny.
  const auto forward = implicit_normal(cone, Vec3d{0, 0, 0}, by(GradientMethod::forward));
  EXPECT_TRUE(is_finite(forward.normal));
  // Away from the apex, on the cone x^2 + y^2 = (z tan 30)^2: the normal is (x, y, -z tan^2 30) normalized.
  const double t = std::tan(std::numbers::pi / 6);
  const Vec3d p{0.3 * t, 0.4 * t, 0.5};
  const auto n = implicit_normal(cone, p, by(GradientMethod::dual));
  EXPECT_EQ(n.status, GradientStatus::ok);
  EXPECT_LT(angle_between(n.normal, Vec3d{p.x, p.y, -p.z * t * t}), 1e-15);
}

TEST(Implicit, CsgNormalsMatchTheHandDerivedOnesAndCreasesAreFlagged) {
  // Union of the sphere r = 0.6 at the origin and the box of half size 0.5 centred at (0.6, 0, 0).
  const ImplicitShape shape = make_implicit_shape("csg_union");
  // On the sphere, far from the box: the radial direction.
  const Vec3d on_sphere{-0.6 * std::sin(0.3), 0.6 * std::cos(0.3), 0};
  for (const GradientMethod m : all_gradient_methods()) {
    const auto n = implicit_normal(shape, on_sphere, by(m));
    EXPECT_EQ(n.status, GradientStatus::ok) << to_string(m);
    EXPECT_LT(angle_between(n.normal, on_sphere), 1e-7) << to_string(m);
  }
  // On the box's far face x = 1.1: +x.
  const auto face = implicit_normal(shape, Vec3d{1.1, 0.1, -0.2}, by(GradientMethod::dual));
  EXPECT_EQ(face.normal, (Vec3d{1, 0, 0}));
  // Where the sphere meets the box's face x = 0.1 (y = z = sqrt(0.175)): a crease, flagged by every method;
  // the exact methods return one side's normal, finite.
  const double s = std::sqrt(0.175);
  const Vec3d crease{0.1, s, s};
  for (const GradientMethod m : all_gradient_methods()) {
    const auto n = implicit_normal(shape, crease, by(m));
    EXPECT_EQ(n.status, GradientStatus::crease) << to_string(m);
    EXPECT_TRUE(is_finite(n.normal)) << to_string(m);
    EXPECT_NEAR(length(n.normal), 1, 1e-12) << to_string(m);
  }
  const auto exact = implicit_normal(shape, crease, by(GradientMethod::dual));
  EXPECT_TRUE(angle_between(exact.normal, crease) < 1e-15 || angle_between(exact.normal, Vec3d{-1, 0, 0}) < 1e-15);
}

TEST(Implicit, AnalyticAndDualAgreeThroughSmoothBlendsAndTransforms) {
  // A smooth union under a rotation and a non-uniform scale: analytic (hand-chained) and dual (automatic).
  ImplicitNode blend{
      NodeKind::smooth_unite, {0.3}, {{NodeKind::torus, {1, 0.3}, {}}, {NodeKind::capsule, {0.25, 1.5}, {}}}};
  const double c = std::cos(0.7), s = std::sin(0.7);
  const ImplicitShape shape(
      ImplicitNode{NodeKind::transform, {0.2, -0.1, 0.3, c, s, 0, -s, c, 0, 0, 0, 1, 1.0, 1.4, 0.8}, {blend}});
  EXPECT_FALSE(shape.is_distance());
  for (const Vec3d p : {Vec3d{0.9, 0.2, 0.1}, Vec3d{0.1, 0.3, 0.9}, Vec3d{-0.5, 0.4, 0.0}, Vec3d{0.3, 0.3, 0.3}}) {
    const auto a = implicit_normal(shape, p, by(GradientMethod::analytic));
    const auto d = implicit_normal(shape, p, by(GradientMethod::dual));
    EXPECT_LT(angle_between(a.normal, d.normal), 1e-14);
    EXPECT_NEAR(shape.analytic(p).value, shape.evaluate(p), 1e-15);
  }
}

TEST(Implicit, NamesAndErrors) {
  EXPECT_EQ(testing::error_message([] { make_implicit_shape("blob"); }).substr(0, 43),
            "unknown implicit shape 'blob' (known: spher");
  const std::vector<std::pair<std::string, double>> bad{{"R", -1}};
  EXPECT_EQ(testing::error_message([&] { make_implicit_shape("torus", bad); }), "torus: R must be positive");
  for (const GradientMethod m : all_gradient_methods()) EXPECT_EQ(parse_gradient_method(to_string(m)), m);
  EXPECT_EQ(evaluations_per_normal(GradientMethod::central4), 12);
}

}  // namespace
}  // namespace normals::implicit
