// The lighting equation on the CPU, per point, exactly as Mesa's fixed function evaluates it (checked against
// Mesa by the conformance tests), with the (v.r) Phong specular besides GL's (n.h) Blinn:
//
//   primary   = e_m + a_m a_global + sum_i att_i spot_i (a_m a_i + max(n.l_i, 0) d_m d_i)
//   secondary = sum_i att_i spot_i f_i s_m s_i max(spec_i, 0)^shininess,  f_i = (n.l_i > 0)
//   spec_i    = n.h_i, h_i = normalize(l_i + v) (blinn)  or  v.r_i, r_i = reflect(-l_i, n) (phong)
//   v = normalize(-P) with a local viewer, else (0, 0, 1);  l_i = normalize(P_i - P), or P_i for w = 0
//   att_i = 1 / (k0 + k1 d + k2 d^2) for positional lights, 1 for directional ones
//   spot_i = max(-l_i . s_i, 0)^exponent inside the cutoff (strictly: -l.s > cos cutoff), 0 outside,
//            1 with cutoff 180; positional lights only (Mesa, as the GL 2.1 specification implies)
//   colour = clamp(primary + secondary), or clamp(primary) + clamp(secondary) with separate specular;
//   alpha = the diffuse alpha.
// Everything is in eye space. Deviation of Mesa from the specification kept out of this model, documented:
// with shininess 0 and an attenuated or spot light Mesa's specular factor is (n.l)^(n.l), not 1.
#pragma once

#include <vector>

#include "normals/shading/scene.h"

namespace normals::shading {

struct EyeLight {
  std::array<double, 4> position;  // eye space; w = 0: direction towards the light, normalized
  Rgba ambient, diffuse, specular;
  Vec3d spot_direction;              // eye space, unit
  double spot_exponent, cos_cutoff;  // cos_cutoff: -2 when there is no spot
  double constant, linear, quadratic;
};

struct LightingSetup {
  Rgba global_ambient;
  std::vector<EyeLight> lights;
  SpecularModel specular_model;
  bool local_viewer, separate_specular;
};

Matrix4 view_matrix(const Camera& camera);        // gluLookAt's
Matrix4 projection_matrix(const Camera& camera);  // gluPerspective's

// The scene's lights in eye space: world-space ones through the view matrix, eye-space ones as given.
LightingSetup eye_space_lighting(const Scene& scene);

// The lit colour of a point at eye-space position p with unit eye-space normal n (already flipped for a back
// face) and the material of that side. Channels in [0, 1].
Rgba shade(const LightingSetup& setup, const Material& material, Vec3d p, Vec3d n);

// Transforms p (w = 1) by m; returns x, y, z of the result (w is 1 for affine m).
Vec3d transform_point(const Matrix4& m, Vec3d p);
// Transforms a direction (w = 0) by the upper 3x3 of m.
Vec3d transform_direction(const Matrix4& m, Vec3d d);
// The normal matrix's action: (M^-1)^T n for the upper 3x3 of m, unnormalized (pbrt's rule for normals).
Vec3d transform_normal(const Matrix4& m, Vec3d n);

}  // namespace normals::shading
