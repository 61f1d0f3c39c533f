// Exact per-pixel rendering of analytic surfaces: a ray through every pixel centre (as GL samples them), the
// exact intersection and the exact normal, lit by the same CPU equation (lighting.h) as the meshes' per-pixel
// shading. The reference the demo measures tessellations against.
#pragma once

#include "normals/shading/image.h"
#include "normals/shading/lighting.h"
#include "normals/shading/scene.h"

namespace normals::shading {

// An ellipsoid with semi-axes (a, b, c) (a sphere when equal), placed by `model` (any affine transform).
struct ExactEllipsoid {
  Vec3d axes{1, 1, 1};
  Matrix4 model = identity_matrix();
  Material front;
};

struct ExactImage {
  Image image;
  std::vector<std::uint8_t> coverage;  // per pixel: 1 where the surface is hit
};

// Renders at scene.camera's size; background where no ray hits. Uses scene's lights, global ambient, local
// viewer, separate specular and specular model; always per pixel.
ExactImage render_exact_ellipsoid(const Scene& scene, const ExactEllipsoid& surface);

// Coverage of a rendered image: pixels that differ from the background colour. (Render with an emissive
// material so that no covered pixel is background-coloured.)
std::vector<std::uint8_t> coverage_of(const Image& image, const Rgba& background);

}  // namespace normals::shading
