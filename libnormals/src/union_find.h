// Union-find over indices, used by welding (vertices) and corner fans (a vertex's corners). Internal.
#pragma once

#include <algorithm>
#include <vector>

#include "normals/mesh.h"

namespace normals::detail {

// The root of i's set, halving the path on the way.
inline Index find_root(std::vector<Index>& parent, Index i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Joins the sets of a and b under the smaller root, so that every set's root is its smallest member whatever
// the order of the unions.
inline void unite(std::vector<Index>& parent, Index a, Index b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

}  // namespace normals::detail
