// The weighted sum behind vertex and corner normals: corner weights, the vanishing test and its canonical
// (input-order independent) re-summation, and the fallback chain of vertex_normals.h. Internal.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "fit_starts.h"
#include "geometry.h"
#include "neighbour_rings.h"
#include "normals/face_normals.h"
#include "normals/methods.h"
#include "normals/vertex_normals.h"
#include "quadric_fit.h"

namespace normals::detail {

using detail::power_of_two_scale;
using detail::to_double;
using detail::unit_roundoff;

// A sum vanishes when cancellation leaves less than this fraction of the summed magnitudes: beyond it the
// direction is set by the rounding of the inputs, not by the geometry.
constexpr double vanishing_fraction = 0x1p-30;

enum class Verdict { nonzero, zero, undecided };

// The thresholds, as fractions of the summed magnitudes, that the exact |sum| of k terms is above (nonzero)
// or below (zero) for certain when a sum computed in one particular order lies beyond them: the vanishing
// fraction widened by the recursive-summation error bound. Every path decides with these (classify, the fast
// path's plainly_nonzero), so that they all agree.
inline double nonzero_fraction(std::size_t k) {
  const double slack = 4 * static_cast<double>(k + 4) * unit_roundoff;
  return vanishing_fraction * (1 + slack) + 2 * slack;
}
inline double zero_fraction(std::size_t k) {
  const double slack = 4 * static_cast<double>(k + 4) * unit_roundoff;
  return vanishing_fraction * (1 - slack) - 2 * slack;
}

// The fast path's verdict on a sum of k >= 2 terms whose 1-norms add up to norm_sum (which bounds the sum of
// their lengths): 1 where the sum is plainly nonzero, so its direction is the normal; 0 for every other sum
// (vanishing, undecided, one term, a magnitude whose square is not a normal double), which the careful path
// decides. An int computed without branches, so that loops over vertices vectorize.
inline int plainly_nonzero(double squared_sum, double norm_sum, std::size_t k) {
  const double above = nonzero_fraction(k) * norm_sum;
  return int{k >= 2} & int{norm_sum > 0x1p-400} & int{norm_sum < 0x1p+400} & int{squared_sum > above * above};
}

// Whether |sum| <= vanishing_fraction * magnitude holds for the exact sum of k terms, judged on a sum computed
// in one particular order. Undecided when the recursive-summation error bound straddles the threshold: then
// only a canonical order gives an answer independent of the input order.
inline Verdict classify(Vec3d sum, double magnitude, std::size_t k) {
  if (magnitude == 0) return Verdict::zero;  // every term is exactly zero, in any order
  double above = nonzero_fraction(k);
  double below = zero_fraction(k);
  double squared;
  if (magnitude > 0x1p-400 && magnitude < 0x1p+400) {
    squared = dot(sum, sum);
    above *= magnitude;
    below *= magnitude;
  } else {
    // Scaled exactly so the magnitude (which bounds every component of the sum) is near 1: no square can
    // overflow or underflow, and 1 / magnitude (infinite for a subnormal one) is never formed.
    const int exponent = -std::ilogb(magnitude);
    const Vec3d relative = times_power_of_two(sum, exponent);
    squared = dot(relative, relative);
    const double reference = std::ldexp(magnitude, exponent);
    above *= reference;
    below *= reference;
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
    case Weighting::quadric:  // the fits start from the Max-weighted normal
    case Weighting::jet:
    case Weighting::automatic:  // resolved per vertex before (FanGatherer's choices); Max as a fit's start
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
    // Twice the face's area (from its two shortest edges, as the fast path's sine is) where it is known: on a
    // sliver the corner's own edges lose the short side to rounding, and their cross product shrinks to a
    // subnormal or to zero while the face has an area; the angle is then tiny, not zero, in both paths.
    // Scaled before doubling: twice a finite area may overflow.
    sine_part = face_area > 0 && std::isfinite(face_area) ? 2 * (face_area * scale * scale) : length(c);
    cosine_part = dot(e1, e2);
  } else {
    sine_part = dot(c, face_normal);
    cosine_part = dot(e1, e2) - dot(e1, face_normal) * dot(e2, face_normal);
  }
  double weight;
  if (weighting == Weighting::uniform || weighting == Weighting::area || weighting == Weighting::angle) {
    weight = std::atan2(sine_part, cosine_part);
    if (weight < 0) weight += 2 * std::numbers::pi;
  } else {
    // |sin theta| / (|e1| |e2|) = |e1 x e2|_plane / (|e1|^2 |e2|^2), undone scaling: times scale^2.
    const double denominator = dot(e1, e1) * dot(e2, e2);
    weight = denominator > 0 ? std::fabs(sine_part) / denominator * (scale * scale) : 0;
  }
  return std::isfinite(weight) ? weight : 0;
}

// One face's term of a weighted sum: weight times its unit normal, and the weight.
struct WeightedTerm {
  Vec3d vector;
  double weight;
};

// Re-sums `terms` sorted by value, so that sum and decision do not depend on the order of faces or vertices in
// the input; replaces `accumulator` by the canonical sum. `terms` is reordered.
inline Verdict sum_canonically(std::vector<WeightedTerm>& terms, Accumulator& accumulator) {
  std::sort(terms.begin(), terms.end(), [](const WeightedTerm& a, const WeightedTerm& b) {
    return std::tie(a.vector.x, a.vector.y, a.vector.z, a.weight) <
           std::tie(b.vector.x, b.vector.y, b.vector.z, b.weight);
  });
  accumulator = {};
  for (const WeightedTerm& t : terms) accumulator.add(t.vector, t.weight);
  return length(accumulator.sum) > vanishing_fraction * accumulator.magnitude ? Verdict::nonzero : Verdict::zero;
}

struct VertexResult {
  Vec3d normal;
  NormalStatus status = NormalStatus::ok;
};

// The indices [first, last) as a range (std::views::iota is beyond clang 14 with libstdc++ 12).
struct IndexRange {
  Index first, last;
  struct iterator {
    Index i;
    Index operator*() const { return i; }
    iterator& operator++() {
      ++i;
      return *this;
    }
    bool operator!=(const iterator& other) const { return i != other.i; }
  };
  iterator begin() const { return {first}; }
  iterator end() const { return {last}; }
  std::size_t size() const { return last - first; }
};

// Where the careful gather gets unit face normals and areas: from the quadric path's face pass ...
struct PrecomputedFaces {
  std::span<const Vec3d> normals;
  std::span<const double> areas;
  FaceNormal operator()(Index face) const { return {normals[face], areas[face]}; }
};

// Faces with their normals, sorted by face: the entry of `face`, or null.
using FaceNormalList = std::vector<std::pair<Index, FaceNormal>>;
inline const FaceNormal* find_face(const FaceNormalList& list, Index face) {
  const auto it = std::lower_bound(list.begin(), list.end(), face,
                                   [](const std::pair<Index, FaceNormal>& e, Index f) { return e.first < f; });
  return it != list.end() && it->first == face ? &it->second : nullptr;
}

// ... or from such a list, which holds every face asked for (the error estimates' faces around one vertex,
// computed once for all the methods they run there) ...
struct ListedFaces {
  const FaceNormalList* list;
  FaceNormal operator()(Index face) const { return *find_face(*list, face); }
};

// ... or computed again where needed (the fallback of the fast gather, face_terms.h, which has no unit
// normals of its own): the same function, so the same bits; a large face's (large_face_corners) remembered.

template <class T>
struct RecomputedFaces {
  const MeshView<T>* mesh;
  // The normals of the faces of large_face_corners or more corners, computed once (large_face_normals),
  // sorted by face: recomputing a k-gon's normal at each of its k vertices would cost O(k^2).
  const FaceNormalList* large = nullptr;

  FaceNormal operator()(Index face) const {
    const Index first = mesh->face_offsets[face];
    const Index size = mesh->face_offsets[face + 1] - first;
    if (large && size >= large_face_corners)
      if (const FaceNormal* listed = find_face(*large, face)) return *listed;
    return face_normal(mesh->positions, mesh->face_indices.subspan(first, size));
  }
};

// The faces RecomputedFaces looks up rather than recomputes, with their normals, in face order.
template <class T>
FaceNormalList large_face_normals(const MeshView<T>& mesh) {
  FaceNormalList large;
  for (std::size_t f = 0; f + 1 < mesh.face_offsets.size(); ++f) {
    const Index first = mesh.face_offsets[f], size = mesh.face_offsets[f + 1] - first;
    if (size >= large_face_corners)
      large.emplace_back(static_cast<Index>(f), face_normal(mesh.positions, mesh.face_indices.subspan(first, size)));
  }
  return large;
}

// Sums weighted face normals over a set of a vertex's adjacency entries (all of them for a vertex normal, one
// fan's for a corner normal) and applies the degeneracy policy of vertex_normals.h, carefully: exact
// magnitudes, the rounding-bound test, the canonical re-summation.
template <class T, class Faces>
class FanGatherer {
 public:
  // `choices`: for Weighting::automatic, each vertex's method (its fans use it); empty otherwise. `one_rings`:
  // for the fits' wider rings (neighbour_rings.h), or null. `starts`: what a fit refines at a whole vertex
  // (fit_starts.h), or null (or empty) to sum it here.
  FanGatherer(const MeshView<T>& mesh, const VertexCorners& adjacency, Weighting weighting, Faces faces,
              std::span<const Weighting> choices = {}, const OneRings* one_rings = nullptr,
              const FitStarts* starts = nullptr)
      : mesh_(mesh),
        adjacency_(adjacency),
        weighting_(weighting),
        fit_(is_fit(weighting)),
        faces_(faces),
        choices_(choices),
        starts_(starts && !starts->normals.empty() ? starts : nullptr),
        rings_(mesh, adjacency, one_rings) {
    if ((weighting == Weighting::automatic) != !choices.empty())
      throw std::logic_error("FanGatherer: the automatic method needs each vertex's choice, and only it");
  }

  void prefetch(Index) const {}  // face data in face order or recomputed: nothing worth asking for

  // A vector along the face's normal (zero when degenerate), for the crease test.
  Vec3d direction(Index face) const { return faces_(face).normal; }

  // The normal of a whole vertex.
  VertexResult vertex(std::size_t v) {
    const Index begin = adjacency_.offsets[v];
    const Index end = adjacency_.offsets[v + 1];
    if (begin == end) return {{}, NormalStatus::isolated};
    return fan(IndexRange{begin, end});
  }

  // The normal of a set of adjacency entries (a range of Index), in the order given.
  template <class Entries>
  VertexResult fan(const Entries& entries) {
    if (!choices_.empty() && entries.size() > 0) {
      const Weighting chosen = choices_[mesh_.face_indices[adjacency_.corners[*entries.begin()]]];
      return fan(entries, chosen, is_fit(chosen));
    }
    return fan(entries, weighting_, fit_);
  }

  // Vertex v's jet, its cubic queued to be solved with others' (quadric_fit.h), where vertex(v) would fit one
  // from a start at the whole vertex: true, its result given to write(v, result) now or by flush_jets; false,
  // nothing done (the caller asks vertex(v)). Only for the jet itself (not auto's choices, nor fans).
  template <class Write>
  bool defer_jet(std::size_t v, const Write& write) {
    if (weighting_ != Weighting::jet || !starts_ || !choices_.empty()) return false;
    const Index begin = adjacency_.offsets[v], end = adjacency_.offsets[v + 1];
    if (begin == end || !starts_->refinable[v] || has_large_face(IndexRange{begin, end})) return false;
    const auto center = static_cast<Index>(v);
    rings_.start_jet_rings(center);
    PendingJet& pending = pending_[pending_count_];
    std::optional<Vec3d> immediate;
    if (!prepare_jet_system(to_double(mesh_.positions[v]), starts_->normals[v], rings_.points(rings_.size()),
                            pending.system, immediate)) {
      write(v, VertexResult{immediate ? *immediate : starts_->normals[v], NormalStatus::ok});
      return true;
    }
    pending.vertex = center;
    if (++pending_count_ == jet_batch) flush_jets(write);
    return true;
  }

  // The queued jets solved and written (write(v, result)); a cubic that is ill-conditioned is fitted again the
  // one-vertex way, which then fits the quadric.
  template <class Write>
  void flush_jets(const Write& write) {
    std::array<JetSystem*, jet_batch> systems;
    for (std::size_t k = 0; k < pending_count_; ++k) systems[k] = &pending_[k].system;
    solve_jet_systems(std::span(systems).first(pending_count_));
    const std::size_t count = pending_count_;
    pending_count_ = 0;  // before vertex() below, which may not queue
    for (std::size_t k = 0; k < count; ++k) {
      const PendingJet& pending = pending_[k];
      if (!pending.system.solved) {
        write(pending.vertex, vertex(pending.vertex));
        continue;
      }
      const std::optional<Vec3d> fitted = jet_system_normal(pending.system);
      write(pending.vertex, VertexResult{fitted ? *fitted : pending.system.n0, NormalStatus::ok});
    }
  }

  // What a fit refines at vertex v: its Max normal summed canonically, with the policy's status; `refinable`:
  // whether a fit refines it (weighted_normal's).
  VertexResult fit_start(std::size_t v, bool& refinable) {
    refinable = false;
    const Index begin = adjacency_.offsets[v];
    const Index end = adjacency_.offsets[v + 1];
    if (begin == end) return {{}, NormalStatus::isolated};
    return weighted_normal(IndexRange{begin, end}, Weighting::max, true, refinable);
  }

 private:
  template <class Entries>
  VertexResult fan(const Entries& entries, Weighting weighting, bool fit) {
    if (fit && starts_ && is_whole(entries)) return from_start(entries, weighting);
    bool refinable;
    const VertexResult result = weighted_normal(entries, weighting, fit, refinable);
    if (fit && refinable) return {refine_by_fit(entries, result.normal, weighting), NormalStatus::ok};
    return result;
  }

  // The weighted sum's normal under the policy of vertex_normals.h, the sum taken in canonical order when
  // `canonical`: a fit's start, whose rounding the fit amplifies by its conditioning, must be the same bits in
  // any input order. `refinable`: whether a fit refines it (a nonzero sum of two or more faces).
  template <class Entries>
  VertexResult weighted_normal(const Entries& entries, Weighting weighting, bool canonical, bool& refinable) {
    refinable = false;
    const std::size_t k = entries.size();
    Accumulator weighted, uniform;
    std::size_t contributing = 0;
    Vec3d only_normal;
    terms_.clear();  // kept for the canonical re-summation
    for (const Index i : entries) {
      const Index face = adjacency_.faces[i];
      const FaceNormal face_data = faces_(face);
      const Vec3d n = face_data.normal;
      if (n == Vec3d{}) continue;  // degenerate face: contributes nothing
      ++contributing;
      only_normal = n;
      const double w = corner_weight(mesh_, weighting, face, adjacency_.corners[i], n, face_data.area);
      weighted.add(w * n, w);
      uniform.add(n, 1);
      terms_.push_back({w * n, w});
    }

    // One face: its normal as it is (normalizing a unit vector again could move it by an ulp). A zero weight
    // (a Max corner with a zero-length edge) still takes the uniform fallback below.
    if (contributing == 1 && weighted.magnitude > 0) return {only_normal, NormalStatus::ok};
    Verdict verdict = classify(weighted.sum, weighted.magnitude, k);
    if (verdict == Verdict::undecided || canonical) verdict = decide_canonically(weighted);
    if (verdict == Verdict::nonzero) {
      refinable = true;
      return {normalized_or_zero(weighted.sum), NormalStatus::ok};
    }
    if (weighting == Weighting::uniform) return {{}, NormalStatus::undefined};

    verdict = classify(uniform.sum, uniform.magnitude, k);
    if (verdict == Verdict::undecided) {
      collect_terms(entries, Weighting::uniform);
      verdict = decide_canonically(uniform);
    }
    if (verdict == Verdict::nonzero) return {normalized_or_zero(uniform.sum), NormalStatus::fallback};
    return {{}, NormalStatus::undefined};
  }

  // Whether the entries (never empty) are all of their vertex's.
  template <class Entries>
  bool is_whole(const Entries& entries) const {
    const Index center = mesh_.face_indices[adjacency_.corners[*entries.begin()]];
    return entries.size() == adjacency_.offsets[center + 1] - adjacency_.offsets[center];
  }

  // A whole vertex's fit from its start, with fan()'s outcomes: a start that is not refinable (no normal, the
  // uniform fallback, one face's normal) stands as it is.
  template <class Entries>
  VertexResult from_start(const Entries& entries, Weighting weighting) {
    const Index center = mesh_.face_indices[adjacency_.corners[*entries.begin()]];
    if (!starts_->refinable[center]) return {starts_->normals[center], starts_->status[center]};
    return {refine_by_fit(entries, starts_->normals[center], weighting), NormalStatus::ok};
  }

  // The fit over the other vertices of the entries' faces (the one-ring, or the fan's part of it). A whole
  // vertex (a fan holding all its corners: crease 180 gives the vertex normal) widens it: the quadric to the
  // two-ring below five neighbours, the jet to the two-ring, and on to the three-ring while that has fewer
  // than the cubic's 12 points (a low valence, a boundary); a corner's fan keeps the quadric over its own
  // faces. Keeps `normal` where the fit is ill-posed or the vertex is a sharp feature (quadric_fit.h).
  // A fan with a large face (large_face_corners) keeps `normal` too: the rings take from such a face only the
  // center's two neighbours along it, which leave the face's side of the surface unsampled (a fit over them
  // would follow the other faces alone, as if the polygon were not there).
  template <class Entries>
  bool has_large_face(const Entries& entries) const {
    for (const Index i : entries) {
      const Index face = adjacency_.faces[i];
      if (mesh_.face_offsets[face + 1] - mesh_.face_offsets[face] >= large_face_corners) return true;
    }
    return false;
  }

  template <class Entries>
  Vec3d refine_by_fit(const Entries& entries, Vec3d normal, Weighting weighting) {
    if (has_large_face(entries)) return normal;
    const Index center = mesh_.face_indices[adjacency_.corners[*entries.begin()]];  // entries are never empty here
    const bool whole = is_whole(entries);
    const Vec3d p = to_double(mesh_.positions[center]);
    if (whole && weighting == Weighting::jet) {
      rings_.start_jet_rings(center);
      // Refused (a point of the wider ring too steep: a coarse mesh's strong curvature, or a feature within
      // the two-ring): the estimate stays. Measured: the quadric over the one-ring instead is worse than it on
      // coarse irregular tori (1.66 against 1.41 degrees at 16 edges around).
      const std::optional<Vec3d> fitted = jet_fit_normal(p, normal, rings_.points(rings_.size()));
      return fitted ? *fitted : normal;
    }
    rings_.start(center);
    if (whole) {
      rings_.add_one_ring(center);
    } else {
      for (const Index i : entries) rings_.add_face(adjacency_.faces[i], adjacency_.corners[i]);
    }
    if (whole && rings_.size() < 5) rings_.widen(0);
    const std::optional<Vec3d> fitted = quadric_fit_normal(p, normal, rings_.points(rings_.size()));
    return fitted ? *fitted : normal;
  }

  // Fills terms_ with the entries' terms under `weighting` (degenerate faces contribute none).
  template <class Entries>
  void collect_terms(const Entries& entries, Weighting weighting) {
    terms_.clear();
    for (const Index i : entries) {
      const Index face = adjacency_.faces[i];
      const FaceNormal face_data = faces_(face);
      const Vec3d n = face_data.normal;
      if (n == Vec3d{}) continue;
      const double w = corner_weight(mesh_, weighting, face, adjacency_.corners[i], n, face_data.area);
      terms_.push_back({w * n, w});
    }
  }

  Verdict decide_canonically(Accumulator& accumulator) { return sum_canonically(terms_, accumulator); }

  const MeshView<T>& mesh_;
  const VertexCorners& adjacency_;
  Weighting weighting_;
  bool fit_;  // a fit (methods.h): the weighted normal refined by refine_by_fit
  Faces faces_;
  std::span<const Weighting> choices_;  // Weighting::automatic: per vertex
  const FitStarts* starts_;             // or null
  std::vector<WeightedTerm> terms_;     // scratch of the canonical path, reused across the vertices of one worker
  NeighbourRings<T> rings_;             // scratch of the fit
  struct PendingJet {
    Index vertex;
    JetSystem system;
  };
  std::array<PendingJet, jet_batch> pending_;  // defer_jet's queue, its first pending_count_
  std::size_t pending_count_ = 0;
};

}  // namespace normals::detail
