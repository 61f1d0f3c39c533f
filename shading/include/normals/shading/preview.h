// One labelled sheet that shows what the normals of a mesh do: flat against smooth shading, the crease-aware
// normals with their sharp and boundary edges, and the normals themselves as colours.
#pragma once

#include <memory>
#include <string>

#include "normals/io/file_normals.h"
#include "normals/io/mesh_file.h"
#include "normals/shading/image.h"
#include "normals/shading/scene.h"

namespace normals::shading {

struct PreviewOptions {
  int panel_size = 1024;       // pixels, each of the four square panels
  double crease_degrees = 30;  // the crease-aware panel's angle, in [0, 180]
  ViewAngles view;             // iso
  io::NormalsRequest request;  // method, sharp sources, weld, orient of the smooth and crease-aware panels
  std::string title;           // the first header line (the file's name)
};

// What the sheet's header says, for callers that print it too.
struct PreviewCounts {
  std::size_t vertices = 0, faces = 0;
  std::size_t sharp_edges = 0, boundary_edges = 0;  // at the crease angle
  std::size_t fallback_vertices = 0, undefined_vertices = 0, isolated_vertices = 0;
};

struct Preview {
  Image sheet;  // 2 x 2 panels under a header
  PreviewCounts counts;
};

// Panels, left to right, top to bottom: flat (face normals), smooth (the request without a crease angle),
// crease-aware at options.crease_degrees with sharp (red) and boundary (blue) edges drawn, and the crease-aware
// normals as colours (0.5 n + 0.5 in world space). Throws std::invalid_argument for options out of range,
// std::runtime_error when OSMesa fails.
Preview make_preview(std::shared_ptr<const io::MeshFile> file, const PreviewOptions& options);

}  // namespace normals::shading
