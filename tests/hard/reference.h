// Extended-precision references for the hard cases: MPFR at 8192 bits, where every difference, product and
// sum of the input doubles is exact, so face normals (cross products and Newell sums) are exact before the
// final normalization and orientations are exact signs; lengths, angles and Max weights are correctly rounded
// to far beyond double. The same definitions as the library's (vertex_normals.h), evaluated without error.
#pragma once

#include <array>
#include <vector>

#include "normals/mesh.h"
#include "normals/weighting.h"

namespace normals::testing {

struct ExactReference {
  std::vector<Vec3d> face_normals;         // unit, rounded to double; zero where the exact area vector is zero
  std::vector<double> face_areas;          // |area vector| / 2
  std::vector<double> corner_angles;       // radians: atan2(|e1 x e2|, e1.e2) for triangles, the in-plane angle in
                                           // (0, 2 pi) for polygons; 0 in degenerate faces
  std::vector<double> corner_max_weights;  // |sin| / (|e1| |e2|); 0 in degenerate faces or at zero edges
  // Per vertex, per weighting (uniform, area, angle, max): the unit weighted sum, and |sum| / sum |w n| (how
  // much cancellation left: 0 for a knife edge, 1 for a flat fan).
  std::vector<std::array<Vec3d, 4>> vertex_normals;
  std::vector<std::array<double, 4>> vertex_sum_ratios;
};

ExactReference exact_reference(const PolygonMesh& mesh);

int weighting_slot(Weighting weighting);  // 0..3 for uniform, area, angle, max

}  // namespace normals::testing
