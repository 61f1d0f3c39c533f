#include "normals/normal_errors.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <vector>

#include "automatic_choices.h"
#include "face_pass.h"
#include "fan_gatherer.h"
#include "geometry.h"
#include "neighbour_rings.h"
#include "normals/methods.h"
#include "parallel.h"
#include "quadric_fit.h"

namespace normals {
namespace {

constexpr double degrees_per_radian = 180 / std::numbers::pi;

// The candidates Weighting::automatic chooses from, in the order that wins a tie.
constexpr std::array<Weighting, 4> automatic_candidates{Weighting::angle, Weighting::max, Weighting::quadric,
                                                        Weighting::jet};

// The method whose normals a vertex without a model gets under `method`: automatic takes the jet there, which
// keeps the Max normal where its own ring is refused too (a feature, a coarse mesh) and refines it elsewhere
// (next to a feature the three-ring crosses; measured: as accurate as Max there on average over the grid, and
// 1-2% better on the irregular cylinder and cone).
Weighting without_model(Weighting method) {
  return method == Weighting::automatic ? Weighting::jet : method;
}

// The rings around a vertex whose faces a method reads, beyond the vertex's own faces: a weighting none, the
// quadric the one-ring's (its two-ring below five neighbours), the jet the two-ring's (its three-ring below 12
// points), automatic its widest candidate's.
int rings_read(Weighting method) {
  if (method == Weighting::jet || method == Weighting::automatic) return 2;
  return method == Weighting::quadric ? 1 : 0;
}

// The estimates (or choices) of one worker's vertices, with its scratch (rings, the moved neighbourhood).
template <class T>
class ErrorEstimator {
 public:
  // `one_rings`: detail::one_rings(mesh, adjacency), for the three-ring (empty: the adjacency is walked);
  // `faces`: the face pass's normals and areas (detail::prepare_faces), the same bits as face_normal's.
  ErrorEstimator(const MeshView<T>& mesh, const VertexCorners& adjacency, const NormalErrorOptions& options,
                 const detail::OneRings& one_rings, const detail::PrecomputedFaces& faces)
      : mesh_(mesh),
        adjacency_(adjacency),
        options_(options),
        methods_(options.method == Weighting::automatic ? std::span<const Weighting>(automatic_candidates)
                                                        : std::span<const Weighting>(&options_.method, 1)),
        rings_read_(rings_read(options.method)),
        faces_(faces),
        method_(mesh, adjacency, without_model(options.method), faces),
        max_(mesh, adjacency, Weighting::max, faces),
        rings_(mesh, adjacency, &one_rings),
        lifted_(mesh.vertex_count()),
        lifted_mesh_{lifted_, mesh.face_offsets, mesh.face_indices} {
    on_model_.reserve(methods_.size());  // no reallocation: each gatherer points at lifted_mesh_
    for (const Weighting method : methods_)
      on_model_.emplace_back(lifted_mesh_, adjacency, method, detail::ListedFaces{&lifted_faces_},
                             std::span<const Weighting>{}, &one_rings);
  }
  ErrorEstimator(const ErrorEstimator&) = delete;  // methods_ may point into options_, gatherers at lifted_mesh_
  ErrorEstimator& operator=(const ErrorEstimator&) = delete;

  // In degrees; for Weighting::automatic, the chosen candidate's, which `chosen` (unless null) receives: choice's.
  float estimate(Index v, NormalErrorReport& report, Weighting* chosen = nullptr) {
    const Vec3d frame = max_.vertex(v).normal;
    // A fit's normal is zero exactly where the Max normal it starts from is: no second run of the fit for that.
    const Vec3d normal = is_fit(options_.method) ? frame : method_.vertex(v).normal;
    if (chosen) *chosen = without_model(options_.method);
    if (normal == Vec3d{}) {
      ++report.undefined;
      return 180;
    }
    if (frame != Vec3d{} && on_model(v, frame)) {
      ++report.modelled;
      if (chosen) *chosen = best_on_model();
      return static_cast<float>(std::fmin(180.0, options_.safety * *std::min_element(errors_.begin(), errors_.end())));
    }
    ++report.coned;
    return static_cast<float>(cone(v, is_fit(options_.method) ? method_.vertex(v).normal : normal));
  }

  // Weighting::automatic's method at v: the candidate with the smallest error on the model (the first of them
  // on a near tie), without_model's where there is none.
  Weighting choice(Index v) {
    const Vec3d frame = max_.vertex(v).normal;
    if (frame == Vec3d{} || !on_model(v, frame)) return without_model(Weighting::automatic);
    return best_on_model();
  }

 private:
  // The candidate with the smallest error on the model on_model last fitted. A later candidate wins only by a
  // margin far above the errors' rounding (the fits amplify it by up to their conditioning, 1e6): otherwise
  // reordering or turning the mesh could flip a near tie.
  Weighting best_on_model() const {
    std::size_t best = 0;
    for (std::size_t i = 1; i < errors_.size(); ++i)
      if (errors_[i] < errors_[best] * (1 - 1e-6) - 1e-9) best = i;
    return methods_[best];
  }

  // errors_: each method's error, in degrees, on the quartic model of the three-ring in the frame of n0 (180
  // where it gives no normal there); false where no model fits.
  bool on_model(Index v, Vec3d n0) {
    const auto [one_ring, two_ring] = rings_.start_model_rings(v);
    // The three-ring; on a mesh too coarse for its curvature (a point of it too steep), the two-ring alone.
    const Vec3d p = detail::to_double(mesh_.positions[v]);
    std::optional<detail::QuarticModel> model = detail::fit_quartic_model(p, n0, rings_.points(rings_.size()));
    if (!model) model = detail::fit_quartic_model(p, n0, rings_.points(two_ring));
    if (!model) return false;
    lift(v, rings_.vertices().first(std::array<std::size_t, 3>{one_ring, two_ring, rings_.size()}[rings_read_]),
         *model);
    const Vec3d truth = model->normal();
    errors_.clear();
    for (auto& gather : on_model_) {
      const Vec3d moved = gather.vertex(v).normal;
      errors_.push_back(moved == Vec3d{} ? 180 : detail::angle_between(moved, truth) * degrees_per_radian);
    }
    return true;
  }

  // Moves v and `neighbours` onto the model in lifted_: what the methods read at v, the vertices of the faces
  // around v and around its first rings_read_ rings (rings_read). The methods then run on the mesh's own
  // connectivity over lifted_, whose other entries they never read: the same faces in the same order, so the
  // same bits as on a copy of the neighbourhood, without building one and its adjacency (those were half of an
  // estimate).
  void lift(Index v, std::span<const Index> neighbours, const detail::QuarticModel& model) {
    moving_.resize(neighbours.size() + 1);
    moving_[0] = detail::to_double(mesh_.positions[v]);
    for (std::size_t k = 0; k < neighbours.size(); ++k)
      moving_[k + 1] = detail::to_double(mesh_.positions[neighbours[k]]);
    model.lift(moving_);
    lifted_[v] = moving_[0];
    for (std::size_t k = 0; k < neighbours.size(); ++k) lifted_[neighbours[k]] = moving_[k + 1];
    // The methods read only the faces around v (their rings are of points): each computed once for all of
    // them (automatic runs four; recomputing was a sixth of its time). A large face keeps its normal off the
    // model: the rings hold only its vertices next to v (large_face_corners), and recomputing a k-gon at
    // each of its vertices would cost O(k^2).
    lifted_faces_.clear();
    for (Index e = adjacency_.offsets[v]; e < adjacency_.offsets[v + 1]; ++e) {
      const Index f = adjacency_.faces[e], first = mesh_.face_offsets[f], size = mesh_.face_offsets[f + 1] - first;
      lifted_faces_.emplace_back(f, size >= detail::large_face_corners
                                        ? faces_(f)
                                        : face_normal(lifted_mesh_.positions, mesh_.face_indices.subspan(first, size)));
    }
    std::sort(lifted_faces_.begin(), lifted_faces_.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });  // a repeat is the same normal
  }

  // The widest angle between `normal` and the normal of a face at v, in degrees; 180 when every face is
  // degenerate.
  double cone(Index v, Vec3d normal) const {
    double widest = -1;
    for (Index e = adjacency_.offsets[v]; e < adjacency_.offsets[v + 1]; ++e) {
      const Vec3d face = faces_(adjacency_.faces[e]).normal;
      if (face != Vec3d{}) widest = std::fmax(widest, detail::angle_between(normal, face));
    }
    return widest < 0 ? 180 : widest * degrees_per_radian;
  }

  const MeshView<T>& mesh_;
  const VertexCorners& adjacency_;
  NormalErrorOptions options_;
  std::span<const Weighting> methods_;  // estimated on the model: the method, or automatic's candidates
  int rings_read_;                      // rings_read of the method
  detail::PrecomputedFaces faces_;
  detail::FanGatherer<T, detail::PrecomputedFaces> method_, max_;
  detail::NeighbourRings<T> rings_;
  std::vector<Vec3d> lifted_;            // per mesh vertex; only the neighbourhood lift() last moved is meaningful
  MeshView<double> lifted_mesh_;         // lifted_ with the mesh's faces
  std::vector<Vec3d> moving_;            // lift()'s scratch
  detail::FaceNormalList lifted_faces_;  // the faces around the vertex lift() last moved, over lifted_
  std::vector<detail::FanGatherer<double, detail::ListedFaces>> on_model_;  // per methods_ entry
  std::vector<double> errors_;                                              // per methods_ entry, from on_model
};

// Vertices per worker below which another thread is not worth starting (an estimate takes ~10 us).
constexpr std::size_t estimates_per_worker = 256;

}  // namespace

template <class T>
NormalErrorReport per_vertex_normal_errors(const MeshView<T>& mesh, const VertexCorners& adjacency,
                                           const NormalErrorOptions& options, std::span<float> degrees,
                                           std::span<Weighting> choices) {
  check_structure(mesh, "per_vertex_normal_errors", options.threads);
  if (adjacency.offsets.size() != mesh.vertex_count() + 1 || adjacency.corners.size() != mesh.corner_count())
    throw std::invalid_argument("per_vertex_normal_errors: adjacency does not match the mesh");
  if (degrees.size() != mesh.vertex_count())
    throw std::invalid_argument("per_vertex_normal_errors: degrees must have one entry per vertex");
  if (!(options.safety > 0) || !std::isfinite(options.safety))
    throw std::invalid_argument("per_vertex_normal_errors: safety must be positive and finite");
  if (!choices.empty() && (options.method != Weighting::automatic || choices.size() != mesh.vertex_count()))
    throw std::invalid_argument("per_vertex_normal_errors: choices are automatic's, one per vertex");
  NormalErrorReport reports[detail::max_workers];
  const detail::OneRings one_rings = detail::one_rings(mesh, adjacency, options.threads);
  NormalsWorkspace scratch;
  detail::prepare_faces(mesh, adjacency, options.threads, nullptr, scratch, "per_vertex_normal_errors");
  const detail::PrecomputedFaces faces{scratch.face_vectors, scratch.face_scalars};
  detail::parallel_for(
      mesh.vertex_count(), options.threads, estimates_per_worker, [&](int worker, std::size_t begin, std::size_t end) {
        ErrorEstimator<T> estimator(mesh, adjacency, options, one_rings, faces);
        for (std::size_t v = begin; v < end; ++v)
          degrees[v] =
              estimator.estimate(static_cast<Index>(v), reports[worker], choices.empty() ? nullptr : &choices[v]);
      });
  NormalErrorReport total;
  for (const NormalErrorReport& r : reports) {
    total.modelled += r.modelled;
    total.coned += r.coned;
    total.undefined += r.undefined;
  }
  return total;
}

namespace detail {

template <class T>
std::vector<Weighting> automatic_choices(const MeshView<T>& mesh, const VertexCorners& adjacency, const OneRings& rings,
                                         const PrecomputedFaces& faces, int threads) {
  std::vector<Weighting> choices(mesh.vertex_count(), Weighting::max);
  const NormalErrorOptions options{.method = Weighting::automatic, .threads = threads};
  parallel_for(mesh.vertex_count(), threads, estimates_per_worker, [&](int, std::size_t begin, std::size_t end) {
    ErrorEstimator<T> estimator(mesh, adjacency, options, rings, faces);
    for (std::size_t v = begin; v < end; ++v) choices[v] = estimator.choice(static_cast<Index>(v));
  });
  return choices;
}

template std::vector<Weighting> automatic_choices(const MeshView<float>&, const VertexCorners&, const OneRings&,
                                                  const PrecomputedFaces&, int);
template std::vector<Weighting> automatic_choices(const MeshView<double>&, const VertexCorners&, const OneRings&,
                                                  const PrecomputedFaces&, int);

}  // namespace detail

template NormalErrorReport per_vertex_normal_errors(const MeshView<float>&, const VertexCorners&,
                                                    const NormalErrorOptions&, std::span<float>, std::span<Weighting>);
template NormalErrorReport per_vertex_normal_errors(const MeshView<double>&, const VertexCorners&,
                                                    const NormalErrorOptions&, std::span<float>, std::span<Weighting>);

}  // namespace normals
