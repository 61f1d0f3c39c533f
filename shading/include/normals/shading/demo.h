// Flat vs smooth, and the silhouette smooth shading cannot fix: tessellated spheres against the exact one,
// rendered with the same scene and equation and measured pixel by pixel.
//
// The sphere (radius 1, at the origin, its poles on the view axis) is seen from far away (distance 30,
// nearly orthographic), so its silhouette is the UV tessellation's equator: a regular N-gon inscribed in the
// true outline, whose deepest point lies the sagitta r (1 - cos(pi / N)) inside it. Shading changes colours,
// never coverage, so flat, gouraud and phong share that silhouette; only a finer N moves it.
#pragma once

#include <string>
#include <vector>

#include "normals/shading/image.h"
#include "normals/shading/render.h"

namespace normals::shading {

struct SphereDemoOptions {
  int size = 1024;                          // image width and height, pixels
  std::vector<int> resolutions{8, 16, 32};  // UV sphere resolutions (multiples of 4: an equator ring)
  std::string weighting = "angle";          // vertex normals for gouraud and phong
};

struct SphereMeasurement {
  int resolution = 0;
  std::string mode;                            // flat, gouraud, phong
  std::size_t silhouette_pixels = 0;           // pixels whose coverage differs from the exact sphere's
  double silhouette_deviation = 0;             // deepest covered-by-exact-only pixel inside the true outline, pixels
  double predicted_deviation = 0;              // the N-gon's sagitta in pixels, perspective included
  double plain_sagitta = 0;                    // r (1 - cos(pi / N)) in pixels, as the course notes write it
  double interior_mean = 0, interior_max = 0;  // colour error over pixels both cover, levels of 255 (max channel)
};

struct SphereDemo {
  std::vector<SphereMeasurement> measurements;  // per resolution: flat, gouraud, phong
  Image exact;                                  // the exact sphere
  std::vector<std::vector<Image>> renders;      // per resolution: flat, gouraud, phong
};

// The demo's scene: the course notes' light and material, camera at distance 30 framing the unit sphere.
Scene sphere_demo_scene(int size);

// Renders and measures. Throws what render throws.
SphereDemo run_sphere_demo(const SphereDemoOptions& options);

// The mesh coloured by the angular error of its vertex normals (by `weighting`) against the exact normal, with
// a colour bar from 0 to the largest error, at size x size pixels.
Image normal_error_view(const std::string& surface, const std::string& tessellation, int resolution,
                        const std::string& weighting, int size, double* largest_error_degrees = nullptr);

// The measurements as a Markdown table.
std::string measurement_table(const std::vector<SphereMeasurement>& measurements);

}  // namespace normals::shading
