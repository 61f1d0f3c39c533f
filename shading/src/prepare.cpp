// From scene objects to drawable triangles with the normals the plan needs, and nothing more.
#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "normals/face_normals.h"
#include "normals/io/file_normals.h"
#include "normals/io/mesh_file.h"
#include "normals/shading/lighting.h"
#include "normals/shading/render.h"
#include "normals/surfaces/tessellate.h"

namespace normals::shading {
namespace {

struct Geometry {
  io::MeshFile file;                                  // a mesh file as read, or the surface's tessellation
  std::optional<surfaces::TessellatedSurface> exact;  // analytic surfaces only
};

Geometry load(const ObjectSource& source) {
  if (!source.mesh_path.empty()) return {io::read_mesh_file(source.mesh_path), std::nullopt};
  const auto surface = surfaces::make_surface(source.surface, source.parameters);
  const auto kind = surfaces::parse_tessellation(source.tessellation);
  if (!kind) throw std::invalid_argument("unknown tessellation '" + source.tessellation + "'");
  surfaces::TessellatedSurface t = surfaces::tessellate(*surface, {.kind = *kind, .resolution = source.resolution});
  io::MeshFile file = io::make_mesh_file(t.mesh, io::FileFormat::ply);
  return {std::move(file), std::move(t)};
}

// One normal per corner, from whichever source the plan calls for.
std::vector<Vec3d> normals_per_corner(const Scene& scene, const EffectPlan& plan, const Geometry& g,
                                      const std::string& name, NormalsComputed& counts) {
  const PolygonMesh& mesh = g.file.mesh();
  std::vector<Vec3d> corners(mesh.corner_count());
  if (plan.normals == NormalSource::face) {
    std::vector<Vec3d> face_normals(mesh.face_count());
    per_face_normals(view(mesh), std::span(face_normals));
    counts.face += face_normals.size();
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
      for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) corners[c] = face_normals[f];
  } else if (plan.normals == NormalSource::exact) {
    if (!g.exact) throw std::invalid_argument("weighting 'exact' needs an analytic surface, not the mesh " + name);
    corners = g.exact->corner_normals;
    counts.exact += corners.size();
  } else {
    const io::FileNormals normals = io::compute_file_normals(g.file, scene.normals);
    const io::NormalsAttribute& n = normals.normals;
    for (std::size_t c = 0; c < mesh.corner_count(); ++c)
      corners[c] = n.values[n.per_corner() ? n.corner_values[c] : mesh.face_indices[c]];
    const io::FileNormalsReport& r = normals.report;
    if (scene.normals.keep_existing)
      (r.kept_per_corner ? counts.corner : counts.vertex) += r.computed;
    else
      (r.per_corner ? counts.corner : counts.vertex) += r.per_corner ? mesh.corner_count() : mesh.vertex_count();
    counts.file += r.kept;
    counts.sharp_edges += r.per_corner ? r.corners.sharp_edges : 0;
  }
  return corners;
}

// Centre of the bounding box and the radius of the sphere about it holding every vertex.
Matrix4 unit_sphere_fit(const PolygonMesh& mesh) {
  if (mesh.positions.empty()) return identity_matrix();
  Vec3d low = mesh.positions[0], high = low;
  for (const Vec3d& p : mesh.positions)
    for (int i = 0; i < 3; ++i) {
      low[i] = std::min(low[i], p[i]);
      high[i] = std::max(high[i], p[i]);
    }
  const Vec3d centre = 0.5 * (low + high);
  double radius = 0;
  for (const Vec3d& p : mesh.positions) radius = std::max(radius, length(p - centre));
  const double s = radius > 0 ? 1 / radius : 1;
  Matrix4 m = identity_matrix();
  m[0] = m[5] = m[10] = s;
  m[12] = -s * centre.x;
  m[13] = -s * centre.y;
  m[14] = -s * centre.z;
  return m;
}

struct Corner {
  Index vertex;
  std::uint32_t nx, ny, nz;
  bool operator==(const Corner&) const = default;
};
struct CornerHash {
  std::size_t operator()(const Corner& c) const {
    return (std::size_t{c.vertex} * 0x9E3779B97F4A7C15ull) ^ (std::size_t{c.nx} * 0xC2B2AE3D27D4EB4Full) ^
           (std::size_t{c.ny} << 21) ^ c.nz;
  }
};

Vec3f to_float(Vec3d v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

// 0.5 n + 0.5 of the unit world-space normal (the model matrix's inverse transpose applied); a zero normal is
// mid-grey, the colour of n = 0.
std::array<float, 4> normal_colour(const Matrix4& model, Vec3d n) {
  const Vec3d w = normalized_or_zero(transform_normal(model, n));
  return {static_cast<float>(0.5 * w.x + 0.5), static_cast<float>(0.5 * w.y + 0.5), static_cast<float>(0.5 * w.z + 0.5),
          1.0f};
}

}  // namespace

std::vector<DrawableObject> prepare_objects(const Scene& scene, const EffectPlan& plan, NormalsComputed* computed) {
  NormalsComputed counts;
  std::vector<DrawableObject> objects;
  for (const SceneObject& object : scene.objects) {
    const Geometry g = load(object.source);
    const PolygonMesh& mesh = g.file.mesh();
    const std::vector<Vec3d> corner_normals = normals_per_corner(scene, plan, g, object.source.mesh_path, counts);

    DrawableObject d;
    d.model = object.fit_to_unit_sphere ? multiply(object.transform.matrix(), unit_sphere_fit(mesh))
                                        : object.transform.matrix();
    d.front = object.front;
    d.back = object.back;
    // A drawn vertex per distinct (vertex, normal): shared across faces for vertex normals, split at creases
    // and per face for flat shading.
    std::unordered_map<Corner, std::uint32_t, CornerHash> drawn;
    const auto drawn_vertex = [&](Index c) {
      const Vec3f n = to_float(corner_normals[c]);
      const Corner key{mesh.face_indices[c], std::bit_cast<std::uint32_t>(n.x), std::bit_cast<std::uint32_t>(n.y),
                       std::bit_cast<std::uint32_t>(n.z)};
      const auto [it, added] = drawn.try_emplace(key, static_cast<std::uint32_t>(d.positions.size()));
      if (added) {
        d.positions.push_back(to_float(mesh.positions[key.vertex]));
        d.normals.push_back(n);
        if (scene.color == ColorMode::normals) d.colors.push_back(normal_colour(d.model, corner_normals[c]));
      }
      return it->second;
    };
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
      const Index first = mesh.face_offsets[f];
      for (Index k = first + 1; k + 1 < mesh.face_offsets[f + 1]; ++k)
        for (const Index c : {first, k, k + 1}) d.triangles.push_back(drawn_vertex(c));
    }
    objects.push_back(std::move(d));
  }
  if (computed) *computed = counts;
  return objects;
}

}  // namespace normals::shading
