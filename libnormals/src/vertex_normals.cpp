#include "normals/vertex_normals.h"

#include <stdexcept>

#include "face_pass.h"
#include "fan_gatherer.h"
#include "parallel.h"

namespace normals {

template <class T>
NormalsReport per_vertex_normals(const MeshView<T>& mesh, const VertexCorners& adjacency,
                                 const VertexNormalsOptions& options, std::span<Vec3<T>> normals,
                                 std::span<NormalStatus> status, NormalsWorkspace* workspace) {
  const std::size_t vertices = mesh.vertex_count();
  if (normals.size() != vertices) throw std::invalid_argument("per_vertex_normals: normals.size() != vertex count");
  if (!status.empty() && status.size() != vertices)
    throw std::invalid_argument("per_vertex_normals: status.size() != vertex count");

  NormalsWorkspace own_workspace;
  NormalsReport report;
  const auto [prepared, degenerate] =
      detail::prepare_faces(mesh, adjacency, options.threads, workspace, own_workspace, "per_vertex_normals");
  const NormalsWorkspace& scratch = *prepared;
  report.degenerate_faces = degenerate;

  struct Counts {
    std::size_t fallback = 0, undefined = 0, isolated = 0;
  };
  Counts counts[detail::max_workers] = {};
  detail::parallel_for(vertices, options.threads, 1 << 13, [&](int worker, std::size_t begin, std::size_t end) {
    detail::FanGatherer<T> gather(mesh, adjacency, options.weighting, scratch.face_normals, scratch.face_areas);
    Counts local;
    for (std::size_t v = begin; v < end; ++v) {
      const detail::VertexResult result = gather.vertex(v);
      normals[v] = detail::from_double<T>(result.normal);
      if (!status.empty()) status[v] = result.status;
      local.fallback += result.status == NormalStatus::fallback;
      local.undefined += result.status == NormalStatus::undefined;
      local.isolated += result.status == NormalStatus::isolated;
    }
    counts[worker] = local;
  });
  for (const Counts& c : counts) {
    report.fallback_vertices += c.fallback;
    report.undefined_vertices += c.undefined;
    report.isolated_vertices += c.isolated;
  }
  return report;
}

std::vector<Vec3d> per_vertex_normals(const PolygonMesh& mesh, const VertexNormalsOptions& options,
                                      NormalsReport* report) {
  const MeshView<double> mesh_view = view(mesh);
  const VertexCorners adjacency = build_vertex_corners(mesh_view);
  std::vector<Vec3d> normals(mesh.vertex_count());
  const NormalsReport result = per_vertex_normals(mesh_view, adjacency, options, std::span(normals));
  if (report) *report = result;
  return normals;
}

template NormalsReport per_vertex_normals(const MeshView<float>&, const VertexCorners&, const VertexNormalsOptions&,
                                          std::span<Vec3<float>>, std::span<NormalStatus>, NormalsWorkspace*);
template NormalsReport per_vertex_normals(const MeshView<double>&, const VertexCorners&, const VertexNormalsOptions&,
                                          std::span<Vec3<double>>, std::span<NormalStatus>, NormalsWorkspace*);

}  // namespace normals
