// Moving a mesh far from unit size to it. Normals do not change when a mesh is moved or scaled, but the
// quantities the methods weigh by do: face areas grow as length^2 and leave the double range past about
// 2^+-500 in length (they become 0 or infinite, so `area` and `max` fall back to `uniform`), the orientation's
// volumes as length^3, past about 2^+-340. Double positions that far out are computed over a copy brought to
// unit size first (compute_file_normals does it); float positions never need it.
#pragma once

#include <optional>
#include <span>

#include "normals/vec3.h"

namespace normals {

// The frame q = (p - centre) * 2^exponent in which the bounding box of the finite positions has its largest
// half-extent in [0.5, 1).
struct UnitFrame {
  Vec3d centre;      // the bounding box's centre
  int exponent = 0;  // the power of two: exact, so the scaling changes no bit of a mantissa
};

// The unit frame of `positions` when their bounding box's largest half-extent lies outside [2^-200, 2^200]
// (there every weighting's intermediate products stay normal doubles); nullopt inside, and for fewer than two
// distinct finite positions (no extent to scale).
std::optional<UnitFrame> unit_frame_of(std::span<const Vec3d> positions);

// Moves every position into `frame`, in place (non-finite ones stay non-finite).
void move_to_frame(std::span<Vec3d> positions, const UnitFrame& frame);

}  // namespace normals
