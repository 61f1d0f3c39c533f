// Polygonizing an implicit surface with CGAL Mesh_3 (surface facets of a labeled implicit domain). CGAL stays
// in one .cpp (src/implicit/polygonize_mesh3.cpp): a Mesh_3 translation unit takes a minute and 3 GB to build.
#pragma once

#include "normals/implicit/implicit_shape.h"
#include "normals/mesh.h"

namespace normals::implicit {

struct PolygonizeOptions {
  double facet_size = 0;         // largest facet circumradius, world units; 0: feature size / 3
  double facet_distance = 0;     // largest distance from a facet's circumcentre to the surface; 0: facet size / 20
  double facet_angle = 30;       // smallest facet angle, degrees (Mesh_3 guarantees up to 30)
  double relative_error = 1e-6;  // of the bounding box's diagonal: how closely vertices lie on the surface
  int seed_grid = 40;            // sign changes on a grid of this many cells per axis seed every component
};

// A closed, manifold triangle mesh of f = 0 inside shape.bounds(), outward oriented. CGAL 5.5 seeds Mesh_3
// from one component only; here every connected inside region of the seed grid contributes initial points, so
// every component found by the grid is meshed (components thinner than a grid cell can still be missed).
// Throws std::runtime_error when no sign change is found (no surface inside the bounds), std::invalid_argument
// for a shape unpolygonizable_reason refuses (unbounded, or out of the range Mesh_3 computes in).
PolygonMesh polygonize(const ImplicitShape& shape, const PolygonizeOptions& options = {});

}  // namespace normals::implicit
