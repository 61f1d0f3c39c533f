// The normals a writer adds to a file: one per vertex, or one per face corner (creases).
#pragma once

#include <span>
#include <vector>

#include "normals/mesh.h"

namespace normals::io {

struct NormalsAttribute {
  std::vector<Vec3d> values;         // per vertex (values[v]), or the distinct corner normals
  std::vector<Index> corner_values;  // empty: per vertex; else one index into values per corner

  bool per_corner() const { return !corner_values.empty(); }
};

}  // namespace normals::io
