// A surface material as far as conversions between formats carry it: glTF's metallic-roughness model, to
// which a Wavefront .mtl maps (mtl.h). Plain data; colours are linear, as both formats store them.
#pragma once

#include <array>
#include <string>

namespace normals::io {

struct Material {
  std::string name;                              // as the file names it (may be empty)
  std::array<double, 4> base_color{1, 1, 1, 1};  // RGBA in [0, 1]: glTF baseColorFactor; .mtl Kd and d (or Tr)
  std::array<double, 3> emissive{0, 0, 0};       // RGB in [0, 1]: glTF emissiveFactor; .mtl Ke
  double metallic = 1;                           // [0, 1]: glTF metallicFactor; .mtl Pm
  double roughness = 1;                          // [0, 1]: glTF roughnessFactor; .mtl Pr, or derived from Ns
  std::string base_color_texture;  // the base colour image: a path relative to the folder of the document that
                                   // holds the material (a glTF image URI, decoded), or empty
};

}  // namespace normals::io
