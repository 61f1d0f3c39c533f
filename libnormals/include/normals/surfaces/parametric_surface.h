// Analytic surfaces with exact normals: the ground truth of the accuracy harness.
//
// A surface is a union of patches, each a smooth map from the unit square (u, v) in [0, 1]^2 to R^3 with an
// exact outward unit normal at every point. Patches meet along edges (a cylinder's rim, a cone's base), where
// the surface has a crease and the exact normal of a vertex is undefined; within a patch a whole edge may
// collapse to one point (a sphere's pole, where the normal is still defined, or a cone's apex, where it is not).
// Angles inside the implementations are measured in turns, so that quarter turns are exact: u = 0 and u = 1 of
// a periodic patch give the same bits, and a pole is exactly on the axis.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "normals/vec3.h"

namespace normals::surfaces {

struct SurfacePoint {
  Vec3d position;
  Vec3d normal;  // exact, unit length, outward
};

struct PatchShape {
  bool periodic_u = false;    // u = 0 and u = 1 are the same points
  bool periodic_v = false;    // v = 0 and v = 1 are the same points
  bool collapsed_v0 = false;  // the edge v = 0 is one point (pole, apex, disk centre)
  bool collapsed_v1 = false;  // the edge v = 1 is one point
  double u_share = 1;         // u segments = round(resolution * u_share), at least 3 when periodic, else 1
  double v_share = 0.5;       // v segments = round(resolution * v_share), at least 1 (2 when periodic)
};

// Named real parameters with defaults, e.g. the torus's R and r.
struct SurfaceParameter {
  std::string name;
  double value;
  std::string meaning;
};

class ParametricSurface {
 public:
  virtual ~ParametricSurface() = default;
  virtual std::string_view name() const = 0;
  // The parameters as set (defaults included), in a fixed order.
  const std::vector<SurfaceParameter>& parameters() const { return parameters_; }
  virtual std::span<const PatchShape> patches() const = 0;
  // Position and exact normal of patch `patch` at (u, v) in [0, 1]^2.
  virtual SurfacePoint evaluate(int patch, double u, double v) const = 0;
  // Whether the surface is the image of the unit sphere under a map that sphere_point gives (the icosphere
  // tessellation): sphere, ellipsoid, superellipsoid.
  virtual bool maps_from_sphere() const { return false; }
  // The surface point whose direction from the centre is `direction` (unit), with its exact normal.
  virtual SurfacePoint sphere_point(Vec3d direction) const;
  // The exact normal at the surface point closest to p, where that is cheap (sphere, torus); nullopt for
  // the others (an ellipsoid's closest point needs a root solve).
  virtual std::optional<Vec3d> closest_point_normal(Vec3d p) const;
  // "torus R=1 r=0.4"
  std::string describe() const;

 private:
  friend std::unique_ptr<ParametricSurface> make_surface(std::string_view,
                                                         std::span<const std::pair<std::string, double>>);
  std::vector<SurfaceParameter> parameters_;
};

// The surface names make_surface accepts, in a fixed order.
std::span<const std::string_view> surface_names();

// Builds a named surface, overriding defaults by `settings` (name, value). Throws std::invalid_argument for an
// unknown surface or parameter (naming the valid ones) and for values outside a parameter's range.
std::unique_ptr<ParametricSurface> make_surface(std::string_view name,
                                                std::span<const std::pair<std::string, double>> settings = {});

}  // namespace normals::surfaces
