#include "normals/unit_frame.h"

#include <cmath>

#include "normals/mesh.h"

namespace normals {

std::optional<UnitFrame> unit_frame_of(std::span<const Vec3d> positions) {
  const BoundingBox box = bounding_box(positions);
  // Halves first: a box across the whole double range has a finite half-extent but an infinite extent.
  double half_extent = 0;
  for (int i = 0; i < 3; ++i) {
    const double h = box.high[i] / 2 - box.low[i] / 2;
    half_extent = h > half_extent ? h : half_extent;  // -inf - inf (no finite position) never wins
  }
  constexpr double smallest = 0x1p-200, largest = 0x1p+200;
  if (!(half_extent > 0) || (half_extent >= smallest && half_extent <= largest)) return std::nullopt;
  return UnitFrame{0.5 * box.low + 0.5 * box.high, -std::ilogb(half_extent) - 1};
}

void move_to_frame(std::span<Vec3d> positions, const UnitFrame& frame) {
  for (Vec3d& p : positions) p = times_power_of_two(p - frame.centre, frame.exponent);
}

}  // namespace normals
