// The fast path of vertex and corner normals (every weighting but the quadric fit): a fused face pass that
// leaves, per face, the vector each of its corners adds to the weighted sum and, for angle and Max weights,
// one weight per corner; then a gather that is a plain weighted sum of those vectors. Internal.
//
// Term vectors per face (triangles whose edges need no rescaling; other faces get the careful face pass's
// values, the ones of face_normals.h and corner_weight):
//   uniform  the unit normal n                  (weight 1)
//   area     half the cross product, A n        (weight 1)
//   angle    the unit normal n                  (weight: the corner angle, from |cross| and the corner's dot)
//   max      the cross product c = 2 A n        (weight 1 / (|e1|^2 |e2|^2) for the corner's two edges)
// so that weight * vector is the term of vertex_normals.h, up to rounding. A degenerate face has the zero
// vector; a face whose terms would not be finite has NaN, which sends every sum it enters to the careful path.
//
// The gather accepts a sum only when it is plainly nonzero: |sum| above the vanishing threshold taken against
// the sum of the terms' 1-norms (which bounds the sum of their lengths from above, so the verdict is the one
// the exact magnitudes would give). Everything else (vanishing or undecided sums, a single contributing face,
// non-finite terms) goes to FanGatherer with recomputed faces, which applies the policy exactly. So the
// results differ from the careful path's by rounding only, and every status is the careful one.
#pragma once

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>

#include "fan_gatherer.h"
#include "normals/vertex_normals.h"

namespace normals::detail {

// A face's term vector and its 1-norm (x, y, z, |x| + |y| + |z|): with a corner weight w >= 0 the corner's
// term is w times all four, so sums of terms and of their 1-norms are one 4-wide sum.
using FaceTerm = std::array<double, 4>;

// Four doubles as one value (a GCC/clang vector extension), so that a term is added to a sum, or a sum divided
// by its length, by one vector instruction where the machine has one: consecutive faces share vertices, so
// the additions to one sum form a chain through memory, and four scalar chains are four times as long. The
// results are those of the scalar operations, lane by lane.
typedef double Lanes __attribute__((vector_size(32)));
inline Lanes load_lanes(const FaceTerm& a) {
  Lanes l;
  std::memcpy(&l, a.data(), sizeof l);
  return l;
}
inline void store_lanes(FaceTerm& a, Lanes l) {
  std::memcpy(a.data(), &l, sizeof l);
}

struct FaceTermsSummary {
  std::size_t degenerate_faces = 0;
};

// Fills workspace.face_terms (one per face) and, for angle and max, workspace.corner_weights (one per
// corner). Preconditions: check_structure(mesh), weighting is not quadric.
template <class T>
FaceTermsSummary compute_face_terms(const MeshView<T>& mesh, Weighting weighting, int threads,
                                    NormalsWorkspace& workspace);

// Faces per worker from which the scatter below splits, more than a plain loop needs: before the walk, the
// split clears the sums and finds the corners to hand over on all workers, and each worker's first pass over
// the sums misses a cache the other filled.
constexpr std::size_t scatter_items_per_worker = std::size_t{1} << 15;

// Vertices per worker from which a pass over the finished sums splits: below, the sums are in one worker's
// cache, and a second worker reading them took longer than it saved (41k vertices: 0.70 -> 0.81 ms).
constexpr std::size_t sums_items_per_worker = std::size_t{1} << 16;

// What the scatter knows of the faces around each vertex: an adjacency (its entries are in face order), or only
// each vertex's first face. first(v): the smallest face with a corner at v (no_face for none), whose share of the
// faces owns v. Plain data rather than a std::function, so that a pass asking it once a vertex or corner makes
// no indirect call for each.
struct IncidentFaces {
  static constexpr Index no_face = std::numeric_limits<Index>::max();
  std::span<const Index> offsets;  // an adjacency's; empty: `faces` holds each vertex's first face
  std::span<const Index> faces;
  std::span<const Index> corners;  // an adjacency's, or empty
  Index long_span = 0;             // an adjacency's (VertexCorners::long_span), or 0
  std::span<const Index> long_span_vertices;

  static IncidentFaces of(const VertexCorners& adjacency) {
    return {adjacency.offsets, adjacency.faces, adjacency.corners, adjacency.long_span, adjacency.long_span_vertices};
  }
  static IncidentFaces first_only(std::span<const Index> first_faces) { return {{}, first_faces, {}, 0, {}}; }

  bool has_adjacency() const { return !offsets.empty(); }
  Index first(std::size_t v) const {
    if (!has_adjacency()) return faces[v];
    return offsets[v] == offsets[v + 1] ? no_face : faces[offsets[v]];
  }
};

// Sums every vertex's stored terms (compute_face_terms's) in the order of its corners (the adjacency's order,
// so the sums are the gather's, bit for bit) into workspace.vertex_sums, walking the faces in order: faces near
// in the file share vertices, while the faces around one vertex are scattered over the face array. The order of
// additions is the same for any thread count.
template <class T>
void accumulate_vertex_terms(const MeshView<T>& mesh, const IncidentFaces& incident, Weighting weighting, int threads,
                             NormalsWorkspace& workspace);

// The same sums, bit for bit, without storing any per-face array: the face pass and the same scatter fused
// over blocks of faces (what vertex normals need; corner normals keep the terms for their fans). On several
// workers, a mesh of 2^20 faces or more in no spatial order with an adjacency stores them after all (the face
// terms in workspace.face_terms; for angle and max, each corner's weighted term in corner_terms) and gathers
// each vertex's sum from them. Returns what compute_face_terms would.
template <class T>
FaceTermsSummary sum_vertex_terms(const MeshView<T>& mesh, const IncidentFaces& incident, Weighting weighting,
                                  int threads, NormalsWorkspace& workspace);

// Whether a vertex's or fan's sum of terms (with the sum of their 1-norms in sum[3]) over `entries` corners is
// plainly nonzero, so that its direction is the normal (see the top of this file). A single corner always
// takes the careful path, which gives its face's normal bit for bit.
inline bool plainly_nonzero(const FaceTerm& sum, std::size_t entries) {
  return plainly_nonzero(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2], sum[3], entries) != 0;
}

template <class T>
class TermGatherer {
 public:
  TermGatherer(const MeshView<T>& mesh, const VertexCorners& adjacency, Weighting weighting,
               const NormalsWorkspace& workspace)
      : adjacency_(adjacency),
        terms_(workspace.face_terms),
        weights_(weighting == Weighting::angle || weighting == Weighting::max
                     ? std::span<const double>(workspace.corner_weights)
                     : std::span<const double>()),
        unit_terms_(weighting == Weighting::uniform || weighting == Weighting::angle),
        careful_(mesh, adjacency, weighting, RecomputedFaces<T>{&mesh}) {}

  template <class Entries>
  VertexResult fan(const Entries& entries) {
    if (entries.size() == 1) return single(*entries.begin());
    // The additions of accumulate_vertex_terms, in the same order, so a whole vertex's fan is its normal.
    FaceTerm sum{};
    for (const Index i : entries) {
      const FaceTerm& term = terms_[adjacency_.faces[i]];
      if (term[3] == 0) continue;  // degenerate face: contributes nothing
      const double w = weights_.empty() ? 1.0 : weights_[adjacency_.corners[i]];
      for (int k = 0; k < 4; ++k) sum[k] += weights_.empty() ? term[k] : w * term[k];
    }
    if (plainly_nonzero(sum, entries.size()))
      return {normalized_or_zero(Vec3d{sum[0], sum[1], sum[2]}), NormalStatus::ok};
    return careful_.fan(entries);
  }

  // A fan of one corner (a crease corner, the tip of a boundary): its face's normal as it is, the careful
  // path's answer for a face with a positive weight, without recomputing the corner weight.
  VertexResult single(Index entry) {
    const Index face = adjacency_.faces[entry];
    const FaceTerm& term = terms_[face];
    const double weight = weights_.empty() ? 1.0 : weights_[adjacency_.corners[entry]];
    if (!(term[3] > 0 && term[3] < std::numeric_limits<double>::infinity() && weight > 0))
      return careful_.fan(IndexRange{entry, entry + 1});
    // Uniform and angle terms are the unit normal itself; area and Max terms are multiples of it.
    if (unit_terms_) return {{term[0], term[1], term[2]}, NormalStatus::ok};
    return {careful_.direction(face), NormalStatus::ok};
  }

  void prefetch(Index face) const { __builtin_prefetch(&terms_[face]); }

  // A vector along the face's normal (zero when degenerate), for the crease test, which is scale-invariant.
  Vec3d direction(Index face) const {
    const FaceTerm& term = terms_[face];
    return std::isfinite(term[3]) ? Vec3d{term[0], term[1], term[2]} : careful_.direction(face);
  }

 private:
  const VertexCorners& adjacency_;
  std::span<const FaceTerm> terms_;
  std::span<const double> weights_;
  bool unit_terms_;
  FanGatherer<T, RecomputedFaces<T>> careful_;
};

}  // namespace normals::detail
