// The fit refinements behind Weighting::quadric and Weighting::jet. Internal.
#pragma once

#include <array>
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

// jet_fit_normal in three steps, so that the cubics of several vertices are solved at once, one a vector lane
// (each lane's operations those of one system alone: the same bits as jet_fit_normal, which solves one so):
// the solve of a cubic alone is a chain of dependent divisions and products, a quarter of the jet's time
// (a build without it: 26.3 -> 20.1 ms on the 41k icosphere), and eight at once took the jet to 23.4 ms.
struct JetSystem {
  Vec3d n0, t1, t2;                        // the frame
  std::array<std::array<double, 9>, 9> m;  // the normal equations' lower triangle
  std::array<double, 9> r;
  double dx = 0, dy = 0;  // the slopes, once solved
  bool solved = false;    // false: the cubic is ill-conditioned (jet_fit_normal then fits the quadric)
};
constexpr std::size_t jet_batch = 8;  // systems solved at once

// True when `system` holds the cubic's equations, for solve_jet_systems; false when jet_fit_normal's answer is
// already known, in `immediate` (the quadric over fewer than 12 points, or nullopt). `neighbours`: scratch.
bool prepare_jet_system(Vec3d p, Vec3d n0, std::span<Vec3d> neighbours, JetSystem& system,
                        std::optional<Vec3d>& immediate);
// Up to jet_batch systems: their slopes and whether they were solved.
void solve_jet_systems(std::span<JetSystem* const> systems);
// A solved system's normal: jet_fit_normal's answer.
std::optional<Vec3d> jet_system_normal(const JetSystem& system);

// The quartic height function about p behind the error estimates (normal_errors.h): in the frame (t1, t2, n0)
// of the estimate n0, with the same weights, canonical order, scaling and sharp-feature rule as the fits above,
//   z = sum of c_i m_i(x, y) over the 14 monomials m_i = x^a y^b, 1 <= a + b <= 4 (quartic_terms' order),
// in coordinates scaled by `scale` (a power of two) about p.
struct QuarticModel {
  Vec3d p, n0, t1, t2;
  double scale = 1;
  std::array<double, 14> coefficients{};

  Vec3d normal() const;  // the model's exact normal at p
  // Each point moved along n0 onto the model: the same tangent coordinates, the model's height; a point's bits
  // do not depend on the others.
  void lift(std::span<Vec3d> points) const;
};

// x, y, x^2, x y, y^2, x^3, ..., y^4: the model's monomials; T a double, or a vector of them (one point a lane).
template <class T>
std::array<T, 14> quartic_terms(T x, T y) {
  const T xx = x * x, yy = y * y, xy = x * y;
  return {x, y, xx, xy, yy, xx * x, xx * y, x * yy, yy * y, xx * xx, xx * xy, xx * yy, xy * yy, yy * yy};
}

// Needs at least 16 neighbours (two more than unknowns) and a well-conditioned system; nullopt otherwise or at
// a sharp feature. `neighbours` is scratch, as above.
std::optional<QuarticModel> fit_quartic_model(Vec3d p, Vec3d n0, std::span<Vec3d> neighbours);

}  // namespace normals::detail
