// GLSL generated from the plan: only the lights, terms and modes the scene has (lighting.h's equation).
#include <string>

#include "normals/shading/render.h"

namespace normals::shading {
namespace {

std::string light_code(const LightPlan& l, const EffectPlan& plan) {
  const std::string n = "light" + std::to_string(l.index);
  std::string s = "  {\n";
  if (l.directional) {
    s += "    vec3 l = " + n + "_position.xyz;\n";
  } else {
    s += "    vec3 to_light = " + n + "_position.xyz - p;\n    vec3 l = normalize(to_light);\n";
  }
  const bool attenuated = l.attenuated || l.spot;
  if (attenuated) s += "    float att = 1.0;\n";
  if (l.attenuated)
    s += "    float d = length(to_light);\n    att = 1.0 / (" + n + "_attenuation.x + " + n + "_attenuation.y * d + " +
         n + "_attenuation.z * d * d);\n";
  if (l.spot)
    s += "    float s = dot(-l, " + n + "_spot.xyz);\n    att *= s > " + n + "_spot.w ? pow(s, " + n +
         "_attenuation.w) : 0.0;\n";
  const std::string times_att = attenuated ? "att * " : "";
  s += "    float nl = dot(n, l);\n";
  if (l.ambient || l.diffuse) {
    s += "    primary += " + times_att + "(";
    if (l.ambient) s += "m.ambient.rgb * " + n + "_ambient.rgb";
    if (l.ambient && l.diffuse) s += " + ";
    if (l.diffuse) s += "max(nl, 0.0) * m.diffuse.rgb * " + n + "_diffuse.rgb";
    s += ");\n";
  }
  if (l.specular) {
    const std::string cosine =
        plan.specular_model == SpecularModel::blinn ? "dot(n, normalize(l + v))" : "dot(v, reflect(-l, n))";
    s += "    if (nl > 0.0) {\n      float c = " + cosine + ";\n      if (c > 0.0) secondary += " + times_att +
         "pow(c, m.shininess) * m.specular.rgb * " + n + "_specular.rgb;\n    }\n";
  }
  return s + "  }\n";
}

// Whether the primary and secondary colours travel apart to the fragment: separate specular lit per vertex,
// where GL interpolates the two colours separately and adds them per fragment.
bool split_colours(const EffectPlan& plan) {
  return plan.separate_specular && !plan.per_pixel;
}

// Uniforms and the function lit(p, n, m): eye-space position, unit normal, material (with split colours,
// lit(p, n, m, secondary) returns the clamped primary colour and the clamped secondary apart).
std::string lighting_code(const EffectPlan& plan) {
  // The material has only the fields some term reads (diffuse always: it carries the alpha).
  bool ambient = plan.global_ambient;
  for (const LightPlan& l : plan.lights) ambient = ambient || l.ambient;
  std::string s = "struct Material {";
  if (ambient) s += " vec4 ambient;";
  s += " vec4 diffuse;";
  if (plan.specular) s += " vec4 specular; float shininess;";
  if (plan.emission) s += " vec4 emission;";
  s += " };\nuniform Material front_material;\n";
  if (plan.two_sided) s += "uniform Material back_material;\n";
  if (plan.global_ambient) s += "uniform vec4 global_ambient;\n";
  for (const LightPlan& l : plan.lights) {
    const std::string n = "light" + std::to_string(l.index);
    s += "uniform vec4 " + n + "_position;\n";
    if (l.ambient) s += "uniform vec4 " + n + "_ambient;\n";
    if (l.diffuse) s += "uniform vec4 " + n + "_diffuse;\n";
    if (l.specular) s += "uniform vec4 " + n + "_specular;\n";
    if (l.spot) s += "uniform vec4 " + n + "_spot;  // direction, cos(cutoff)\n";
    if (l.attenuated || l.spot) s += "uniform vec4 " + n + "_attenuation;  // k0, k1, k2, spot exponent\n";
  }
  s += split_colours(plan) ? "vec4 lit(vec3 p, vec3 n, Material m, out vec3 secondary_colour) {\n"
                           : "vec4 lit(vec3 p, vec3 n, Material m) {\n";
  s += std::string("  vec3 primary = ") + (plan.emission ? "m.emission.rgb" : "vec3(0.0)") +
       (plan.global_ambient ? " + m.ambient.rgb * global_ambient.rgb" : "") + ";\n";
  if (plan.specular) {
    s += "  vec3 secondary = vec3(0.0);\n";
    s += plan.local_viewer ? "  vec3 v = normalize(-p);\n" : "  vec3 v = vec3(0.0, 0.0, 1.0);\n";
  }
  for (const LightPlan& l : plan.lights) s += light_code(l, plan);
  if (!plan.specular)
    s += "  vec3 color = clamp(primary, 0.0, 1.0);\n";
  else if (split_colours(plan))
    s += "  secondary_colour = clamp(secondary, 0.0, 1.0);\n  vec3 color = clamp(primary, 0.0, 1.0);\n";
  else if (plan.separate_specular)
    s += "  vec3 color = clamp(clamp(primary, 0.0, 1.0) + clamp(secondary, 0.0, 1.0), 0.0, 1.0);\n";
  else
    s += "  vec3 color = clamp(primary + secondary, 0.0, 1.0);\n";
  return s + "  return vec4(color, clamp(m.diffuse.a, 0.0, 1.0));\n}\n";
}

const char* header = "#version 150 compatibility\n";

// A zero normal (a method's undefined one) stays zero instead of becoming NaN.
const char* safe_normalize = "vec3 unit(vec3 n) { float l = length(n); return l > 0.0 ? n / l : n; }\n";

}  // namespace

std::string vertex_shader_source(const EffectPlan& plan) {
  std::string s = header;
  s += safe_normalize;
  if (plan.per_pixel) {
    s += "out vec3 eye_position;\nout vec3 eye_normal;\n";
    s += "void main() {\n  vec4 p = gl_ModelViewMatrix * gl_Vertex;\n  eye_position = p.xyz;\n"
         "  eye_normal = gl_NormalMatrix * gl_Normal;\n  gl_Position = gl_ProjectionMatrix * p;\n}\n";
    return s;
  }
  // Per vertex: lit here, the colours interpolated (gouraud) or taken from the last vertex (flat), as GL does.
  const std::string qualifier = plan.shading == ShadingMode::flat ? "flat out" : "out";
  s += lighting_code(plan);
  const bool split = split_colours(plan);
  s += qualifier + " vec4 front_color;\n";
  if (plan.two_sided) s += qualifier + " vec4 back_color;\n";
  if (split) s += qualifier + " vec3 front_secondary;\n";
  if (split && plan.two_sided) s += qualifier + " vec3 back_secondary;\n";
  s += "void main() {\n  vec4 p = gl_ModelViewMatrix * gl_Vertex;\n  vec3 n = unit(gl_NormalMatrix * gl_Normal);\n";
  s += split ? "  front_color = lit(p.xyz, n, front_material, front_secondary);\n"
             : "  front_color = lit(p.xyz, n, front_material);\n";
  if (plan.two_sided)
    s += split ? "  back_color = lit(p.xyz, -n, back_material, back_secondary);\n"
               : "  back_color = lit(p.xyz, -n, back_material);\n";
  s += "  gl_Position = gl_ProjectionMatrix * p;\n}\n";
  return s;
}

std::string fragment_shader_source(const EffectPlan& plan) {
  std::string s = header;
  if (plan.per_pixel) {
    s += safe_normalize;
    s += lighting_code(plan);
    s += "in vec3 eye_position;\nin vec3 eye_normal;\n";
    s += "void main() {\n  vec3 n = unit(eye_normal);\n";
    if (plan.two_sided)
      s += "  gl_FragColor = gl_FrontFacing ? lit(eye_position, n, front_material)\n"
           "                               : lit(eye_position, -n, back_material);\n}\n";
    else
      s += "  gl_FragColor = lit(eye_position, n, front_material);\n}\n";
    return s;
  }
  const std::string qualifier = plan.shading == ShadingMode::flat ? "flat in" : "in";
  s += qualifier + " vec4 front_color;\n";
  if (plan.two_sided) s += qualifier + " vec4 back_color;\n";
  if (!split_colours(plan)) {
    s += plan.two_sided ? "void main() { gl_FragColor = gl_FrontFacing ? front_color : back_color; }\n"
                        : "void main() { gl_FragColor = front_color; }\n";
    return s;
  }
  // The two colours interpolated apart, added here, as GL does with separate specular.
  s += qualifier + " vec3 front_secondary;\n";
  if (plan.two_sided) s += qualifier + " vec3 back_secondary;\n";
  s += "vec4 sum(vec4 primary, vec3 secondary) { return vec4(clamp(primary.rgb + secondary, 0.0, 1.0), primary.a); }\n";
  s += plan.two_sided ? "void main() {\n  gl_FragColor = gl_FrontFacing ? sum(front_color, front_secondary)\n"
                        "                               : sum(back_color, back_secondary);\n}\n"
                      : "void main() { gl_FragColor = sum(front_color, front_secondary); }\n";
  return s;
}

}  // namespace normals::shading
