#include "normals/surfaces/tessellate.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace normals::surfaces {
namespace {

// Welds vertices by exact position and keeps the exact normal of every corner.
class MeshBuilder {
 public:
  Index vertex(Vec3d p) {
    const Key key{bits(p.x), bits(p.y), bits(p.z)};
    const auto [it, added] = index_.try_emplace(key, static_cast<Index>(result_.mesh.positions.size()));
    if (added) result_.mesh.positions.push_back(p);
    return it->second;
  }

  // Drops a triangle that welding collapsed; turns the others to face along their exact normals.
  void triangle(std::array<Index, 3> v, std::array<Vec3d, 3> n) {
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) return;
    const auto& p = result_.mesh.positions;
    if (dot(cross(p[v[1]] - p[v[0]], p[v[2]] - p[v[0]]), n[0] + n[1] + n[2]) < 0) {
      std::swap(v[1], v[2]);
      std::swap(n[1], n[2]);
    }
    result_.mesh.add_face({v[0], v[1], v[2]});
    result_.corner_normals.insert(result_.corner_normals.end(), n.begin(), n.end());
  }

  // A vertex's exact normal is defined when all its corners agree (to rounding: 1e-9 rad).
  TessellatedSurface finish() && {
    PolygonMesh& mesh = result_.mesh;
    result_.vertex_normals.assign(mesh.vertex_count(), Vec3d{});
    std::vector<std::uint8_t> state(mesh.vertex_count(), 0);  // 0 unseen, 1 defined, 2 undefined
    for (std::size_t c = 0; c < mesh.corner_count(); ++c) {
      const Index v = mesh.face_indices[c];
      const Vec3d n = result_.corner_normals[c];
      if (state[v] == 0) {
        state[v] = 1;
        result_.vertex_normals[v] = n;
      } else if (state[v] == 1 && length(cross(result_.vertex_normals[v], n)) > 1e-9) {
        state[v] = 2;
      }
    }
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      if (state[v] == 1) continue;
      result_.vertex_normals[v] = {};
      ++result_.undefined_vertices;
    }
    return std::move(result_);
  }

 private:
  static std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x + 0.0); }  // -0 welds with +0
  struct Key {
    std::uint64_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      return k.x * 0x9E3779B97F4A7C15ull ^ (k.y + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full ^ (k.z >> 7);
    }
  };
  std::unordered_map<Key, Index, KeyHash> index_;
  TessellatedSurface result_;
};

// A uniform value in [0, 1) from a key (SplitMix64): jitter that depends on the grid point, not on the order
// the points are visited, so the two sides of a periodic seam agree.
double hashed_uniform(std::uint64_t key) {
  std::uint64_t z = key + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1p-53;
}

int segments(double share, int resolution, bool periodic) {
  const int n = static_cast<int>(std::lround(share * resolution));
  return std::max(n, periodic ? 3 : 1);
}

void tessellate_patch(const ParametricSurface& surface, int patch, const TessellationOptions& options,
                      MeshBuilder& builder) {
  const PatchShape& shape = surface.patches()[patch];
  const int nu = segments(shape.u_share, options.resolution, shape.periodic_u);
  const int nv = segments(shape.v_share, options.resolution, shape.periodic_v);
  const bool irregular = options.kind == Tessellation::irregular;
  const std::uint64_t seed = options.seed * 0x100000001B3ull + static_cast<std::uint64_t>(patch) * 0x9E37ull;

  struct GridPoint {
    Index vertex;
    Vec3d normal;
  };
  std::vector<GridPoint> grid(static_cast<std::size_t>(nu + 1) * (nv + 1));
  const auto at = [&](int i, int j) -> GridPoint& { return grid[static_cast<std::size_t>(j) * (nu + 1) + i]; };
  for (int j = 0; j <= nv; ++j) {
    for (int i = 0; i <= nu; ++i) {
      // A periodic index wraps before anything is computed from it, so seam points are bit-identical.
      const int wi = shape.periodic_u ? i % nu : i;
      const int wj = shape.periodic_v ? j % nv : j;
      double u = static_cast<double>(wi) / nu, v = static_cast<double>(wj) / nv;
      const bool interior = (shape.periodic_u || (i > 0 && i < nu)) && (shape.periodic_v || (j > 0 && j < nv));
      if (irregular && interior) {
        const std::uint64_t key = seed ^ (static_cast<std::uint64_t>(wi) << 32 | static_cast<std::uint64_t>(wj));
        u += options.jitter * (2 * hashed_uniform(key) - 1) / nu;
        v += options.jitter * (2 * hashed_uniform(key ^ 0xA5A5A5A5A5A5A5A5ull) - 1) / nv;
      }
      const SurfacePoint point = surface.evaluate(patch, u, v);
      at(i, j) = {builder.vertex(point.position), point.normal};
    }
  }

  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      std::array<GridPoint, 4> q{at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
      // On a collapsed edge the point's normal depends on the direction of approach (a cone's apex): take
      // the one at the middle of the cell's side, the limit from inside this face.
      const double mid_u = (i + 0.5) / nu;
      if (j == 0 && shape.collapsed_v0) q[0].normal = q[1].normal = surface.evaluate(patch, mid_u, 0).normal;
      if (j + 1 == nv && shape.collapsed_v1) q[2].normal = q[3].normal = surface.evaluate(patch, mid_u, 1).normal;
      const bool other_diagonal =
          irregular && hashed_uniform(seed ^ 0x5bd1e995ull ^ (static_cast<std::uint64_t>(i) << 32 | j)) < 0.5;
      const auto tri = [&](int a, int b, int c) {
        builder.triangle({q[a].vertex, q[b].vertex, q[c].vertex}, {q[a].normal, q[b].normal, q[c].normal});
      };
      if (other_diagonal) {
        tri(0, 1, 3);
        tri(1, 2, 3);
      } else {
        tri(0, 1, 2);
        tri(0, 2, 3);
      }
    }
  }
}

void tessellate_icosphere(const ParametricSurface& surface, int frequency, MeshBuilder& builder) {
  const double phi = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3d> corners;
  for (const double a : {-1.0, 1.0})
    for (const double b : {-phi, phi}) {
      corners.push_back({0, a, b});
      corners.push_back({a, b, 0});
      corners.push_back({b, 0, a});
    }
  // The 20 faces are the triples of mutually adjacent corners (edge length 2).
  const auto adjacent = [&](int a, int b) {
    return std::fabs(dot(corners[a] - corners[b], corners[a] - corners[b]) - 4) < 1e-9;
  };
  const int f = frequency;
  for (int a = 0; a < 12; ++a)
    for (int b = a + 1; b < 12; ++b)
      for (int c = b + 1; c < 12; ++c) {
        if (!adjacent(a, b) || !adjacent(b, c) || !adjacent(a, c)) continue;
        // Points i A + j B + k C (i + j + k = f), summed in the order of the corner indices so that a point on
        // an edge comes out bit-identical from both faces.
        std::vector<SurfacePoint> points;
        std::vector<Index> ids;
        const auto id = [&](int i, int j) { return static_cast<std::size_t>(i) * (f + 1) + j; };
        points.resize(static_cast<std::size_t>(f + 1) * (f + 1));
        ids.resize(points.size());
        for (int i = 0; i <= f; ++i)
          for (int j = 0; i + j <= f; ++j) {
            Vec3d p = static_cast<double>(i) * corners[a];
            p += static_cast<double>(j) * corners[b];
            p += static_cast<double>(f - i - j) * corners[c];
            points[id(i, j)] = surface.sphere_point(normalized_or_zero(p));
            ids[id(i, j)] = builder.vertex(points[id(i, j)].position);
          }
        const auto tri = [&](std::size_t x, std::size_t y, std::size_t z) {
          builder.triangle({ids[x], ids[y], ids[z]}, {points[x].normal, points[y].normal, points[z].normal});
        };
        for (int i = 0; i < f; ++i)
          for (int j = 0; i + j < f; ++j) {
            tri(id(i, j), id(i + 1, j), id(i, j + 1));
            if (i + j + 1 < f) tri(id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
          }
      }
}

}  // namespace

std::string_view to_string(Tessellation tessellation) {
  switch (tessellation) {
    case Tessellation::uv: return "uv";
    case Tessellation::ico: return "ico";
    case Tessellation::irregular: return "irregular";
  }
  return "unknown";
}

std::optional<Tessellation> parse_tessellation(std::string_view name) {
  for (const Tessellation t : {Tessellation::uv, Tessellation::ico, Tessellation::irregular})
    if (to_string(t) == name) return t;
  return std::nullopt;
}

TessellatedSurface tessellate(const ParametricSurface& surface, const TessellationOptions& options) {
  if (options.resolution < 3) throw std::invalid_argument("tessellate: resolution must be at least 3");
  // Beyond this the vertex count (about resolution^2 / 2) no longer fits the 32-bit indices of a mesh.
  if (options.resolution > max_resolution)
    throw std::invalid_argument("tessellate: resolution must be at most " + std::to_string(max_resolution));
  if (!(options.jitter >= 0 && options.jitter < 0.25))
    throw std::invalid_argument("tessellate: jitter must lie in [0, 0.25)");
  MeshBuilder builder;
  if (options.kind == Tessellation::ico) {
    if (!surface.maps_from_sphere())
      throw std::invalid_argument(
          "the ico tessellation needs a surface mapped from the sphere (sphere, ellipsoid, "
          "superellipsoid), not " +
          std::string(surface.name()));
    tessellate_icosphere(surface, std::max(1, static_cast<int>(std::lround(options.resolution / 6.0))), builder);
  } else {
    for (int patch = 0; patch < static_cast<int>(surface.patches().size()); ++patch)
      tessellate_patch(surface, patch, options, builder);
  }
  return std::move(builder).finish();
}

}  // namespace normals::surfaces
