#include "normals/unit_frame.h"

#include <cmath>
#include <limits>

namespace normals {

std::optional<UnitFrame> unit_frame_of(std::span<const Vec3d> positions) {
  constexpr double infinity = std::numeric_limits<double>::infinity();
  Vec3d low{infinity, infinity, infinity}, high{-infinity, -infinity, -infinity};
  for (const Vec3d& p : positions) {
    if (!is_finite(p)) continue;
    for (int i = 0; i < 3; ++i) {
      low[i] = p[i] < low[i] ? p[i] : low[i];
      high[i] = p[i] > high[i] ? p[i] : high[i];
    }
  }
  // Halves first: a box across the whole double range has a finite half-extent but an infinite extent.
  double half_extent = 0;
  for (int i = 0; i < 3; ++i) {
    const double h = high[i] / 2 - low[i] / 2;
    half_extent = h > half_extent ? h : half_extent;  // -inf - inf (no finite position) never wins
  }
  constexpr double smallest = 0x1p-200, largest = 0x1p+200;
  if (!(half_extent > 0) || (half_extent >= smallest && half_extent <= largest)) return std::nullopt;
  return UnitFrame{0.5 * low + 0.5 * high, -std::ilogb(half_extent) - 1};
}

void move_to_frame(std::span<Vec3d> positions, const UnitFrame& frame) {
  for (Vec3d& p : positions) p = times_power_of_two(p - frame.centre, frame.exponent);
}

}  // namespace normals
