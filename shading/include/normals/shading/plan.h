// Simulate only what the scene calls for: the effects a scene actually has, from which the renderers build
// their shader, their fixed-function state and the normals they compute. A term whose coefficients are all
// zero counts as absent (a light with zero specular colour adds no specular code).
#pragma once

#include <string>
#include <vector>

#include "normals/shading/scene.h"

namespace normals::shading {

struct LightPlan {
  int index = 0;                                                  // in Scene::lights
  bool directional = false;                                       // w = 0
  bool attenuated = false;                                        // positional with k0 != 1, k1 or k2 != 0
  bool spot = false;                                              // a cutoff below 180 (directional lights too)
  bool default_position = false, default_spot_direction = false;  // GL's initial values, in eye space
  bool ambient = false, diffuse = false, specular = false;        // terms with non-zero light and material colours
};

// face: flat shading needs nothing else; exact: the analytic surfaces' own; request: the scene's normals request
// (a file's own normals, or vertex or corner normals as its sharp edges call for).
enum class NormalSource { face, exact, request };

struct EffectPlan {
  ShadingMode shading = ShadingMode::gouraud;
  bool per_pixel = false;  // phong shading
  NormalSource normals = NormalSource::request;
  std::vector<LightPlan> lights;  // only the lights that contribute a term
  bool emission = false;          // some material emits
  bool global_ambient = false;    // global ambient and some material ambient non-zero
  bool specular = false;          // some light has a specular term
  SpecularModel specular_model = SpecularModel::blinn;
  bool local_viewer = false;       // only with specular (it changes nothing else)
  bool separate_specular = false;  // only with specular
  bool two_sided = false;
  // Each effect, on or off, and why: `normals render --explain`.
  std::string explain() const;
};

EffectPlan make_plan(const Scene& scene);

}  // namespace normals::shading
