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

namespace {

// Ranks from 0, ties sharing their average rank.
std::vector<double> ranks(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> rank(values.size());
  for (std::size_t first = 0; first < order.size();) {
    std::size_t last = first;
    while (last < order.size() && values[order[last]] == values[order[first]]) ++last;
    for (std::size_t k = first; k < last; ++k) rank[order[k]] = 0.5 * static_cast<double>(first + last - 1);
    first = last;
  }
  return rank;
}

double rank_correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double mean = 0.5 * static_cast<double>(a.size() - 1);  // of any ranks from 0
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += (ra[i] - mean) * (rb[i] - mean);
    aa += (ra[i] - mean) * (ra[i] - mean);
    bb += (rb[i] - mean) * (rb[i] - mean);
  }
  return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0;
}

}  // namespace

EstimateQuality estimate_quality(std::span<const Vec3d> estimates, std::span<const Vec3d> references,
                                 std::span<const float> estimated_degrees) {
  if (estimates.size() != references.size() || estimated_degrees.size() != estimates.size())
    throw std::invalid_argument("estimate_quality: estimates, references and estimated errors differ in size");
  std::vector<double> truth, predicted, ratios;
  std::size_t bounded = 0;
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    if (references[i] == Vec3d{} || estimates[i] == Vec3d{}) continue;
    const double t = angle_degrees(estimates[i], references[i]);
    const double e = estimated_degrees[i];
    truth.push_back(t);
    predicted.push_back(e);
    ratios.push_back(e / std::fmax(t, 1e-9));
    bounded += t <= e;
  }
  EstimateQuality quality;
  quality.count = truth.size();
  if (truth.empty()) return quality;
  quality.rank_correlation = rank_correlation(truth, predicted);
  quality.bounded = static_cast<double>(bounded) / static_cast<double>(truth.size());
  const auto middle = ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2);
  std::nth_element(ratios.begin(), middle, ratios.end());
  quality.median_ratio = *middle;
  return quality;
}

}  // namespace normals
