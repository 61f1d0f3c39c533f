// The fit refinements behind Weighting::quadric and Weighting::jet. Internal.
#pragma once

#include <optional>
#include <span>

#include "normals/vec3.h"

namespace normals::detail {

// Least-squares quadric through p over its neighbours q_i, in the frame (t1, t2, n0) of the estimate n0 (unit),
// each point weighted by 1 / |q_i - p|^2 (near points matter most: the model is a Taylor expansion about p):
//   z = a x^2 + b x y + c y^2 + d x + e y,   normal = normalize(n0 - d t1 - e t2).
// Exact for a quadric in that frame, so the error is O(h^2) on any sampling where averaging weightings are O(h)
// (irregular meshes). Five or more neighbours fit the full quadric; three or four, or a full fit that is
// ill-conditioned, fit the isotropic z = a (x^2 + y^2) + d x + e y. Returns nullopt (the caller keeps n0) when
// that too is ill-posed; at a sharp feature, where some neighbour lies more than 30 degrees off the tangent
// plane of n0 (a cube's edge: 45, its corner: 35; a smooth surface sampled at edge length h and curvature k:
// about k h / 2 radians), since no quadric models a crease and a fit of one depends on the frame; and when the
// fitted normal turns more than 60 degrees from n0. Scaled by a power of two internally, so results are exactly
// scale-covariant. `neighbours` is scratch: the function reorders and overwrites it.
std::optional<Vec3d> quadric_fit_normal(Vec3d p, Vec3d n0, std::span<Vec3d> neighbours);

// The third-order fit behind Weighting::jet: in the same frame, with the same weights and the same sharp-feature
// and turn limits, the cubic height function
//   z = d x + e y + a x^2 + b x y + c y^2 + f x^3 + g x^2 y + h x y^2 + i y^3,  normal = normalize(n0 - d t1 - e t2),
// exact for a cubic in that frame, so O(h^3) where the quadric is O(h^2). Needs at least 12 neighbours (three
// more than unknowns, so that the fit averages rather than interpolates) and a well-conditioned system;
// otherwise it is the quadric fit over the same points.
std::optional<Vec3d> jet_fit_normal(Vec3d p, Vec3d n0, std::span<Vec3d> neighbours);

}  // namespace normals::detail
