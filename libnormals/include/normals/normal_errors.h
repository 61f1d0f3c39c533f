// Per-vertex error estimates: how far, in degrees, a method's vertex normal probably is from the normal of the
// surface the mesh samples.
//
// The estimate is the method's own error on a model of the surface around the vertex. A quartic height function
// (14 coefficients) is fitted by weighted least squares to the three-ring, in the frame of the Max normal, with
// the fits' weights, canonical order and sharp-feature rule (quadric and jet in methods.h); the vertex and its
// neighbourhood up to the three-ring are moved along that normal onto the model (same tangent coordinates, the
// model's height); the method runs on the moved neighbourhood, exactly as on the mesh, and the angle between
// its normal and the model's exact normal, times `safety`, is the estimate. What the method gets wrong there
// is what it gets wrong on the real surface wherever the model resembles it (curvature, its variation, the
// sampling are all the mesh's own), whatever the model's own error: both sides of the comparison use it.
//
// Where no model can be fitted (the two-ring too, where the three-ring is too steep: fewer than 16 vertices, an
// ill-conditioned fit, a neighbour more than 30 degrees off the tangent plane: a sharp feature or a mesh too
// coarse for its curvature) the
// estimate is the widest angle between the method's normal and an incident face's normal (the normal lies in
// their cone, and at a crease the surface has no single normal); 180 where the normal is zero (undefined or
// isolated: no direction at all). Never NaN or Inf.
//
// Weighting::automatic runs its four candidates on the model and keeps the smallest error: the estimate of the
// method it chooses there (the jet's, by the cone, where no model fits).
//
// Determinism: each vertex is estimated on its own, in canonical orders, so results are bit-identical for any
// thread count.
//
// Cost: one quartic fit and one run of the method on a neighbourhood per vertex, about 2-3 us per vertex
// (README "Measured"): an estimate to run when the error matters, not on every frame.
#pragma once

#include <span>

#include "normals/mesh.h"
#include "normals/vertex_corners.h"
#include "normals/weighting.h"

namespace normals {

struct NormalErrorOptions {
  Weighting method = Weighting::angle;  // the method whose normals are estimated
  double safety = 2;                    // the model-based error is multiplied by this, > 0: the model's
                                        // curvature is itself estimated (2: the truth is below the estimate at
                                        // about 90% of vertices on the harness's smooth surfaces)
  int threads = 0;                      // worker threads; 0 = all hardware threads
};

struct NormalErrorReport {
  std::size_t modelled = 0;   // vertices estimated on the quartic model
  std::size_t coned = 0;      // vertices given the cone of their faces' normals (no model)
  std::size_t undefined = 0;  // vertices with a zero normal (180)
};

// Writes one estimate per vertex, in degrees, in [0, 180]; for Weighting::automatic, each vertex's chosen method
// to `choices` unless it is empty: pass them as the normals' options.automatic_choices (vertex_normals.h) and
// the normals come out bit for bit as without, at the cost of one model fit per vertex instead of two.
// Preconditions (std::invalid_argument otherwise): check_structure(mesh); adjacency built from this
// connectivity; degrees.size() == vertex_count(); safety > 0 and finite; choices empty, or method automatic and
// choices.size() == vertex_count().
template <class T>
NormalErrorReport per_vertex_normal_errors(const MeshView<T>& mesh, const VertexCorners& adjacency,
                                           const NormalErrorOptions& options, std::span<float> degrees,
                                           std::span<Weighting> choices = {});

}  // namespace normals
