#include "normals/vertex_normals.h"

#include <limits>
#include <stdexcept>
#include <vector>

#include "automatic_choices.h"
#include "face_pass.h"
#include "face_terms.h"
#include "fan_gatherer.h"
#include "huge_pages.h"
#include "normals/methods.h"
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

// Gathers every vertex `wanted` selects with a gatherer made per worker (it holds per-worker scratch): the
// quadric path (all vertices) and the fast path's careful ones.
template <class T, class MakeGatherer, class Wanted>
void gather_vertices(std::size_t vertices, int threads, std::span<Vec3<T>> normals, std::span<NormalStatus> status,
                     NormalsReport& report, const MakeGatherer& make_gatherer, const Wanted& wanted) {
  StatusCounts counts[detail::max_workers] = {};
  detail::parallel_for(vertices, threads, 1 << 13, [&](int worker, std::size_t begin, std::size_t end) {
    auto gather = make_gatherer();
    StatusCounts local;
    const auto write = [&](std::size_t v, const detail::VertexResult& result) {
      normals[v] = detail::from_double<T>(result.normal);
      if (!status.empty()) status[v] = result.status;
      local.add(result.status);
    };
    for (std::size_t v = begin; v < end; ++v) {
      if (!wanted(v) || gather.defer_jet(v, write)) continue;
      write(v, gather.vertex(v));
    }
    gather.flush_jets(write);
    counts[worker] = local;
  });
  add_counts(counts, report);
}

// The fast path's vertices, from the accumulated sums: where a sum is plainly nonzero its direction, else the
// careful gather. The first two loops are branch-free so that they vectorize; the rest handles the others,
// with the full adjacency asked of `adjacency` only if there are any.
template <class T, class Adjacency>
void finish_accumulated(const MeshView<T>& mesh, std::span<const Index> offsets, const Adjacency& adjacency,
                        Weighting weighting, int threads, NormalsWorkspace& scratch, std::span<Vec3<T>> normals,
                        std::span<NormalStatus> status, NormalsReport& report) {
  std::array<double, 4>* sums = scratch.vertex_sums.data();
  std::size_t careful_vertices[detail::max_workers] = {};
  detail::parallel_for(
      mesh.vertex_count(), threads, detail::sums_items_per_worker, [&](int worker, std::size_t begin, std::size_t end) {
        // The length of each plainly nonzero sum replaces its 1-norm; 0 marks the others.
        for (std::size_t v = begin; v < end; ++v) {
          std::array<double, 4>& s = sums[v];
          const double squared = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
          s[3] = std::sqrt(detail::plainly_nonzero(squared, s[3], offsets[v + 1] - offsets[v]) ? squared : 0.0);
        }
        // normalized_or_zero's bits: inside these bounds it divides by the plain length.
        std::size_t careful = 0;
        for (std::size_t v = begin; v < end; ++v) {
          const std::array<double, 4>& s = sums[v];
          const double length = s[3] > 0 ? s[3] : 1.0;
          normals[v] = detail::from_double<T>(divided_by_length(Vec3d{s[0], s[1], s[2]}, length));
          careful += s[3] == 0;
          if (!status.empty()) status[v] = NormalStatus::ok;
        }
        careful_vertices[worker] = careful;
      });
  std::size_t any = 0;
  for (const std::size_t c : careful_vertices) any += c;
  if (any == 0) return;
  const VertexCorners& full = adjacency();
  const auto large = detail::large_face_normals(mesh);
  gather_vertices(
      mesh.vertex_count(), threads, normals, status, report,
      [&] {
        return detail::FanGatherer<T, detail::RecomputedFaces<T>>(mesh, full, weighting, {&mesh, &large});
      },
      [&](std::size_t v) { return sums[v][3] == 0; });
}

// Per-vertex corner counts (as offsets) and each vertex's first face (no_face for none): what the fast path
// needs of the adjacency, in one walk over the faces.
struct VertexIncidence {
  std::vector<Index> offsets;
  std::vector<Index> first_face;
};
constexpr Index no_face = detail::IncidentFaces::no_face;

template <class T>
VertexIncidence incidence_of(const MeshView<T>& mesh) {
  VertexIncidence incidence;
  detail::reserve_huge(incidence.offsets, mesh.vertex_count() + 1);
  detail::reserve_huge(incidence.first_face, mesh.vertex_count());
  incidence.offsets.assign(mesh.vertex_count() + 1, 0);
  incidence.first_face.assign(mesh.vertex_count(), no_face);
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
      const Index v = mesh.face_indices[c];
      ++incidence.offsets[v + 1];
      if (incidence.first_face[v] == no_face) incidence.first_face[v] = static_cast<Index>(f);
    }
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) incidence.offsets[v + 1] += incidence.offsets[v];
  return incidence;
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
  detail::check_given_choices(options.automatic_choices, options.weighting, vertices, "per_vertex_normals");
  NormalsWorkspace own_workspace;
  NormalsWorkspace& scratch = workspace ? *workspace : own_workspace;
  NormalsReport report;
  if (is_fit(options.weighting)) {
    report.degenerate_faces =
        detail::prepare_faces(mesh, adjacency, options.threads, &scratch, own_workspace, "per_vertex_normals").second;
    const detail::PrecomputedFaces faces{scratch.face_vectors, scratch.face_scalars};
    const detail::FitInputs fit =
        detail::fit_inputs(mesh, adjacency, options.weighting, options.threads, scratch, options.automatic_choices);
    gather_vertices(
        vertices, options.threads, normals, status, report,
        [&] {
          return detail::FanGatherer<T, detail::PrecomputedFaces>(mesh, adjacency, options.weighting, faces,
                                                                  fit.choices, &fit.one_rings, &fit.starts);
        },
        [](std::size_t) { return true; });
  } else {
    check_structure(mesh, "per_vertex_normals", options.threads);
    report.degenerate_faces = detail::sum_vertex_terms(mesh, detail::IncidentFaces::of(adjacency), options.weighting,
                                                       options.threads, scratch)
                                  .degenerate_faces;
    finish_accumulated(
        mesh, adjacency.offsets, [&]() -> const VertexCorners& { return adjacency; }, options.weighting,
        options.threads, scratch, normals, status, report);
  }
  return report;
}

template <class T>
NormalsReport per_vertex_normals(const MeshView<T>& mesh, const VertexNormalsOptions& options,
                                 std::span<Vec3<T>> normals, std::span<NormalStatus> status,
                                 NormalsWorkspace* workspace) {
  check_structure(mesh, "per_vertex_normals", options.threads);
  if (is_fit(options.weighting))
    return per_vertex_normals(mesh, build_vertex_corners(mesh, options.threads), options, normals, status, workspace);
  const std::size_t vertices = mesh.vertex_count();
  if (normals.size() != vertices) throw std::invalid_argument("per_vertex_normals: normals.size() != vertex count");
  if (!status.empty() && status.size() != vertices)
    throw std::invalid_argument("per_vertex_normals: status.size() != vertex count");
  detail::check_given_choices(options.automatic_choices, options.weighting, vertices, "per_vertex_normals");
  NormalsWorkspace own_workspace;
  NormalsWorkspace& scratch = workspace ? *workspace : own_workspace;
  NormalsReport report;
  const VertexIncidence incidence = incidence_of(mesh);
  report.degenerate_faces = detail::sum_vertex_terms(mesh, detail::IncidentFaces::first_only(incidence.first_face),
                                                     options.weighting, options.threads, scratch)
                                .degenerate_faces;
  VertexCorners adjacency;  // built only if some vertex needs the careful gather
  finish_accumulated(
      mesh, incidence.offsets,
      [&]() -> const VertexCorners& { return adjacency = build_vertex_corners(mesh, options.threads); },
      options.weighting, options.threads, scratch, normals, status, report);
  return report;
}

std::vector<Vec3d> per_vertex_normals(const PolygonMesh& mesh, const VertexNormalsOptions& options,
                                      NormalsReport* report) {
  std::vector<Vec3d> normals(mesh.vertex_count());
  const NormalsReport result = per_vertex_normals(view(mesh), options, std::span(normals));
  if (report) *report = result;
  return normals;
}

template NormalsReport per_vertex_normals(const MeshView<float>&, const VertexCorners&, const VertexNormalsOptions&,
                                          std::span<Vec3<float>>, std::span<NormalStatus>, NormalsWorkspace*);
template NormalsReport per_vertex_normals(const MeshView<double>&, const VertexCorners&, const VertexNormalsOptions&,
                                          std::span<Vec3<double>>, std::span<NormalStatus>, NormalsWorkspace*);
template NormalsReport per_vertex_normals(const MeshView<float>&, const VertexNormalsOptions&, std::span<Vec3<float>>,
                                          std::span<NormalStatus>, NormalsWorkspace*);
template NormalsReport per_vertex_normals(const MeshView<double>&, const VertexNormalsOptions&, std::span<Vec3<double>>,
                                          std::span<NormalStatus>, NormalsWorkspace*);

}  // namespace normals
