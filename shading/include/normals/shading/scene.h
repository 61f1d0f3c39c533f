// A scene for the classic local illumination model: camera, lights, materials, objects, shading options.
//
// Field meanings and defaults follow OpenGL's fixed function (glLight, glMaterial, glLightModel), so that a
// scene written from course notes renders the same: global ambient 0.2, light 0 white (diffuse and specular
// 1), other lights dark, material ambient 0.2, diffuse 0.8, specular 0, shininess 0. Colours are RGBA in
// [0, 1] (alpha is carried as GL carries it: the diffuse alpha), positions and directions in world units.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "normals/io/file_normals.h"
#include "normals/vec3.h"

namespace normals::shading {

// The request of a render: the file's own normals kept where it has them.
inline io::NormalsRequest render_normals_request() {
  io::NormalsRequest request;
  request.keep_existing = true;
  return request;
}

using Rgba = std::array<double, 4>;

// The largest image side, in pixels: at 16384 x 16384 the colour buffer alone takes 1 GiB.
constexpr int max_image_side = 16384;

// The largest coordinate of a scene drawn in its own units (camera, lights, translations, the objects where
// they are drawn) and the widest range of a transform's scale, [1 / max, max]: GL lights in float and squares
// distances and eye-space normals (which a model scale of s lengthens by 1 / s), so beyond these the lighting
// overflows (a sphere of radius 1e20 seen from 3e20 was lit by its ambient term alone). A mesh fitted to the
// unit sphere is placed in double first and needs neither.
constexpr double max_scene_coordinate = 1e15;

struct Camera {
  Vec3d eye{0, 0, 3};
  Vec3d target{0, 0, 0};
  Vec3d up{0, 1, 0};
  double fov_y_degrees = 45;      // vertical field of view, in (0, 180)
  int width = 512, height = 512;  // pixels, each in [1, max_image_side]
  double near = 0.1, far = 100;   // clip planes, 0 < near < far
};

enum class LightSpace { world, eye };  // eye: fixed to the camera (a headlight), as set under an identity modelview

struct Light {
  // w = 0: directional (towards the light), w = 1: positional. Unset: GL's initial (0, 0, 1, 0) in eye space, a
  // headlight, whatever `space` says (GL's initial state is in eye coordinates).
  std::optional<std::array<double, 4>> position;
  LightSpace space = LightSpace::world;  // of the position and spot direction the scene gives
  Rgba ambient{0, 0, 0, 1};
  Rgba diffuse{0, 0, 0, 1};             // light 0: (1, 1, 1, 1)
  Rgba specular{0, 0, 0, 1};            // light 0: (1, 1, 1, 1)
  std::optional<Vec3d> spot_direction;  // unset: GL's initial (0, 0, -1) in eye space
  double spot_exponent = 0;             // [0, 128]
  double spot_cutoff = 180;             // degrees, [0, 90] or 180 (no spot)
  double constant_attenuation = 1, linear_attenuation = 0, quadratic_attenuation = 0;  // >= 0
};
Light default_light(int index);  // GL's defaults: light 0 white, the others dark

// A light's position and spot direction with GL's defaults filled in, and the space each is in.
std::array<double, 4> light_position(const Light& light);
Vec3d light_spot_direction(const Light& light);
LightSpace position_space(const Light& light);
LightSpace spot_direction_space(const Light& light);

struct Material {
  Rgba ambient{0.2, 0.2, 0.2, 1};
  Rgba diffuse{0.8, 0.8, 0.8, 1};
  Rgba specular{0, 0, 0, 1};
  Rgba emission{0, 0, 0, 1};
  double shininess = 0;  // [0, 128]
};

enum class ShadingMode { flat, gouraud, phong };  // face normals; lit per vertex; normals interpolated, lit per pixel
// What the colour of a surface shows, lit or (all but `lit`) unlit and drawn by the fixed function:
enum class ColorMode {
  lit,         // the lighting
  normals,     // 0.5 n + 0.5, n the unit world-space normal (x red, y green, z blue: the usual normal-map colours)
  status,      // each vertex's status (status_color), shaded by a headlight so the shape shows; degenerate faces
               // and every vertex that is not ok marked with a point
  error,       // the angle between the normals and the reference's, error_color from 0 to the error scale
  confidence,  // each vertex's estimated error of the computed normals (normal_errors.h), error_color from 0
               // to the error scale
};
// The marks of the status view.
std::array<float, 4> status_color(NormalStatus status);
inline constexpr std::array<float, 4> degenerate_face_color{0.1f, 0.75f, 0.95f, 1};

// Which edges (corner_normals.h's classification under the scene's normals request) are drawn as lines.
struct EdgeLines {
  bool sharp = false;         // crease, smoothing group, marked, inconsistently oriented
  bool boundary = false;      // one face side
  bool non_manifold = false;  // more than two face sides
  bool any() const { return sharp || boundary || non_manifold; }
  bool drawn(EdgeKind kind) const {
    return kind == EdgeKind::boundary ? boundary : kind == EdgeKind::non_manifold ? non_manifold : sharp;
  }
};
std::array<float, 4> edge_color(EdgeKind kind);

// What the error view compares with.
struct ErrorReference {
  std::optional<Weighting> method;  // the same request with this method; none: each file's own normals
  double scale_degrees = 0;         // the top of the colour scale; 0: the largest error of the scene
};

enum class SpecularModel { phong, blinn };  // (v.r)^s as the course notes write it; (n.h)^s as GL computes it

// Column-major 4x4, as OpenGL takes it.
using Matrix4 = std::array<double, 16>;
Matrix4 identity_matrix();
Matrix4 multiply(const Matrix4& a, const Matrix4& b);  // a * b

struct Transform {
  Vec3d translate{0, 0, 0};
  Vec3d rotate_axis{0, 0, 1};
  double rotate_degrees = 0;
  Vec3d scale{1, 1, 1};    // non-uniform allowed; no component zero
  Matrix4 matrix() const;  // translate * rotate * scale
};

// What an object is: a mesh file, or an analytic surface tessellated here (its exact normals available).
struct ObjectSource {
  std::shared_ptr<const io::MeshFile> mesh;  // a file already read (preview draws one several times); or
  std::string mesh_path;  // a mesh file (any format read_mesh_file reads); or, when empty, the surface below
  std::string surface = "sphere";
  std::vector<std::pair<std::string, double>> parameters;
  std::string tessellation = "uv";
  int resolution = 32;
};

struct SceneObject {
  ObjectSource source;
  Transform transform;
  Material front, back;
  bool fit_to_unit_sphere = false;  // scale and centre the geometry into the unit sphere before the transform
};

struct Scene {
  Camera camera;
  Rgba global_ambient{0.2, 0.2, 0.2, 1};
  std::vector<Light> lights{default_light(0)};  // at most 8, as GL guarantees
  std::vector<SceneObject> objects;
  ShadingMode shading = ShadingMode::gouraud;
  SpecularModel specular_model = SpecularModel::blinn;
  bool local_viewer = false;
  bool two_sided = false;
  bool separate_specular = false;
  // The normals of gouraud and phong shading, as every command takes them (normals/io/file_normals.h): by
  // default a mesh file's own normals where it has them (as every viewer shows them), the rest computed by the
  // request's method, crease and sharp-edge sources (the file's smoothing groups among them).
  io::NormalsRequest normals = render_normals_request();
  bool exact_normals = false;  // analytic surfaces: their exact normals instead of computed ones
  ColorMode color = ColorMode::lit;
  ErrorReference error_reference;  // ColorMode::error only
  EdgeLines edges;                 // none by default
  Rgba background{0, 0, 0, 1};
};

// Where a preview looks from: azimuth about +y from the front (+z), elevation above the xz plane, in degrees.
struct ViewAngles {
  double azimuth_degrees = 45;
  double elevation_degrees = 35.264389682754654;  // atan(1 / sqrt 2): isometric, a cube's outline a hexagon
};

// "front", "back", "left", "right", "top", "bottom", "iso" (the default), or "AZ,EL" in degrees (elevation in
// [-90, 90]); nullopt for anything else.
std::optional<ViewAngles> parse_view(std::string_view text);
inline constexpr const char* view_names = "front, back, left, right, top, bottom, iso, or AZ,EL in degrees";

// Looks at the unit sphere (where fit_to_unit_sphere puts a mesh) from `view`, near enough that the sphere
// fills `fill` of the image's smaller side; lights whose position is given in world space turn with the
// view, so that they stand where they stood relative to the front view (the lit side keeps facing the camera).
void look_from(Scene& scene, const ViewAngles& view, double fill = 0.95);

// The course notes' material: ambient 0.2, diffuse (1, 0.8, 0), specular 1, shininess 100.
Material notes_material();

// The course notes' example: light 0 at (1, 2, 3, 1) with white diffuse and specular, material ambient 0.2,
// diffuse (1, 0.8, 0), specular 1, shininess 100, global ambient 0.2; the camera at (0, 0, 3) looking at the
// origin. Objects are the caller's.
Scene notes_example_scene();

}  // namespace normals::shading
