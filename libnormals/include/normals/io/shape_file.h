// Implicit shape files (`normals implicit --shape-file`): JSON trees of primitives, CSG operations and
// transforms, read as strictly as scene files: an unknown key is an error naming it.
//
//   {"union": [{"sphere": {"r": 0.6}}, {"transform": {"translate": [0.6, 0, 0], "shape": {"box": {"a": 0.5}}}}]}
//
// Primitives and their parameters, each optional (default in brackets): sphere {r [1]}, box {a, b, c [1]},
// rounded_box {a, b, c [1], radius [0.1]}, torus {R [1], r [0.4]}, capsule {r [0.4], length [1]}, cylinder
// {r [0.5], h [1]}, plane {normal: [x, y, z] [0, 0, 1], offset [0]}, tanglecube {size [0.4]}, double_cone
// {angle [30]}.
// Operations: union, intersection, difference (arrays of shapes; difference takes two), smooth_union,
// smooth_intersection, smooth_difference ({"k": radius, "shapes": [...]}), transform ({translate: [x, y, z],
// rotate_axis: [x, y, z], rotate_degrees, scale: number or [x, y, z], shape}).
#pragma once

#include <string>

#include "normals/implicit/implicit_shape.h"

namespace normals::io {

// The shape in `text` (JSON, comments allowed) read from `file` (named in errors). Throws
// IoError("FILE: path.to.node: what"): not JSON, nested deeper than 200 levels, an unknown kind or key, a
// parameter out of range.
implicit::ImplicitShape parse_shape(const std::string& text, const std::string& file);

// The same for a file on disk; also IoError when unreadable.
implicit::ImplicitShape read_shape_file(const std::string& path);

}  // namespace normals::io
