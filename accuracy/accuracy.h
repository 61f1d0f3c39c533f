// The accuracy harness: every normal method against the exact normals of analytic surfaces, with its cost.
// Internal to the CLI (`normals accuracy`) and the tests; it links the peers, so it is not part of the
// installed library.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "normals/angular_error.h"
#include "normals/surfaces/tessellate.h"
#include "normals/weighting.h"

namespace normals::accuracy {

// A method by name: a registered method ("uniform", ..., "quadric", "jet"), "exact" (the surface's own
// closest-point normal where it has one, else the tessellator's exact normal: the bar, error 0), a peer
// ("openmesh", "openmesh-area", "cgal", "cgal-jet2", "cgal-jet3", "cgal-jet4"), or an implicit gradient ("analytic",
// "dual", "forward", "central", "central4", "tetrahedral", in double, or with "-float" in float) of the implicit shape
// of the same name and parameters at the mesh's vertices (sphere, torus and cylinder have one; other surfaces skip
// these).
std::vector<std::string> default_methods();
// Empty when the name is known; else what is wrong, naming the known ones.
std::string check_method(const std::string& name);

struct Grid {
  std::vector<std::string> surfaces;  // make_surface names; defaults are used for their parameters
  std::vector<surfaces::Tessellation> tessellations;
  std::vector<int> resolutions;
  std::vector<std::string> methods;
  int repetitions = 5;         // timed runs per method and mesh; the median is reported
  double crease_degrees = 30;  // corner normals at crease vertices (cylinder rims, cone apex) use this crease
  std::uint64_t seed = 1;      // irregular tessellations
  bool estimates = true;       // also the per-vertex error estimate of each registered method (normal_errors.h)
};
Grid default_grid();  // every surface, tessellation and method, at resolutions 32, 64, 128

struct Row {
  std::string surface;  // describe(): "torus R=1 r=0.4"
  std::string surface_name;
  surfaces::Tessellation tessellation;
  int resolution = 0;
  std::size_t vertices = 0;
  double mean_edge = 0;  // h, for convergence orders
  std::string method;
  AngularErrors vertex_errors;  // over vertices with an exact normal, not on a boundary
  std::size_t undefined = 0;    // vertices left out: no exact normal (crease, apex)
  std::size_t boundary = 0;     // vertices left out: on the mesh boundary (one-sided, O(h) for every method)
  std::optional<AngularErrors> crease_corner_errors;      // per corner at undefined vertices, for our weightings
  std::optional<double> nanoseconds_per_vertex;           // median, one thread; none for the untimed exact normals
  std::optional<int> evaluations;                         // implicit gradients: f evaluations per normal
  std::optional<EstimateQuality> estimate;                // Grid::estimates, registered methods: the estimate's quality
  std::optional<double> estimate_nanoseconds_per_vertex;  // its cost, one run, one thread
};

// Runs the grid; skips (surface, ico) pairs the surface cannot map, noting them in `skipped`.
// Throws std::invalid_argument for an unknown surface or method.
std::vector<Row> run(const Grid& grid, std::vector<std::string>* skipped = nullptr);

// Least-squares slope p of log(mean error) against log(h) over the resolutions of one surface, tessellation
// and method: error ~ h^p. Pairs with fewer than two resolutions or a zero error get none.
struct Order {
  std::string surface_name;
  surfaces::Tessellation tessellation;
  std::string method;
  std::optional<double> order;
  bool exact = false;  // every mean error below 1e-9 degrees: rounding, no order to speak of
};
std::vector<Order> convergence_orders(const std::vector<Row>& rows);

enum class Format { table, csv, json };
std::string format_rows(const std::vector<Row>& rows, const std::vector<Order>& orders, Format format);

// The bytes of a PNG with two panels (error against time per method, the accuracy/cost front; error against
// resolution, the convergence), drawn by gnuplot in a private temporary folder; the caller writes them where
// they go. Throws std::runtime_error when gnuplot fails or is missing.
std::string plot_png(const std::vector<Row>& rows);

}  // namespace normals::accuracy
