#include "normals/vertex_normals.h"

#include <stdexcept>

#include "face_pass.h"
#include "face_terms.h"
#include "fan_gatherer.h"
#include "parallel.h"

namespace normals {

namespace {

struct StatusCounts {
  std::size_t fallback = 0, undefined = 0, isolated = 0;
  void add(NormalStatus status) {
    fallback += status == NormalStatus::fallback;
    undefined += status == NormalStatus::undefined;
    isolated += status == NormalStatus::isolated;
  }
};

void add_counts(std::span<const StatusCounts> counts, NormalsReport& report) {
  for (const StatusCounts& c : counts) {
    report.fallback_vertices += c.fallback;
    report.undefined_vertices += c.undefined;
    report.isolated_vertices += c.isolated;
  }
}

// The fast path's vertices, from the accumulated sums: where a sum is plainly nonzero its direction, else the
// careful gather. The first two loops are branch-free so that they vectorize; the third handles the rest.
template <class T>
void finish_accumulated(const MeshView<T>& mesh, const VertexCorners& adjacency, Weighting weighting, int threads,
                        NormalsWorkspace& scratch, std::span<Vec3<T>> normals, std::span<NormalStatus> status,
                        NormalsReport& report) {
  StatusCounts counts[detail::max_workers] = {};
  detail::parallel_for(mesh.vertex_count(), threads, 1 << 13, [&](int worker, std::size_t begin, std::size_t end) {
    std::array<double, 4>* sums = scratch.vertex_sums.data();
    const Index* offsets = adjacency.offsets.data();
    // The length of each plainly nonzero sum (detail::plainly_nonzero, written with selects) replaces its
    // 1-norm; 0 marks the others.
    for (std::size_t v = begin; v < end; ++v) {
      std::array<double, 4>& s = sums[v];
      const Index entries = offsets[v + 1] - offsets[v];
      const double slack = 4 * static_cast<double>(entries + 4) * detail::unit_roundoff;
      const double above = (detail::vanishing_fraction * (1 + slack) + 2 * slack) * s[3];
      const double squared = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
      const bool plain = (entries >= 2) & (s[3] > 0x1p-400) & (s[3] < 0x1p+400) & (squared > above * above);
      s[3] = std::sqrt(plain ? squared : 0.0);
    }
    // normalized_or_zero's bits: inside these bounds it divides by the plain length.
    for (std::size_t v = begin; v < end; ++v) {
      const std::array<double, 4>& s = sums[v];
      const double length = s[3] > 0 ? s[3] : 1.0;
      normals[v] = detail::from_double<T>({s[0] / length + 0.0, s[1] / length + 0.0, s[2] / length + 0.0});
    }
    detail::FanGatherer<T, detail::RecomputedFaces<T>> gather(mesh, adjacency, weighting,
                                                              detail::RecomputedFaces<T>{&mesh});
    StatusCounts local;
    for (std::size_t v = begin; v < end; ++v) {
      NormalStatus result = NormalStatus::ok;
      if (sums[v][3] == 0) {
        const detail::VertexResult careful = gather.vertex(v);
        normals[v] = detail::from_double<T>(careful.normal);
        result = careful.status;
        local.add(result);
      }
      if (!status.empty()) status[v] = result;
    }
    counts[worker] = local;
  });
  add_counts(counts, report);
}

// The quadric path: gathers every vertex with a gatherer made per worker (it holds per-worker scratch).
template <class T, class MakeGatherer>
void gather_vertices(std::size_t vertices, int threads, std::span<Vec3<T>> normals, std::span<NormalStatus> status,
                     NormalsReport& report, const MakeGatherer& make_gatherer) {
  StatusCounts counts[detail::max_workers] = {};
  detail::parallel_for(vertices, threads, 1 << 13, [&](int worker, std::size_t begin, std::size_t end) {
    auto gather = make_gatherer();
    StatusCounts local;
    for (std::size_t v = begin; v < end; ++v) {
      const detail::VertexResult result = gather.vertex(v);
      normals[v] = detail::from_double<T>(result.normal);
      if (!status.empty()) status[v] = result.status;
      local.add(result.status);
    }
    counts[worker] = local;
  });
  add_counts(counts, report);
}

}  // namespace

template <class T>
NormalsReport per_vertex_normals(const MeshView<T>& mesh, const VertexCorners& adjacency,
                                 const VertexNormalsOptions& options, std::span<Vec3<T>> normals,
                                 std::span<NormalStatus> status, NormalsWorkspace* workspace) {
  const std::size_t vertices = mesh.vertex_count();
  if (normals.size() != vertices) throw std::invalid_argument("per_vertex_normals: normals.size() != vertex count");
  if (!status.empty() && status.size() != vertices)
    throw std::invalid_argument("per_vertex_normals: status.size() != vertex count");

  detail::check_adjacency(vertices, mesh.corner_count(), adjacency, "per_vertex_normals");
  NormalsWorkspace own_workspace;
  NormalsWorkspace& scratch = workspace ? *workspace : own_workspace;
  NormalsReport report;
  if (options.weighting == Weighting::quadric) {
    report.degenerate_faces =
        detail::prepare_faces(mesh, adjacency, options.threads, &scratch, own_workspace, "per_vertex_normals").second;
    const detail::PrecomputedFaces faces{scratch.face_vectors, scratch.face_scalars};
    gather_vertices(vertices, options.threads, normals, status, report, [&] {
      return detail::FanGatherer<T, detail::PrecomputedFaces>(mesh, adjacency, options.weighting, faces);
    });
  } else {
    check_structure(mesh, "per_vertex_normals");
    report.degenerate_faces =
        detail::sum_vertex_terms(mesh, adjacency, options.weighting, options.threads, scratch).degenerate_faces;
    finish_accumulated(mesh, adjacency, options.weighting, options.threads, scratch, normals, status, report);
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
