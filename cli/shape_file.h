// CSG shape files for `normals implicit --shape-file`: JSON trees of primitives, CSG operations and transforms.
//
//   {"union": [{"sphere": {"r": 0.6}}, {"transform": {"translate": [0.6, 0, 0], "shape": {"box": {"a": 0.5}}}}]}
//
// Primitives and their parameters: sphere {r}, box {a, b, c}, rounded_box {a, b, c, radius}, torus {R, r},
// capsule {r, length}, cylinder {r, h}, plane {normal: [x, y, z], offset}, tanglecube {size}, double_cone {angle}.
// Operations: union, intersection, difference (arrays of shapes; difference takes two), smooth_union,
// smooth_intersection, smooth_difference ({"k": radius, "shapes": [...]}), transform ({translate: [x, y, z],
// rotate_axis: [x, y, z], rotate_degrees, scale: number or [x, y, z], shape}).
#pragma once

#include <string>

#include "normals/implicit/implicit_shape.h"

namespace normals::cli {

// Throws std::invalid_argument("FILE: path.to.node: what").
implicit::ImplicitShape read_shape_file(const std::string& path);

}  // namespace normals::cli
