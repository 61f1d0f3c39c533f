// From scene objects to drawable triangles with the normals the plan needs, the colours of the scene's colour
// view and its edge lines, and nothing more.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "normals/angular_error.h"
#include "normals/face_normals.h"
#include "normals/io/file_normals.h"
#include "normals/io/mesh_file.h"
#include "normals/shading/lighting.h"
#include "normals/shading/render.h"
#include "normals/shading/sheet.h"
#include "normals/surfaces/tessellate.h"

namespace normals::shading {
namespace {

using Colour = std::array<float, 4>;

struct Geometry {
  std::shared_ptr<const io::MeshFile> file;           // a mesh file as read, or the surface's tessellation
  std::optional<surfaces::TessellatedSurface> exact;  // analytic surfaces only
};

// threads: the render's request's, for the readers that parse in parts.
Geometry load(const ObjectSource& source, int threads) {
  if (source.mesh) return {source.mesh, std::nullopt};
  if (!source.mesh_path.empty())
    return {std::make_shared<const io::MeshFile>(io::read_mesh_file(source.mesh_path, std::nullopt, {}, threads)),
            std::nullopt};
  const auto surface = surfaces::make_surface(source.surface, source.parameters);
  const auto kind = surfaces::parse_tessellation(source.tessellation);
  if (!kind) throw std::invalid_argument("unknown tessellation '" + source.tessellation + "'");
  surfaces::TessellatedSurface t = surfaces::tessellate(*surface, {.kind = *kind, .resolution = source.resolution});
  auto file = std::make_shared<const io::MeshFile>(io::make_mesh_file(t.mesh, io::FileFormat::ply));
  return {std::move(file), std::move(t)};
}

void count_request(const io::NormalsRequest& request, const PolygonMesh& mesh, const io::FileNormalsReport& r,
                   NormalsComputed& counts) {
  if (request.keep_existing)
    (r.kept_per_corner ? counts.corner : counts.vertex) += r.computed;
  else
    (r.per_corner ? counts.corner : counts.vertex) += r.per_corner ? mesh.corner_count() : mesh.vertex_count();
  counts.file += r.kept;
  counts.sharp_edges += r.per_corner ? r.corners.sharp_edges : 0;
}

// The scene's request, with the details the view shows.
io::NormalsRequest view_request(const Scene& scene) {
  io::NormalsRequest request = scene.normals;
  request.details = scene.color == ColorMode::status || scene.edges.any();
  request.estimate_errors = scene.color == ColorMode::confidence;
  // The error, or the estimate, of the computed normals.
  if (scene.color == ColorMode::error || scene.color == ColorMode::confidence) request.keep_existing = false;
  return request;
}

// One normal per corner, from whichever source the plan calls for.
std::vector<Vec3d> normals_per_corner(const EffectPlan& plan, const Geometry& g, const io::FileNormals& requested,
                                      const std::string& name, NormalsComputed& counts) {
  const PolygonMesh& mesh = g.file->mesh();
  if (plan.normals == NormalSource::exact) {
    if (!g.exact) throw std::invalid_argument("weighting 'exact' needs an analytic surface, not the mesh " + name);
    counts.exact += mesh.corner_count();
    return g.exact->corner_normals;
  }
  if (plan.normals != NormalSource::face) return io::per_corner_values(mesh, requested.normals);
  std::vector<Vec3d> face_normals(mesh.face_count());
  per_face_normals(view(mesh), std::span(face_normals));
  counts.face += face_normals.size();
  std::vector<Vec3d> corners(mesh.corner_count());
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) corners[c] = face_normals[f];
  return corners;
}

// Per corner, the angle in degrees between the computed normals and the reference's; -1 where either is zero
// or not finite.
std::vector<float> corner_errors(const Scene& scene, const io::MeshFile& file, const io::FileNormals& computed,
                                 const std::string& name) {
  const PolygonMesh& mesh = file.mesh();
  std::vector<Vec3d> reference;
  if (scene.error_reference.method) {
    io::NormalsRequest request = scene.normals;
    request.method = *scene.error_reference.method;
    request.keep_existing = false;
    reference = io::per_corner_values(mesh, io::compute_file_normals(file, request).normals);
  } else {
    const std::optional<io::NormalsAttribute> own = io::file_normals(file);
    if (!own) throw std::invalid_argument(name + " has no normals of its own to compare with: name a method instead");
    reference = io::per_corner_values(mesh, *own);
  }
  const std::vector<Vec3d> normals = io::per_corner_values(mesh, computed.normals);
  std::vector<float> error(mesh.corner_count());
  for (std::size_t c = 0; c < error.size(); ++c) {
    // A file's own normal may be NaN (PLY, OBJ: taken as missing): no angle, like a zero one.
    const bool measurable = normals[c] != Vec3d{} && reference[c] != Vec3d{} && is_finite(reference[c]);
    error[c] = measurable ? static_cast<float>(angle_degrees(normals[c], reference[c])) : -1.0f;
  }
  return error;
}

Vec3f to_float(Vec3d v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

// Where a vertex is drawn: (p - centre) / radius, in double, so that a mesh fitted to the unit sphere reaches
// GL's float pipeline near unit size whatever its own (a model matrix scaling by 1e-20 had Mesa square eye
// normals of 1e20, past float's range: a black image; a radius of 1e-308 made the scale infinite). The
// identity (centre 0, radius 1) for an object drawn in the scene's units.
struct Placement {
  Vec3d centre{};
  double radius = 1;
  Vec3f operator()(Vec3d p) const {
    return {static_cast<float>((p.x - centre.x) / radius), static_cast<float>((p.y - centre.y) / radius),
            static_cast<float>((p.z - centre.z) / radius)};
  }
};

// Centre of the bounding box and the radius of the sphere about it holding every vertex.
Placement unit_sphere_placement(const PolygonMesh& mesh) {
  const BoundingBox box = bounding_box(mesh.positions);
  if (box.empty()) return {};
  const Vec3d centre = 0.5 * box.low + 0.5 * box.high;  // halves: the sum may overflow
  double radius = 0;
  for (const Vec3d& p : mesh.positions) radius = std::max(radius, length(p - centre));
  if (!(radius > 0) || !std::isfinite(radius)) return {centre, 1};  // a single point, or beyond the double range
  return {centre, radius};
}

// 0.5 n + 0.5 of the unit world-space normal (the model matrix's inverse transpose applied); a zero normal is
// mid-grey, the colour of n = 0.
Colour normal_colour(const Matrix4& model, Vec3d n) {
  const Vec3d w = normalized_or_zero(transform_normal(model, n));
  return {static_cast<float>(0.5 * w.x + 0.5), static_cast<float>(0.5 * w.y + 0.5), static_cast<float>(0.5 * w.z + 0.5),
          1.0f};
}

// The status colour darkened by how far the eye-space normal turns from the viewer: a headlight, so that the
// shape shows without lighting the colours into something else. A zero normal gets the darkest.
Colour status_shade(const Matrix4& model_view, Vec3d n, NormalStatus status) {
  const double facing = std::abs(normalized_or_zero(transform_normal(model_view, n)).z);
  const float shade = static_cast<float>(0.35 + 0.65 * facing);
  const Colour c = status_color(status);
  return {c[0] * shade, c[1] * shade, c[2] * shade, 1};
}

Colour heat_colour(float error, double scale) {
  if (error < 0) return {0.5f, 0.5f, 0.5f, 1};  // no angle to show
  const auto c = error_color(scale > 0 ? error / scale : 0);
  return {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]), 1};
}

// A drawn vertex per distinct (vertex, normal, colour): shared across faces for vertex normals, split at
// creases, per face for flat shading, and wherever the colour view's colour differs. The corners of each
// vertex are compared with the few drawn vertices made for it so far (no hash table: a million-triangle
// preview spent most of its time in one).
void add_triangles(const PolygonMesh& mesh, const Placement& placement, std::span<const Vec3d> corner_normals,
                   std::span<const Colour> colours, DrawableObject& d) {
  const std::size_t vertices = mesh.vertex_count(), corners = mesh.corner_count();
  std::vector<Index> offsets(vertices + 1, 0);
  for (const Index v : mesh.face_indices) ++offsets[v + 1];
  for (std::size_t v = 0; v < vertices; ++v) offsets[v + 1] += offsets[v];
  std::vector<Index> corners_of(corners);
  {
    std::vector<Index> next(offsets.begin(), offsets.end() - 1);
    for (std::size_t c = 0; c < corners; ++c) corners_of[next[mesh.face_indices[c]]++] = static_cast<Index>(c);
  }
  constexpr std::size_t max_compared = 32;
  std::vector<std::uint32_t> drawn(corners);
  d.positions.reserve(vertices);
  d.normals.reserve(vertices);
  for (std::size_t v = 0; v < vertices; ++v) {
    const std::size_t first_drawn = d.positions.size();
    for (Index i = offsets[v]; i < offsets[v + 1]; ++i) {
      const Index c = corners_of[i];
      const Vec3f n = to_float(corner_normals[c]);
      // Past a few fans (flat shading around a vertex of a thousand faces) sharing is not worth a quadratic
      // search: the corner gets a drawn vertex of its own, which draws the same.
      std::size_t k = d.positions.size() - first_drawn > max_compared ? d.positions.size() : first_drawn;
      while (k < d.positions.size() && !(d.normals[k] == n && (colours.empty() || d.colors[k] == colours[c]))) ++k;
      if (k == d.positions.size()) {
        d.positions.push_back(placement(mesh.positions[v]));
        d.normals.push_back(n);
        if (!colours.empty()) d.colors.push_back(colours[c]);
      }
      drawn[c] = static_cast<std::uint32_t>(k);
    }
  }
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const Index first = mesh.face_offsets[f];
    for (Index k = first + 1; k + 1 < mesh.face_offsets[f + 1]; ++k)
      for (const Index c : {first, k, k + 1}) d.triangles.push_back(drawn[c]);
  }
}

void add_line(DrawableObject& d, Vec3f a, Vec3f b, Colour colour) {
  d.line_points.push_back(a);
  d.line_points.push_back(b);
  d.line_colors.insert(d.line_colors.end(), 2, colour);
}

void add_edge_lines(const Scene& scene, const PolygonMesh& mesh, const Placement& placement,
                    const io::FileNormalsDetails& details, DrawableObject& d, NormalsComputed& counts) {
  for (const ClassifiedEdge& e : details.edges) {
    if (!scene.edges.drawn(e.kind)) continue;
    add_line(d, placement(mesh.positions[e.a]), placement(mesh.positions[e.b]), edge_color(e.kind));
    ++(e.kind == EdgeKind::boundary       ? counts.boundary_lines
       : e.kind == EdgeKind::non_manifold ? counts.non_manifold_lines
                                          : counts.sharp_lines);
  }
}

// The status view's marks: every vertex that is not ok, and each degenerate face (its outline, which is all
// of it that can show, and a point at its centre for one collapsed to a point).
void add_status_marks(const PolygonMesh& mesh, const Placement& placement, const io::FileNormalsDetails& details,
                      DrawableObject& d, NormalsComputed& counts) {
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const NormalStatus s = details.vertex_status[v];
    if (s == NormalStatus::ok) continue;
    d.mark_points.push_back(placement(mesh.positions[v]));
    d.mark_colors.push_back(status_color(s));
  }
  std::vector<Vec3d> face_normals(mesh.face_count());
  per_face_normals(view(mesh), std::span(face_normals));
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    if (face_normals[f] != Vec3d{}) continue;
    ++counts.degenerate_faces;
    const Index first = mesh.face_offsets[f], end = mesh.face_offsets[f + 1];
    Vec3d centre{};
    for (Index c = first; c < end; ++c) {
      const Index next = c + 1 == end ? first : c + 1;
      add_line(d, placement(mesh.positions[mesh.face_indices[c]]), placement(mesh.positions[mesh.face_indices[next]]),
               degenerate_face_color);
      centre = centre + (1.0 / (end - first)) * mesh.positions[mesh.face_indices[c]];
    }
    d.mark_points.push_back(placement(centre));
    d.mark_colors.push_back(degenerate_face_color);
  }
}

// An object drawn in the scene's units must lie within max_scene_coordinate there, where GL lights it in
// float (the scene file bounds the camera, the lights and the transforms; this, what a mesh brings).
void check_in_scene_range(const Matrix4& model, const PolygonMesh& mesh, const SceneObject& object) {
  const BoundingBox box = bounding_box(mesh.positions);
  if (box.empty()) return;
  double reach = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3d p{corner & 1 ? box.high.x : box.low.x, corner & 2 ? box.high.y : box.low.y,
                  corner & 4 ? box.high.z : box.low.z};
    reach = std::max(reach, max_abs_component(transform_point(model, p)));
  }
  if (reach <= max_scene_coordinate) return;
  const std::string name =
      object.source.mesh_path.empty() ? "the surface " + object.source.surface : object.source.mesh_path;
  char where[32];
  std::snprintf(where, sizeof where, "%.3g", reach);
  throw std::invalid_argument(name + ": drawn in the scene's units it reaches " + where +
                              ", beyond the 1e+-15 GL's float lighting can square: scale it in its transform, "
                              "or fit it to the unit sphere (fit_to_unit_sphere)");
}

// What one object needs between reading it and drawing it.
struct PreparedObject {
  Geometry geometry;
  Placement placement;
  std::vector<Vec3d> corner_normals;
  std::vector<Colour> corner_colours;  // the colour view's, per corner; the error view's come from:
  std::vector<float> corner_error;     // the error view's angles, per corner, coloured once the scale is known
  DrawableObject drawable;             // everything but the triangles
};

PreparedObject prepare_object(const Scene& scene, const EffectPlan& plan, const SceneObject& object,
                              NormalsComputed& counts) {
  PreparedObject p{load(object.source, scene.normals.threads), {}, {}, {}, {}, {}};
  const io::MeshFile& file = *p.geometry.file;
  const PolygonMesh& mesh = file.mesh();
  const std::string& name = object.source.mesh_path;
  // The request's normals when the plan draws them or a view shows them: computed once for both.
  const bool face_or_exact = plan.normals == NormalSource::face || plan.normals == NormalSource::exact;
  const bool view_needs = scene.color == ColorMode::status || scene.color == ColorMode::error ||
                          scene.color == ColorMode::confidence || scene.edges.any();
  io::FileNormals requested;
  if (!face_or_exact || view_needs) {
    const io::NormalsRequest request = view_request(scene);
    requested = io::compute_file_normals(file, request);
    if (!face_or_exact) count_request(request, mesh, requested.report, counts);
  }
  p.corner_normals = normals_per_corner(plan, p.geometry, requested, name, counts);

  DrawableObject& d = p.drawable;
  d.model = object.transform.matrix();
  if (object.fit_to_unit_sphere)
    p.placement = unit_sphere_placement(mesh);
  else
    check_in_scene_range(d.model, mesh, object);
  d.front = object.front;
  d.back = object.back;
  for (const NormalStatus s : requested.details.vertex_status) {  // whenever the details were computed
    counts.fallback_vertices += s == NormalStatus::fallback;
    counts.undefined_vertices += s == NormalStatus::undefined;
    counts.isolated_vertices += s == NormalStatus::isolated;
  }
  // Marks first: where a degenerate face's outline lies on a listed edge, the first line drawn shows.
  if (scene.color == ColorMode::status) add_status_marks(mesh, p.placement, requested.details, d, counts);
  if (scene.edges.any()) add_edge_lines(scene, mesh, p.placement, requested.details, d, counts);
  if (scene.color == ColorMode::error) {
    p.corner_error = corner_errors(scene, file, requested, name);
    for (const float e : p.corner_error)
      counts.largest_error_degrees = std::max<double>(counts.largest_error_degrees, e);
  }
  if (scene.color == ColorMode::confidence) {
    for (std::size_t c = 0; c < mesh.corner_count(); ++c)
      p.corner_error.push_back(requested.vertex_errors[mesh.face_indices[c]]);
    for (const float e : p.corner_error)
      counts.largest_error_degrees = std::max<double>(counts.largest_error_degrees, e);
  }
  if (scene.color == ColorMode::normals)
    for (const Vec3d& n : p.corner_normals) p.corner_colours.push_back(normal_colour(d.model, n));
  if (scene.color == ColorMode::status) {
    const Matrix4 model_view = multiply(view_matrix(scene.camera), d.model);
    for (std::size_t c = 0; c < mesh.corner_count(); ++c)
      p.corner_colours.push_back(
          status_shade(model_view, p.corner_normals[c], requested.details.vertex_status[mesh.face_indices[c]]));
  }
  p.geometry.exact.reset();  // its normals are copied; the tessellation is not needed to draw
  return p;
}

}  // namespace

std::array<float, 4> status_color(NormalStatus status) {
  switch (status) {
    case NormalStatus::ok: return {0.8f, 0.8f, 0.8f, 1};
    case NormalStatus::fallback: return {1.0f, 0.55f, 0.0f, 1};
    case NormalStatus::undefined: return {0.9f, 0.1f, 0.1f, 1};
    case NormalStatus::isolated: return {0.85f, 0.2f, 0.85f, 1};
  }
  return {0, 0, 0, 1};
}

std::array<float, 4> edge_color(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::boundary: return {0.15f, 0.35f, 1.0f, 1};
    case EdgeKind::non_manifold: return {0.9f, 0.1f, 0.9f, 1};
    default:  // every reason an edge is sharp
      return {1.0f, 0.25f, 0.1f, 1};
  }
}

std::vector<DrawableObject> prepare_objects(const Scene& scene, const EffectPlan& plan, NormalsComputed* computed) {
  NormalsComputed counts;
  std::vector<PreparedObject> prepared;
  for (const SceneObject& object : scene.objects) prepared.push_back(prepare_object(scene, plan, object, counts));
  // The error view's scale is the whole scene's, so that one colour bar reads every object.
  counts.error_scale_degrees =
      scene.error_reference.scale_degrees > 0 ? scene.error_reference.scale_degrees : counts.largest_error_degrees;
  std::vector<DrawableObject> objects;
  for (PreparedObject& p : prepared) {
    const PolygonMesh& mesh = p.geometry.file->mesh();
    for (const float e : p.corner_error) p.corner_colours.push_back(heat_colour(e, counts.error_scale_degrees));
    add_triangles(mesh, p.placement, p.corner_normals, p.corner_colours, p.drawable);
    objects.push_back(std::move(p.drawable));
  }
  if (computed) *computed = counts;
  return objects;
}

}  // namespace normals::shading
