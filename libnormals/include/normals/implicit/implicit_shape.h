// Implicit surfaces f(p) = 0 (f < 0 inside), written once and evaluated on any scalar type: float, double and
// the dual numbers of dual.h (value and gradient in one pass).
//
// Shapes are trees: signed-distance primitives (sphere, box, rounded box, torus, capsule, cylinder, plane),
// CSG (union, intersection, difference as min/max, and their smooth versions, Quilez's polynomial smooth
// min), transforms (translate, rotate, scale; a uniform scale keeps a distance a distance), and classic
// implicits that are not distances (the tanglecube quartic, a blobby sum of Gaussians, the double cone
// x^2 + y^2 - z^2, whose apex has no normal).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "normals/implicit/dual.h"
#include "normals/vec3.h"

namespace normals::implicit {

enum class NodeKind {
  sphere,       // radius
  box,          // half extents x, y, z
  rounded_box,  // half extents x, y, z, rounding radius
  torus,        // R, r; axis z
  capsule,      // radius, length of the axis segment (along z, centred)
  cylinder,     // radius, height (axis z, centred, capped)
  plane,        // normal x, y, z (unit), offset: n.p + offset
  tanglecube,   // x^4 - 5x^2 + y^4 - 5y^2 + z^4 - 5z^2 + 11.8, scaled by `size` (its first parameter)
  blobby,       // threshold, sharpness b, then centres (x, y, z) ...: threshold - sum exp(-b |p - c|^2)
  double_cone,  // x^2 + y^2 - (z tan(half angle))^2, half angle in degrees
  unite,        // min over children
  intersect,    // max over children
  subtract,     // max(first, -second)
  smooth_unite,
  smooth_intersect,
  smooth_subtract,  // blend radius k
  transform,  // the child at translate + R (scale * p): parameters t (3), rotation matrix (9, column-major), scale (3)
};

struct ImplicitNode {
  NodeKind kind = NodeKind::sphere;
  std::vector<double> parameters;
  std::vector<ImplicitNode> children;
};

struct Bounds {
  Vec3d low, high;
};

class ImplicitShape;
// Why a shape cannot be polygonized (empty when it can): an unbounded surface, or coordinates whose squares
// overflow or vanish. polygonize refuses such shapes with this reason rather than run without end.
std::string unpolygonizable_reason(const ImplicitShape& shape);

// Why a shape's gradients cannot be evaluated in float (empty when they can): coordinates or sizes beyond
// 1e+-12, where float's squares (and a shape's higher powers) overflow or vanish and every normal would be
// the singular zero (a sphere of radius 1e20 or 1e-25) or flagged (1e-22).
std::string float_unevaluable_reason(const ImplicitShape& shape);

class ImplicitShape {
 public:
  explicit ImplicitShape(ImplicitNode root);

  // f at p; T is float, double, Dual<float> or Dual<double>.
  template <class T>
  T evaluate(Vec3<T> p) const;

  // f and its closed-form gradient: each primitive's own derivative, chained through CSG (the chosen side at a
  // min or max, the blend of both in a smooth one) and transforms.
  struct ValueGradient {
    double value;
    Vec3d gradient;
  };
  ValueGradient analytic(Vec3d p) const;

  // The smallest |a - b| over the hard min/max nodes p passes through: how close p lies to a CSG crease
  // (infinity when the shape has none).
  double crease_margin(Vec3d p) const;

  bool is_distance() const { return is_distance_; }      // f is a signed distance (|grad f| = 1 off creases)
  double feature_size() const { return feature_size_; }  // smallest characteristic length (radius, half extent)
  bool is_bounded() const { return is_bounded_; }        // false: the surface reaches infinity (a plane, a cone)
  Bounds bounds() const { return bounds_; }              // a box holding the surface, with a margin
  const ImplicitNode& root() const { return root_; }

 private:
  ImplicitNode root_;
  bool is_distance_;
  double feature_size_;
  bool is_bounded_ = true;
  Bounds bounds_;
};

// Named shapes with parameters (defaults in parentheses): sphere (r 1), box (a 1, b 0.6, c 0.4), rounded_box
// (a 1, b 0.6, c 0.4, radius 0.2), torus (R 1, r 0.4), capsule (r 0.4, length 1.2), cylinder (r 0.5, h 1.5),
// tanglecube (size 0.4), blobby (threshold 0.5, b 4: three blobs), double_cone (angle 30; cut by the unit
// sphere, so closed), and two CSG examples:
// csg_union (a sphere and a box: creases where they meet), csg_smooth (the same, smoothly blended, k 0.2).
// Every named shape also takes cx, cy, cz (centre, 0). Throws std::invalid_argument naming what is wrong.
std::span<const std::string_view> implicit_shape_names();
ImplicitShape make_implicit_shape(std::string_view name, std::span<const std::pair<std::string, double>> settings = {});

}  // namespace normals::implicit
