// libFuzzer target beyond the parsers: random small meshes (degenerate ones included) straight into every
// method. Checks: all outputs finite and unit length or the documented zero, in double and float; corner
// normals at crease 180 equal the vertex normals, bit for bit, at every vertex whose faces form one fan of a
// manifold, consistently oriented mesh; error estimates in [0, 180].
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <numeric>

#include "fuzz_support.h"
#include "normals/corner_normals.h"
#include "normals/face_normals.h"
#include "normals/normal_errors.h"

namespace {

using namespace normals;

struct Bytes {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  std::uint8_t next() { return at < size ? data[at++] : 0; }
  bool more() const { return at < size; }
};

// Coordinates from a table of awkward values, or small dyadic ones at a wide range of scales.
double coordinate(Bytes& in) {
  static constexpr double special[16] = {0,   1,       -1,    0.5,    1e-300,    -1e300, 5e-324, 1e-12,
                                         1e8, 1e8 + 1, 1e150, 1e-150, 0x1p-1074, 3,      -0.0,   1 + 0x1p-52};
  const std::uint8_t a = in.next(), b = in.next();
  if (a & 0x80) return special[b & 15];
  return std::ldexp(static_cast<double>(static_cast<std::int8_t>(b)), (a & 0x7f) - 64);
}

template <class T>
void check_unit_or_zero(std::span<const Vec3<T>> normals, double tolerance) {
  for (const Vec3<T>& n : normals) {
    if (!is_finite(n)) fuzz::fail("non-finite normal");
    if (n != Vec3<T>{} && std::fabs(static_cast<double>(length(n)) - 1) > tolerance) fuzz::fail("not unit length");
  }
}

// Vertices where the corner-equals-vertex guarantee applies: the mesh has no edge with more than two sides or
// two sides in one direction, no face repeats a vertex, and the vertex's faces are connected through edges.
std::vector<bool> single_fan_vertices(const PolygonMesh& mesh) {
  std::map<std::pair<Index, Index>, int> directed;
  bool manifold = true;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const auto face =
        std::span(mesh.face_indices).subspan(mesh.face_offsets[f], mesh.face_offsets[f + 1] - mesh.face_offsets[f]);
    if (face.size() < 3 || repeats_a_vertex(face)) manifold = false;
    for (std::size_t k = 0; k < face.size(); ++k)
      if (++directed[{face[k], face[(k + 1) % face.size()]}] > 1) manifold = false;
  }
  std::vector<bool> single(mesh.vertex_count(), manifold);
  if (!manifold) return single;
  // Per vertex, union the incident faces that share an edge at it.
  std::vector<std::vector<std::size_t>> faces_at(mesh.vertex_count());
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) faces_at[mesh.face_indices[c]].push_back(f);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const auto& fs = faces_at[v];
    std::vector<std::size_t> parent(fs.size());
    std::iota(parent.begin(), parent.end(), 0);
    const auto find = [&](std::size_t i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    const auto neighbours = [&](std::size_t f) {
      std::vector<Index> n;
      const Index first = mesh.face_offsets[f], size = mesh.face_offsets[f + 1] - first;
      for (Index k = 0; k < size; ++k)
        if (mesh.face_indices[first + k] == v) {
          n.push_back(mesh.face_indices[first + (k + 1) % size]);
          n.push_back(mesh.face_indices[first + (k + size - 1) % size]);
        }
      return n;
    };
    for (std::size_t i = 0; i < fs.size(); ++i)
      for (std::size_t j = i + 1; j < fs.size(); ++j)
        for (const Index a : neighbours(fs[i]))
          for (const Index b : neighbours(fs[j]))
            if (a == b) parent[find(i)] = find(j);
    std::size_t roots = 0;
    for (std::size_t i = 0; i < fs.size(); ++i) roots += find(i) == i;
    single[v] = roots <= 1;
  }
  return single;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in{data, size};
  PolygonMesh mesh;
  const int vertices = 1 + in.next() % 16;
  for (int v = 0; v < vertices; ++v) {
    const double x = coordinate(in), y = coordinate(in), z = coordinate(in);
    mesh.positions.push_back({x, y, z});
  }
  while (in.more() && mesh.face_count() < 24) {
    const int corners = 1 + in.next() % 6;
    std::vector<Index> face;
    for (int k = 0; k < corners; ++k) face.push_back(in.next() % vertices);
    mesh.add_face(face);
  }

  std::vector<Vec3d> face_normals(mesh.face_count());
  per_face_normals(view(mesh), std::span(face_normals));
  check_unit_or_zero<double>(face_normals, 1e-15);
  fuzz::check_normals(mesh);  // every weighting, double, with the status flags

  std::vector<Vec3f> positions;
  for (const Vec3d& p : mesh.positions)
    positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
  const MeshView<float> mesh_f{positions, mesh.face_offsets, mesh.face_indices};
  const VertexCorners adjacency = build_vertex_corners(view(mesh));
  VertexCorners analysed = adjacency;  // without closed rings: every vertex through the full ring analysis
  analysed.closed_ring.clear();
  const std::vector<bool> single_fan = single_fan_vertices(mesh);
  // Error estimates: finite, in [0, 180], every vertex accounted for.
  for (const Weighting w : {Weighting::angle, Weighting::jet}) {
    std::vector<float> degrees(mesh.vertex_count());
    const NormalErrorReport report =
        per_vertex_normal_errors(view(mesh), adjacency, {.method = w, .threads = 1}, std::span(degrees));
    for (const float d : degrees)
      if (!(d >= 0 && d <= 180)) fuzz::fail("error estimate not in [0, 180]");
    if (report.modelled + report.coned + report.undefined != mesh.vertex_count())
      fuzz::fail("error estimates do not account for every vertex");
  }
  for (const Weighting w : all_weightings()) {
    std::vector<Vec3f> normals_f(mesh.vertex_count());
    per_vertex_normals(mesh_f, adjacency, {w, 1}, std::span(normals_f));
    check_unit_or_zero<float>(normals_f, 1e-6);

    std::vector<Vec3d> vertex(mesh.vertex_count());
    std::vector<NormalStatus> vertex_status(mesh.vertex_count());
    per_vertex_normals(view(mesh), adjacency, {w, 1}, std::span(vertex), std::span(vertex_status));
    for (const double crease : {180.0, 30.0, 0.0}) {
      std::vector<Vec3d> corners(mesh.corner_count());
      std::vector<NormalStatus> corner_status(mesh.corner_count(), NormalStatus::isolated);
      std::vector<ClassifiedEdge> edges;
      const CornerNormalsReport report = per_corner_normals(view(mesh), adjacency, {w, crease, 1}, {},
                                                            std::span(corners), nullptr, {corner_status, &edges});
      check_unit_or_zero<double>(corners, 1e-15);
      // The details agree with the report: every edge that is not smooth listed once, in order.
      if (edges.size() != report.sharp_edges + report.boundary_edges) fuzz::fail("listed edges differ from the report");
      for (std::size_t i = 0; i < edges.size(); ++i)
        if (edges[i].a >= edges[i].b || edges[i].kind == EdgeKind::smooth ||
            (i > 0 && (edges[i - 1].a > edges[i].a || (edges[i - 1].a == edges[i].a && edges[i - 1].b >= edges[i].b))))
          fuzz::fail("listed edges not sorted, not smooth-free or not a < b");
      for (const NormalStatus status : corner_status)
        if (status == NormalStatus::isolated) fuzz::fail("a corner's status was not written");
      // The smooth-ring shortcut and the indexed output change nothing, bit for bit.
      std::vector<Vec3d> full(mesh.corner_count());
      std::vector<NormalStatus> full_status(mesh.corner_count());
      std::vector<ClassifiedEdge> full_edges;
      const CornerNormalsReport full_report = per_corner_normals(view(mesh), analysed, {w, crease, 1}, {},
                                                                 std::span(full), nullptr, {full_status, &full_edges});
      if ((!full.empty() && std::memcmp(full.data(), corners.data(), full.size() * sizeof(Vec3d)) != 0) ||
          full_status != corner_status || full_edges != edges || full_report.fans != report.fans ||
          full_report.crease_edges != report.crease_edges)
        fuzz::fail("the smooth-ring shortcut changed the corner normals");
      IndexedCornerNormals<double> indexed;
      per_corner_normals(view(mesh), adjacency, {w, crease, 1}, {}, indexed);
      for (std::size_t c = 0; c < mesh.corner_count(); ++c)
        if (indexed.corner_fan[c] >= indexed.fan_normals.size() ||
            std::memcmp(&indexed.fan_normals[indexed.corner_fan[c]], &corners[c], sizeof(Vec3d)) != 0)
          fuzz::fail("the indexed corner normals differ from the per-corner ones");
      if (crease != 180) continue;
      for (std::size_t c = 0; c < mesh.corner_count(); ++c) {
        const Index v = mesh.face_indices[c];
        if (single_fan[v] && corners[c] != vertex[v])
          fuzz::fail("corner normal at crease 180 differs from the vertex normal at a single-fan vertex");
        if (single_fan[v] && corner_status[c] != vertex_status[v])
          fuzz::fail("corner status at crease 180 differs from the vertex status at a single-fan vertex");
      }
    }
  }
  return 0;
}
