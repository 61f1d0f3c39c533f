// Angular error statistics between estimated and reference normals: the accuracy harness's measure.
#pragma once

#include <cstddef>
#include <span>

#include "normals/vec3.h"

namespace normals {

// The angle between a and b in degrees, in [0, 180], from atan2(|a x b|, a.b) (accurate at every angle, unlike
// acos of a dot product near 0 and 180). Zero when either is the zero vector.
double angle_degrees(Vec3d a, Vec3d b);

struct AngularErrors {
  std::size_t count = 0;    // pairs measured
  std::size_t missing = 0;  // pairs with a reference but a zero estimate (the method's fallback): not measured
  double mean = 0, rms = 0, p95 = 0, max = 0;  // degrees; p95 is the nearest-rank 95th percentile
};

// Statistics over the pairs whose reference is non-zero. Precondition (std::invalid_argument otherwise):
// estimates.size() == references.size().
AngularErrors angular_errors(std::span<const Vec3d> estimates, std::span<const Vec3d> references);

}  // namespace normals
