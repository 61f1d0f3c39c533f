// Meshes of analytic surfaces, with the exact normal of every vertex and corner.
//
// Resolution N means about N edges around the surface's longest closed loop (a sphere's equator, a torus's
// outer ring); patches get segments in proportion to their extent (PatchShape::u_share, v_share).
//   uv         the parametric grid of each patch, every quad split along the same diagonal.
//   ico        the geodesic icosphere of frequency max(1, round(N / 6)) (10 f^2 + 2 vertices, edges of about
//              2 pi / N), mapped onto the surface: sphere, ellipsoid, superellipsoid only.
//   irregular  the uv grid with every interior point jittered in parameter space by up to `jitter` of a cell
//              (then evaluated, so it lies on the surface) and each quad split along a random diagonal:
//              valences from 3 to 9 and slivers, as in scanned or remeshed data. Seeded, so reproducible.
//              Below 1/4 of a cell no triangle folds over in parameter space ((1 - 2j)^2 > (2j)^2), so the
//              mesh stays a consistently oriented surface: beyond it a fold is not a harder case but a broken
//              mesh.
// Vertices are welded by exact position (patch seams, periodic edges and collapsed edges give bit-identical
// points by construction), faces that collapse are dropped, and every triangle faces outward.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "normals/mesh.h"
#include "normals/surfaces/parametric_surface.h"

namespace normals::surfaces {

enum class Tessellation { uv, ico, irregular };
std::string_view to_string(Tessellation tessellation);
std::optional<Tessellation> parse_tessellation(std::string_view name);

// The finest tessellation: about 2^31 / 4 vertices, within the 32-bit indices of a mesh.
inline constexpr int max_resolution = 40000;

struct TessellationOptions {
  Tessellation kind = Tessellation::uv;  // uv: the parametric grid
  int resolution = 32;                   // edges around the longest closed loop; in [3, max_resolution]
  double jitter = 0.2;                   // irregular only: fraction of a cell, in [0, 0.25)
  std::uint64_t seed = 1;                // irregular only
};

struct TessellatedSurface {
  PolygonMesh mesh;                   // triangles
  std::vector<Vec3d> corner_normals;  // per corner: the exact normal of the corner's face's patch there
  // Per vertex: the exact normal, or zero where the surface has none (its corners' normals disagree, as on a
  // cylinder's rim or a cone's apex).
  std::vector<Vec3d> vertex_normals;
  std::size_t undefined_vertices = 0;  // vertices with a zero exact normal
};

// Throws std::invalid_argument for a resolution below 3, a jitter outside [0, 0.25), or ico on a surface that
// does not map from the sphere.
TessellatedSurface tessellate(const ParametricSurface& surface, const TessellationOptions& options);

}  // namespace normals::surfaces
