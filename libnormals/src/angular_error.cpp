#include "normals/angular_error.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "geometry.h"

namespace normals {

double angle_degrees(Vec3d a, Vec3d b) {
  return detail::angle_between(a, b) * (180 / std::numbers::pi);
}

AngularErrors angular_errors(std::span<const Vec3d> estimates, std::span<const Vec3d> references) {
  if (estimates.size() != references.size())
    throw std::invalid_argument("angular_errors: estimates and references differ in size");
  AngularErrors result;
  std::vector<double> errors;
  errors.reserve(estimates.size());
  double sum = 0, sum_of_squares = 0;
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    if (references[i] == Vec3d{}) continue;
    if (estimates[i] == Vec3d{}) {
      ++result.missing;
      continue;
    }
    const double e = angle_degrees(estimates[i], references[i]);
    errors.push_back(e);
    sum += e;
    sum_of_squares += e * e;
  }
  result.count = errors.size();
  if (errors.empty()) return result;
  const double n = static_cast<double>(errors.size());
  result.mean = sum / n;
  result.rms = std::sqrt(sum_of_squares / n);
  // Nearest rank: the smallest error that at least 95% of the pairs do not exceed.
  const std::size_t rank = static_cast<std::size_t>(std::ceil(0.95 * n)) - 1;
  std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(rank), errors.end());
  result.p95 = errors[rank];
  result.max = *std::max_element(errors.begin(), errors.end());
  return result;
}

}  // namespace normals
