#include "normals/vertex_normals.h"

#include <algorithm>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include "face_pass.h"
#include "geometry.h"
#include "parallel.h"

namespace normals {
namespace {

using detail::power_of_two_scale;
using detail::to_double;
using detail::unit_roundoff;

// A sum vanishes when cancellation leaves less than this fraction of the summed magnitudes: beyond it the
// direction is set by the rounding of the inputs, not by the geometry.
constexpr double vanishing_fraction = 0x1p-30;

enum class Verdict { nonzero, zero, undecided };

// Whether |sum| <= vanishing_fraction * magnitude holds for the exact sum of k terms, judged on a sum computed
// in one particular order. Undecided when the recursive-summation error bound straddles the threshold: then
// only a canonical order gives an answer independent of the input order.
Verdict classify(Vec3d sum, double magnitude, std::size_t k) {
  if (magnitude == 0) return Verdict::zero;  // every term is exactly zero, in any order
  const double slack = 4 * static_cast<double>(k + 4) * unit_roundoff;
  double above = vanishing_fraction * (1 + slack) + 2 * slack;
  double below = vanishing_fraction * (1 - slack) - 2 * slack;
  double squared;
  if (magnitude > 0x1p-400 && magnitude < 0x1p+400) {
    squared = dot(sum, sum);
    above *= magnitude;
    below *= magnitude;
  } else {
    // Relative to the magnitude (which bounds every component of the sum), so squares cannot overflow.
    const Vec3d relative = (1 / magnitude) * sum;
    squared = dot(relative, relative);
  }
  if (squared > above * above) return Verdict::nonzero;
  if (below > 0 && squared < below * below) return Verdict::zero;
  return Verdict::undecided;
}

struct Accumulator {
  Vec3d sum;
  double magnitude = 0;
  void add(Vec3d term, double weight) {
    sum += term;
    magnitude += std::fabs(weight);
  }
};

// The weight of one corner, given its face's unit normal; never NaN or Inf (0 where undefined).
template <class T>
double corner_weight(const MeshView<T>& mesh, Weighting weighting, Index face, Index corner, Vec3d face_normal,
                     double face_area) {
  switch (weighting) {
    case Weighting::uniform: return 1;
    case Weighting::area: return std::isfinite(face_area) ? face_area : 0;
    case Weighting::angle:
    case Weighting::max: break;
  }
  const Index first = mesh.face_offsets[face];
  const Index size = mesh.face_offsets[face + 1] - first;
  const Index local = corner - first;
  const Vec3d p = to_double(mesh.positions[mesh.face_indices[corner]]);
  const Vec3d next = to_double(mesh.positions[mesh.face_indices[first + (local + 1 == size ? 0 : local + 1)]]);
  const Vec3d prev = to_double(mesh.positions[mesh.face_indices[first + (local == 0 ? size - 1 : local - 1)]]);
  Vec3d e1 = next - p;
  Vec3d e2 = prev - p;
  const double m1 = max_abs_component(e1);
  const double m2 = max_abs_component(e2);
  const double scale = power_of_two_scale(m1 > m2 ? m1 : m2);
  if (scale != 1) {
    e1 = scale * e1;
    e2 = scale * e2;
  }
  const Vec3d c = cross(e1, e2);
  // Sine and cosine parts of the corner angle in the face's plane. For a triangle the plane is that of e1, e2
  // themselves, and |e1 x e2| avoids a sign error on slivers; for a polygon the sign tells a reflex corner.
  double sine_part, cosine_part;
  if (size == 3) {
    sine_part = length(c);
    cosine_part = dot(e1, e2);
  } else {
    sine_part = dot(c, face_normal);
    cosine_part = dot(e1, e2) - dot(e1, face_normal) * dot(e2, face_normal);
  }
  double weight;
  if (weighting == Weighting::angle) {
    weight = std::atan2(sine_part, cosine_part);
    if (weight < 0) weight += 2 * std::numbers::pi;
  } else {
    // |sin theta| / (|e1| |e2|) = |e1 x e2|_plane / (|e1|^2 |e2|^2), undone scaling: times scale^2.
    const double denominator = dot(e1, e1) * dot(e2, e2);
    weight = denominator > 0 ? std::fabs(sine_part) / denominator * (scale * scale) : 0;
  }
  return std::isfinite(weight) ? weight : 0;
}

struct VertexResult {
  Vec3d normal;
  NormalStatus status = NormalStatus::ok;
};

template <class T>
class VertexGatherer {
 public:
  VertexGatherer(const MeshView<T>& mesh, const VertexCorners& adjacency, Weighting weighting,
                 std::span<const Vec3d> face_normals, std::span<const double> face_areas)
      : mesh_(mesh),
        adjacency_(adjacency),
        weighting_(weighting),
        face_normals_(face_normals),
        face_areas_(face_areas) {}

  VertexResult operator()(std::size_t v) {
    const Index begin = adjacency_.offsets[v];
    const Index end = adjacency_.offsets[v + 1];
    if (begin == end) return {{}, NormalStatus::isolated};
    const std::size_t k = end - begin;

    Accumulator weighted, uniform;
    for (Index i = begin; i < end; ++i) {
      const Index face = adjacency_.faces[i];
      const Vec3d n = face_normals_[face];
      if (n == Vec3d{}) continue;  // degenerate face: contributes nothing
      const double w = corner_weight(mesh_, weighting_, face, adjacency_.corners[i], n, face_areas_[face]);
      weighted.add(w * n, w);
      uniform.add(n, 1);
    }

    Verdict verdict = classify(weighted.sum, weighted.magnitude, k);
    if (verdict == Verdict::undecided) verdict = decide_canonically(begin, end, weighting_, weighted);
    if (verdict == Verdict::nonzero) return {normalized_or_zero(weighted.sum), NormalStatus::ok};
    if (weighting_ == Weighting::uniform) return {{}, NormalStatus::undefined};

    verdict = classify(uniform.sum, uniform.magnitude, k);
    if (verdict == Verdict::undecided) verdict = decide_canonically(begin, end, Weighting::uniform, uniform);
    if (verdict == Verdict::nonzero) return {normalized_or_zero(uniform.sum), NormalStatus::fallback};
    return {{}, NormalStatus::undefined};
  }

 private:
  // Re-sums the terms sorted by value, so that sum and decision do not depend on the order of faces or
  // vertices in the input; replaces `accumulator` by the canonical sum.
  Verdict decide_canonically(Index begin, Index end, Weighting weighting, Accumulator& accumulator) {
    terms_.clear();
    for (Index i = begin; i < end; ++i) {
      const Index face = adjacency_.faces[i];
      const Vec3d n = face_normals_[face];
      if (n == Vec3d{}) continue;
      const double w = corner_weight(mesh_, weighting, face, adjacency_.corners[i], n, face_areas_[face]);
      terms_.push_back({w * n, w});
    }
    std::sort(terms_.begin(), terms_.end(), [](const Term& a, const Term& b) {
      return std::tie(a.vector.x, a.vector.y, a.vector.z, a.weight) <
             std::tie(b.vector.x, b.vector.y, b.vector.z, b.weight);
    });
    accumulator = {};
    for (const Term& t : terms_) accumulator.add(t.vector, t.weight);
    return length(accumulator.sum) > vanishing_fraction * accumulator.magnitude ? Verdict::nonzero : Verdict::zero;
  }

  struct Term {
    Vec3d vector;
    double weight;
  };

  const MeshView<T>& mesh_;
  const VertexCorners& adjacency_;
  Weighting weighting_;
  std::span<const Vec3d> face_normals_;
  std::span<const double> face_areas_;
  std::vector<Term> terms_;  // scratch of the canonical path, reused across the vertices of one worker
};

}  // namespace

template <class T>
NormalsReport per_vertex_normals(const MeshView<T>& mesh, const VertexCorners& adjacency,
                                 const VertexNormalsOptions& options, std::span<Vec3<T>> normals,
                                 std::span<NormalStatus> status, NormalsWorkspace* workspace) {
  const std::size_t vertices = mesh.vertex_count();
  if (adjacency.vertex_count() != vertices || adjacency.corners.size() != mesh.corner_count() ||
      adjacency.faces.size() != mesh.corner_count())
    throw std::invalid_argument("per_vertex_normals: adjacency was built for another mesh");
  if (normals.size() != vertices) throw std::invalid_argument("per_vertex_normals: normals.size() != vertex count");
  if (!status.empty() && status.size() != vertices)
    throw std::invalid_argument("per_vertex_normals: status.size() != vertex count");

  NormalsWorkspace own_workspace;
  NormalsWorkspace& scratch = workspace ? *workspace : own_workspace;
  scratch.face_normals.resize(mesh.face_count());
  scratch.face_areas.resize(mesh.face_count());

  NormalsReport report;
  report.degenerate_faces = detail::compute_face_normals(mesh, std::span(scratch.face_normals),
                                                         std::span(scratch.face_areas), options.threads);

  struct Counts {
    std::size_t fallback = 0, undefined = 0, isolated = 0;
  };
  Counts counts[detail::max_workers] = {};
  detail::parallel_for(vertices, options.threads, 1 << 13, [&](int worker, std::size_t begin, std::size_t end) {
    VertexGatherer<T> gather(mesh, adjacency, options.weighting, scratch.face_normals, scratch.face_areas);
    Counts local;
    for (std::size_t v = begin; v < end; ++v) {
      const VertexResult result = gather(v);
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
