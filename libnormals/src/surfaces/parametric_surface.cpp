#include "normals/surfaces/parametric_surface.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <stdexcept>

namespace normals::surfaces {
namespace {

constexpr double two_pi = 2 * std::numbers::pi;

// sin and cos of t turns, exact at every quarter turn: t is reduced to within 1/8 turn of the nearest quarter
// before the radians are formed, so sin(k/4 turns) is exactly 0 or +-1.
struct SinCos {
  double sin, cos;
};
SinCos sin_cos_turns(double t) {
  const double quarter = std::nearbyint(4 * t);
  const double a = two_pi * (t - quarter / 4);
  const double s = std::sin(a), c = std::cos(a);
  switch (static_cast<long long>(quarter) & 3) {
    case 0: return {s, c};
    case 1: return {c, -s};
    case 2: return {-s, -c};
    default: return {-c, s};
  }
}

Vec3d unit(Vec3d v) {
  return normalized_or_zero(v);
}

// sign(x) |x|^m, the superquadric's signed power.
double signed_power(double x, double m) {
  return std::copysign(std::pow(std::fabs(x), m), x);
}

// Longitude u in turns, latitude from -1/4 (v = 0) to +1/4 turn (v = 1).
struct LatLon {
  SinCos lon, lat;
};
LatLon lat_lon(double u, double v) {
  return {sin_cos_turns(u), sin_cos_turns((v - 0.5) / 2)};
}

constexpr PatchShape globe{.periodic_u = true, .collapsed_v0 = true, .collapsed_v1 = true, .v_share = 0.5};

class Sphere final : public ParametricSurface {
 public:
  explicit Sphere(double r) : r_(r) {}
  std::string_view name() const override { return "sphere"; }
  std::span<const PatchShape> patches() const override { return {&globe, 1}; }
  SurfacePoint evaluate(int, double u, double v) const override {
    const auto [lon, lat] = lat_lon(u, v);
    const Vec3d n{lat.cos * lon.cos, lat.cos * lon.sin, lat.sin};
    return {r_ * n, n};
  }
  bool maps_from_sphere() const override { return true; }
  SurfacePoint sphere_point(Vec3d d) const override { return {r_ * d, d}; }
  std::optional<Vec3d> closest_point_normal(Vec3d p) const override {
    const Vec3d n = unit(p);
    if (n == Vec3d{}) return std::nullopt;  // the centre: every direction is closest
    return n;
  }

 private:
  double r_;
};

class Ellipsoid final : public ParametricSurface {
 public:
  Ellipsoid(double a, double b, double c) : a_(a), b_(b), c_(c) {}
  std::string_view name() const override { return "ellipsoid"; }
  std::span<const PatchShape> patches() const override { return {&globe, 1}; }
  SurfacePoint evaluate(int, double u, double v) const override {
    const auto [lon, lat] = lat_lon(u, v);
    return sphere_point({lat.cos * lon.cos, lat.cos * lon.sin, lat.sin});
  }
  bool maps_from_sphere() const override { return true; }
  // The gradient of (x/a)^2 + (y/b)^2 + (z/c)^2 at (a dx, b dy, c dz) is 2 (dx/a, dy/b, dz/c).
  SurfacePoint sphere_point(Vec3d d) const override {
    return {{a_ * d.x, b_ * d.y, c_ * d.z}, unit({d.x / a_, d.y / b_, d.z / c_})};
  }

 private:
  double a_, b_, c_;
};

class Torus final : public ParametricSurface {
 public:
  Torus(double ring, double tube)
      : ring_(ring),
        tube_(tube),
        shape_{.periodic_u = true, .periodic_v = true, .v_share = std::clamp(tube / ring, 0.25, 1.0)} {}
  std::string_view name() const override { return "torus"; }
  std::span<const PatchShape> patches() const override { return {&shape_, 1}; }
  SurfacePoint evaluate(int, double u, double v) const override {
    const SinCos around = sin_cos_turns(u), tube = sin_cos_turns(v);
    const double rho = ring_ + tube_ * tube.cos;
    return {{rho * around.cos, rho * around.sin, tube_ * tube.sin},
            {tube.cos * around.cos, tube.cos * around.sin, tube.sin}};
  }
  std::optional<Vec3d> closest_point_normal(Vec3d p) const override {
    const Vec3d axis_direction = unit({p.x, p.y, 0});
    if (axis_direction == Vec3d{}) return std::nullopt;  // on the axis: a whole circle is closest
    const Vec3d n = unit(p - ring_ * axis_direction);
    if (n == Vec3d{}) return std::nullopt;  // on the centre line
    return n;
  }

 private:
  double ring_, tube_;
  PatchShape shape_;
};

// A point of a circle of radius `radius` at height z; every patch meeting along a rim uses this expression,
// so that the rim's points come out bit-identical from either side.
Vec3d ring_point(double radius, SinCos angle, double z) {
  return {radius * angle.cos, radius * angle.sin, z};
}

// Side and two caps; the rims are creases.
class Cylinder final : public ParametricSurface {
 public:
  Cylinder(double r, double h) : r_(r), h_(h) {
    const double side_share = h / (two_pi * r);
    shapes_ = {PatchShape{.periodic_u = true, .v_share = side_share},
               PatchShape{.periodic_u = true, .collapsed_v0 = true, .v_share = 1 / two_pi},
               PatchShape{.periodic_u = true, .collapsed_v0 = true, .v_share = 1 / two_pi}};
  }
  std::string_view name() const override { return "cylinder"; }
  std::span<const PatchShape> patches() const override { return shapes_; }
  SurfacePoint evaluate(int patch, double u, double v) const override {
    const SinCos angle = sin_cos_turns(u);
    // h (v - 1/2) at v = 0 and 1 is exactly these, so side and caps share their rims' points.
    const double bottom = h_ * -0.5, top = h_ * 0.5;
    switch (patch) {
      case 0: return {ring_point(r_ * 1.0, angle, h_ * (v - 0.5)), {angle.cos, angle.sin, 0}};
      case 1: return {ring_point(r_ * v, angle, bottom), {0, 0, -1}};
      default: return {ring_point(r_ * v, angle, top), {0, 0, 1}};
    }
  }

 private:
  double r_, h_;
  std::array<PatchShape, 3> shapes_;
};

// Apex on top (z = h/2), base disk at z = -h/2; apex and rim are creases.
class Cone final : public ParametricSurface {
 public:
  Cone(double r, double h) : r_(r), h_(h) {
    const double slant = std::hypot(r, h);
    shapes_ = {PatchShape{.periodic_u = true, .collapsed_v0 = true, .v_share = slant / (two_pi * r)},
               PatchShape{.periodic_u = true, .collapsed_v0 = true, .v_share = 1 / two_pi}};
  }
  std::string_view name() const override { return "cone"; }
  std::span<const PatchShape> patches() const override { return shapes_; }
  SurfacePoint evaluate(int patch, double u, double v) const override {
    const SinCos angle = sin_cos_turns(u);
    const double bottom = h_ * -0.5;
    if (patch == 1) return {ring_point(r_ * v, angle, bottom), {0, 0, -1}};
    const double z = h_ * 0.5 - h_ * v;  // exactly h * -0.5 at v = 1 (Sterbenz), the base cap's height
    return {ring_point(r_ * v, angle, z), unit({h_ * angle.cos, h_ * angle.sin, r_})};
  }

 private:
  double r_, h_;
  std::array<PatchShape, 2> shapes_;
};

// z = height exp(-(x^2 + y^2) / (2 width^2)) + saddle (x^2 - y^2) over [-1, 1]^2: elliptic on the bump's top,
// hyperbolic on its flanks and wherever the saddle term dominates. An open surface: its border is a boundary.
class HeightField final : public ParametricSurface {
 public:
  HeightField(double height, double width, double saddle) : height_(height), width_(width), saddle_(saddle) {}
  std::string_view name() const override { return "heightfield"; }
  std::span<const PatchShape> patches() const override { return {&shape_, 1}; }
  SurfacePoint evaluate(int, double u, double v) const override {
    const double x = 2 * u - 1, y = 2 * v - 1;
    const double bump = height_ * std::exp(-(x * x + y * y) / (2 * width_ * width_));
    const double z = bump + saddle_ * (x * x - y * y);
    const double fx = -x / (width_ * width_) * bump + 2 * saddle_ * x;
    const double fy = -y / (width_ * width_) * bump - 2 * saddle_ * y;
    return {{x, y, z}, unit({-fx, -fy, 1})};
  }

 private:
  static constexpr PatchShape shape_{.u_share = 0.5, .v_share = 0.5};
  double height_, width_, saddle_;
};

// |x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1) = 1 (Barr 1981): e1 shapes the latitude, e2 the
// longitude; 1 and 1 give the ellipsoid, values near 0 a box, 2 an octahedron.
class Superellipsoid final : public ParametricSurface {
 public:
  Superellipsoid(double a, double b, double c, double e1, double e2) : a_(a), b_(b), c_(c), e1_(e1), e2_(e2) {}
  std::string_view name() const override { return "superellipsoid"; }
  std::span<const PatchShape> patches() const override { return {&globe, 1}; }
  SurfacePoint evaluate(int, double u, double v) const override {
    const auto [lon, lat] = lat_lon(u, v);
    const double cl = signed_power(lat.cos, e1_), sl = signed_power(lat.sin, e1_);
    const Vec3d position{a_ * cl * signed_power(lon.cos, e2_), b_ * cl * signed_power(lon.sin, e2_), c_ * sl};
    // The normal of Barr's parametrisation: the same form with exponents 2 - e, divided by the axes.
    const double ncl = signed_power(lat.cos, 2 - e1_);
    const Vec3d normal{ncl * signed_power(lon.cos, 2 - e2_) / a_, ncl * signed_power(lon.sin, 2 - e2_) / b_,
                       signed_power(lat.sin, 2 - e1_) / c_};
    return {position, unit(normal)};
  }
  bool maps_from_sphere() const override { return true; }
  // Along the ray t d the implicit F is homogeneous of degree 2/e1: F(t d) = t^(2/e1) F(d).
  SurfacePoint sphere_point(Vec3d d) const override {
    const double px = std::fabs(d.x / a_), py = std::fabs(d.y / b_), pz = std::fabs(d.z / c_);
    const double g = std::pow(px, 2 / e2_) + std::pow(py, 2 / e2_);
    const double f = std::pow(g, e2_ / e1_) + std::pow(pz, 2 / e1_);
    const double t = std::pow(f, -e1_ / 2);
    // Gradient of F at d, up to the common factor 2/e1 (the direction is all that matters). Where g = 0 (the
    // poles) the x and y components vanish with |x|^(2/e2 - 1) faster than g^(e2/e1 - 1) can grow.
    const double ring = g > 0 ? std::pow(g, e2_ / e1_ - 1) : 0;
    const Vec3d gradient{std::copysign(ring * std::pow(px, 2 / e2_ - 1) / a_, d.x),
                         std::copysign(ring * std::pow(py, 2 / e2_ - 1) / b_, d.y),
                         std::copysign(std::pow(pz, 2 / e1_ - 1) / c_, d.z)};
    return {t * d, unit(gradient)};
  }

 private:
  double a_, b_, c_, e1_, e2_;
};

struct SurfaceSpec {
  std::string_view name;
  std::vector<SurfaceParameter> defaults;
  std::function<std::unique_ptr<ParametricSurface>(const std::vector<double>&)> build;
  std::function<const char*(const std::vector<double>&)> invalid;  // why the values are unusable, or nullptr
};

const char* all_positive(const std::vector<double>& values) {
  for (const double v : values)
    if (!(v > 0) || !std::isfinite(v)) return "every parameter must be positive and finite";
  return nullptr;
}

const std::vector<SurfaceSpec>& specs() {
  static const std::vector<SurfaceSpec> all = {
      {"sphere", {{"r", 1, "radius"}}, [](const auto& p) { return std::make_unique<Sphere>(p[0]); }, all_positive},
      {"ellipsoid",
       {{"a", 1, "semi-axis along x"}, {"b", 0.6, "semi-axis along y"}, {"c", 0.3, "semi-axis along z"}},
       [](const auto& p) { return std::make_unique<Ellipsoid>(p[0], p[1], p[2]); },
       all_positive},
      {"torus",
       {{"R", 1, "distance from the centre to the tube's centre line"}, {"r", 0.4, "tube radius"}},
       [](const auto& p) { return std::make_unique<Torus>(p[0], p[1]); },
       [](const auto& p) -> const char* {
         if (const char* why = all_positive(p)) return why;
         return p[1] < p[0] ? nullptr : "r must be below R (a ring torus)";
       }},
      {"cylinder",
       {{"r", 0.5, "radius"}, {"h", 1.5, "height"}},
       [](const auto& p) { return std::make_unique<Cylinder>(p[0], p[1]); },
       all_positive},
      {"cone",
       {{"r", 0.6, "base radius"}, {"h", 1.2, "height, apex on top"}},
       [](const auto& p) { return std::make_unique<Cone>(p[0], p[1]); },
       all_positive},
      {"heightfield",
       {{"height", 0.5, "height of the Gaussian bump"},
        {"width", 0.35, "standard deviation of the bump"},
        {"saddle", 0.2, "coefficient of x^2 - y^2"}},
       [](const auto& p) { return std::make_unique<HeightField>(p[0], p[1], p[2]); },
       [](const std::vector<double>& p) -> const char* {
         for (const double v : p)
           if (!std::isfinite(v)) return "every parameter must be finite";
         return p[1] > 0 ? nullptr : "width must be positive";
       }},
      {"superellipsoid",
       {{"a", 1, "semi-axis along x"},
        {"b", 0.8, "semi-axis along y"},
        {"c", 0.6, "semi-axis along z"},
        {"e1", 0.5, "latitude exponent, in (0, 2)"},
        {"e2", 0.5, "longitude exponent, in (0, 2)"}},
       [](const auto& p) { return std::make_unique<Superellipsoid>(p[0], p[1], p[2], p[3], p[4]); },
       [](const std::vector<double>& p) -> const char* {
         if (const char* why = all_positive(p)) return why;
         return p[3] < 2 && p[4] < 2 ? nullptr : "the exponents e1 and e2 must lie in (0, 2)";
       }},
  };
  return all;
}

}  // namespace

SurfacePoint ParametricSurface::sphere_point(Vec3d) const {
  throw std::logic_error(std::string(name()) + " does not map from the sphere");
}

std::optional<Vec3d> ParametricSurface::closest_point_normal(Vec3d) const {
  return std::nullopt;
}

std::string ParametricSurface::describe() const {
  std::string text(name());
  for (const SurfaceParameter& p : parameters()) {
    char value[32];
    std::snprintf(value, sizeof value, "%g", p.value);
    text += " " + p.name + "=" + value;
  }
  return text;
}

std::span<const std::string_view> surface_names() {
  static const std::vector<std::string_view> names = [] {
    std::vector<std::string_view> list;
    for (const SurfaceSpec& s : specs()) list.push_back(s.name);
    return list;
  }();
  return names;
}

std::unique_ptr<ParametricSurface> make_surface(std::string_view name,
                                                std::span<const std::pair<std::string, double>> settings) {
  for (const SurfaceSpec& spec : specs()) {
    if (spec.name != name) continue;
    std::vector<double> values;
    for (const SurfaceParameter& p : spec.defaults) values.push_back(p.value);
    for (const auto& [key, value] : settings) {
      std::size_t i = 0;
      while (i < spec.defaults.size() && spec.defaults[i].name != key) ++i;
      if (i == spec.defaults.size()) {
        std::string valid;
        for (const SurfaceParameter& p : spec.defaults) valid += (valid.empty() ? "" : ", ") + p.name;
        throw std::invalid_argument(std::string(name) + " has no parameter '" + key + "' (it has " + valid + ")");
      }
      values[i] = value;
    }
    if (const char* why = spec.invalid(values)) throw std::invalid_argument(std::string(name) + ": " + why);
    std::unique_ptr<ParametricSurface> surface = spec.build(values);
    surface->parameters_ = spec.defaults;
    for (std::size_t i = 0; i < values.size(); ++i) surface->parameters_[i].value = values[i];
    return surface;
  }
  std::string valid;
  for (const std::string_view n : surface_names()) valid += (valid.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown surface '" + std::string(name) + "' (known: " + valid + ")");
}

}  // namespace normals::surfaces
