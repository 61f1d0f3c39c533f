// Exact per-pixel rendering of analytic surfaces: a ray through every pixel centre (as GL samples them), the
// exact intersection and the exact normal, lit by the same CPU equation (lighting.h) as the meshes' per-pixel
// shading. The reference the demo measures tessellations against.
#pragma once

#include "normals/implicit/implicit_shape.h"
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

// An implicit surface by sphere tracing (f must be a distance bound: is_distance() shapes march at f, others
// at f / 4), refined to |f| < 1e-9 of the feature size by bisection, with the dual-number gradient normal;
// placed by `model` (rigid motions and uniform scales keep the distance bound). Throws std::invalid_argument
// for a model with a non-uniform scale.
ExactImage render_exact_implicit(const Scene& scene, const implicit::ImplicitShape& shape, const Matrix4& model,
                                 const Material& front);

// Coverage of a rendered image: pixels that differ from the background colour. (Render with an emissive
// material so that no covered pixel is background-coloured.)
std::vector<std::uint8_t> coverage_of(const Image& image, const Rgba& background);

}  // namespace normals::shading
