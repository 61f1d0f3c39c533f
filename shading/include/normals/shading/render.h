// Rendering a scene offscreen through OSMesa (real OpenGL on Mesa's llvmpipe), along two paths:
//   fixed_function  glLight*, glMaterial*, glShadeModel: flat and gouraud shading with blinn specular, the API
//                   of the course notes, enabling only the lights and terms the plan has;
//   shader          GLSL generated from the plan with only its terms: every mode, per-pixel phong shading and
//                   the (v.r) specular included.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "normals/shading/image.h"
#include "normals/shading/plan.h"
#include "normals/shading/scene.h"

namespace normals::shading {

// One object's triangles ready to draw: vertices that carry a position and a normal, shared by the triangles
// whose corners have both equal (so that GL lights each once), and three indices per triangle.
struct DrawableObject {
  std::vector<Vec3f> positions;          // object space, one per drawn vertex
  std::vector<Vec3f> normals;            // one per drawn vertex, unit (zero where a method has none)
  std::vector<std::uint32_t> triangles;  // 3 per triangle, into positions and normals; the last is provoking
  // Unlit colours per drawn vertex (the colour views): when not empty the object is drawn with these,
  // interpolated, and no lighting. Fixed-function path only (the shader path lights every object).
  std::vector<std::array<float, 4>> colors;
  // Drawn over the surface, unlit, in object space: line segments (two points each) and point marks, with a
  // colour per point.
  std::vector<Vec3f> line_points;
  std::vector<std::array<float, 4>> line_colors;
  std::vector<Vec3f> mark_points;
  std::vector<std::array<float, 4>> mark_colors;
  Matrix4 model = identity_matrix();
  Material front, back;
};

// How many normals preparing the objects computed, of each kind: only those the plan needs.
struct NormalsComputed {
  std::size_t face = 0, vertex = 0, corner = 0, exact = 0;  // computed, of each kind
  std::size_t file = 0;                                     // taken from the files' own (vertices or corners)
  std::size_t sharp_edges = 0;                              // found by the corner normals, every reason
  // What the views show (status, error, edge lines), summed over the objects; the vertex statuses whenever
  // the view computed them (status colours or edge lines):
  std::size_t fallback_vertices = 0, undefined_vertices = 0, isolated_vertices = 0, degenerate_faces = 0;
  std::size_t sharp_lines = 0, boundary_lines = 0, non_manifold_lines = 0;  // edges drawn, by EdgeLines' kinds
  double largest_error_degrees = 0;                                         // the error view's largest angle
  double error_scale_degrees = 0;                                           // the top of its colour scale
};

// Reads or tessellates every object, computes the normals the plan needs (face normals for flat shading; the
// surface's exact ones; or the scene's normals request, io/file_normals.h, which keeps a file's own normals)
// and fans polygons into triangles; adds the colours of the scene's colour view and its edge lines. Throws
// io::IoError for unreadable meshes, std::invalid_argument for an unknown weighting, surface or tessellation,
// and for an error view against a file's own normals where a file has none.
std::vector<DrawableObject> prepare_objects(const Scene& scene, const EffectPlan& plan,
                                            NormalsComputed* computed = nullptr);

enum class RenderPath { fixed_function, shader };

// One OSMesa context (a compatibility profile, GL 4.5 on llvmpipe) of a fixed size, reused by every frame:
// creating one costs 20-30 ms, more than a frame. Not thread-safe: OSMesa makes one context current per thread.
class OffscreenRenderer {
 public:
  OffscreenRenderer(int width, int height);  // throws std::runtime_error when OSMesa fails
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Renders one frame; the scene's camera size must be the renderer's (std::invalid_argument otherwise). The
  // fixed-function path refuses (std::invalid_argument) phong shading and the (v.r) specular, which GL's fixed
  // function does not have. Throws std::runtime_error when a shader fails to compile.
  Image render(const Scene& scene, const EffectPlan& plan, std::span<const DrawableObject> objects, RenderPath path);

 private:
  struct Context;
  std::unique_ptr<Context> context_;
};

// One frame in a renderer of its own, at camera.width x camera.height.
Image render(const Scene& scene, const EffectPlan& plan, std::span<const DrawableObject> objects, RenderPath path);

// The GLSL the shader path compiles for this plan (exposed so that tests can see what was generated).
std::string vertex_shader_source(const EffectPlan& plan);
std::string fragment_shader_source(const EffectPlan& plan);

}  // namespace normals::shading
