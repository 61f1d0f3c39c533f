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

// How well per-element error estimates (normal_errors.h) predict the true errors.
struct EstimateQuality {
  std::size_t count = 0;        // pairs measured: as angular_errors counts them
  double rank_correlation = 0;  // Spearman's, in [-1, 1] (average ranks for ties; 0 when either side is constant)
  double bounded = 0;           // fraction of the pairs whose true error is at most the estimate, in [0, 1]
  double median_ratio = 0;      // median of estimate / true error, true errors below 1e-9 degrees counted as 1e-9
};

// Over the pairs angular_errors measures. Precondition (std::invalid_argument otherwise): the three spans have
// the same size.
EstimateQuality estimate_quality(std::span<const Vec3d> estimates, std::span<const Vec3d> references,
                                 std::span<const float> estimated_degrees);

}  // namespace normals
