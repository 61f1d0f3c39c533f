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

// The normal of every corner of `mesh` (zero where the attribute has none: an OBJ corner without `vn`).
std::vector<Vec3d> per_corner_values(const PolygonMesh& mesh, const NormalsAttribute& normals);

// A per-corner attribute regrouped by vertex, in one pass in corner order with no hash: values[v] is the value
// of v's first corner (zero for a vertex no corner uses); a vertex whose corners use k distinct values (by
// index) adds k - 1 values after vertex_count(), in the order their first corners come. corner_values is empty
// (one normal per vertex) when no vertex adds any. Precondition: `normals` per corner of mesh, indices in range.
NormalsAttribute group_by_vertex(const PolygonMesh& mesh, const NormalsAttribute& normals);

// How a format with one normal per vertex (PLY) carries per-corner normals: a vertex whose corners use k
// distinct normals becomes k vertices. The first keeps the vertex's index (so references from other elements
// stay valid); the others are appended after the original vertices, copies of it but for the normal.
struct VertexSplit {
  std::vector<Index> source_vertex;  // per output vertex: the input vertex it copies
  std::vector<Index> normal;         // per output vertex: index into NormalsAttribute::values, or ~0u (unused vertex)
  std::vector<Index> corner_vertex;  // per corner: its output vertex

  std::size_t added_vertices(std::size_t vertex_count) const { return source_vertex.size() - vertex_count; }
};

// Precondition: corner_values has one entry per corner of mesh.
VertexSplit split_vertices_by_corner_normals(const PolygonMesh& mesh, std::span<const Index> corner_values);

}  // namespace normals::io
