#include "normals/shading/plan.h"

#include <cstdio>

namespace normals::shading {
namespace {

bool nonzero(const Rgba& c) {
  return c[0] != 0 || c[1] != 0 || c[2] != 0;
}

// Whether some material in use has a non-zero colour in the member `field`.
template <class Field>
bool some_material(const Scene& scene, Field field) {
  for (const SceneObject& o : scene.objects) {
    if (nonzero(o.front.*field)) return true;
    if (scene.two_sided && nonzero(o.back.*field)) return true;
  }
  return false;
}

// Products of two colours: non-zero when some channel is non-zero in both.
template <class Field>
bool some_product(const Scene& scene, const Rgba& light, Field field) {
  for (const SceneObject& o : scene.objects)
    for (const Material* m : {&o.front, scene.two_sided ? &o.back : &o.front})
      for (int c = 0; c < 3; ++c)
        if (light[c] != 0 && (m->*field)[c] != 0) return true;
  return false;
}

const char* on_off(bool on) {
  return on ? "on " : "off";
}

}  // namespace

EffectPlan make_plan(const Scene& scene) {
  EffectPlan plan;
  plan.shading = scene.shading;
  plan.per_pixel = scene.shading == ShadingMode::phong;
  plan.normals = scene.shading == ShadingMode::flat
                     ? NormalSource::face
                     : (scene.exact_normals ? NormalSource::exact : NormalSource::request);
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& light = scene.lights[i];
    LightPlan l;
    l.index = static_cast<int>(i);
    l.directional = light_position(light)[3] == 0;
    // GL 2.1 exempts directional lights from attenuation only: their spot cone applies, along their direction.
    l.attenuated = !l.directional && (light.constant_attenuation != 1 || light.linear_attenuation != 0 ||
                                      light.quadratic_attenuation != 0);
    l.spot = light.spot_cutoff != 180;
    l.default_position = !light.position;
    l.default_spot_direction = !light.spot_direction;
    l.ambient = some_product(scene, light.ambient, &Material::ambient);
    l.diffuse = some_product(scene, light.diffuse, &Material::diffuse);
    l.specular = some_product(scene, light.specular, &Material::specular);
    if (l.ambient || l.diffuse || l.specular) plan.lights.push_back(l);
    plan.specular = plan.specular || l.specular;
  }
  plan.emission = some_material(scene, &Material::emission);
  plan.global_ambient = nonzero(scene.global_ambient) && some_material(scene, &Material::ambient);
  plan.specular_model = scene.specular_model;
  plan.local_viewer = plan.specular && scene.local_viewer;
  plan.separate_specular = plan.specular && scene.separate_specular;
  plan.two_sided = scene.two_sided;
  return plan;
}

std::string EffectPlan::explain() const {
  std::string out;
  char line[256];
  const char* mode = shading == ShadingMode::flat ? "flat" : (shading == ShadingMode::gouraud ? "gouraud" : "phong");
  std::snprintf(line, sizeof line, "shading            %s: %s\n", mode,
                per_pixel ? "normals interpolated, lit per pixel" : "lit per vertex, colours interpolated");
  out += line;
  const char* source = normals == NormalSource::face ? "face normals (flat shading needs nothing else)"
                       : normals == NormalSource::exact
                           ? "the analytic surfaces' exact normals"
                           : "a file's own where it has them, else vertex normals, or corner "
                             "normals where edges are sharp (crease, smoothing groups, split "
                             "normals)";
  out += std::string("normals            ") + source + "\n";
  std::snprintf(line, sizeof line, "emission           %s %s\n", on_off(emission),
                emission ? "(a material emits)" : "(every material's emission is zero)");
  out += line;
  std::snprintf(line, sizeof line, "global ambient     %s %s\n", on_off(global_ambient),
                global_ambient ? "" : "(zero global ambient or zero material ambient)");
  out += line;
  std::snprintf(line, sizeof line, "lights             %zu contributing\n", lights.size());
  out += line;
  for (const LightPlan& l : lights) {
    std::snprintf(line, sizeof line, "  light %d          %s%s | ambient %s diffuse %s specular %s\n", l.index,
                  l.directional ? "directional" : "positional",
                  l.default_position ? " (GL's default position, in eye space)" : "", on_off(l.ambient),
                  on_off(l.diffuse), on_off(l.specular));
    out += line;
    std::snprintf(line, sizeof line, "    attenuation    %s %s\n", on_off(l.attenuated),
                  l.directional  ? "(directional: GL never attenuates it)"
                  : l.attenuated ? "(k0, k1, k2 not 1, 0, 0)"
                                 : "(k0, k1, k2 are 1, 0, 0)");
    out += line;
    std::snprintf(line, sizeof line, "    spot           %s %s%s\n", on_off(l.spot),
                  l.spot ? "(cutoff below 180; it applies to directional lights too)" : "(cutoff 180)",
                  l.spot && l.default_spot_direction ? ", GL's default direction (0, 0, -1) in eye space" : "");
    out += line;
  }
  std::snprintf(line, sizeof line, "specular           %s %s\n", on_off(specular),
                specular ? (specular_model == SpecularModel::blinn ? "blinn (n.h)^s" : "phong (v.r)^s")
                         : "(no light and material both with specular colour)");
  out += line;
  std::snprintf(line, sizeof line, "local viewer       %s %s\n", on_off(local_viewer),
                specular ? "" : "(matters only for specular)");
  out += line;
  std::snprintf(line, sizeof line, "separate specular  %s %s\n", on_off(separate_specular),
                specular ? "" : "(matters only for specular)");
  out += line;
  std::snprintf(line, sizeof line, "two-sided          %s\n", on_off(two_sided));
  out += line;
  return out;
}

}  // namespace normals::shading
