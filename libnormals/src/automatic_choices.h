// Weighting::automatic's choice of method per vertex. Internal.
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "fan_gatherer.h"
#include "fit_starts.h"
#include "neighbour_rings.h"
#include "normals/mesh.h"
#include "normals/vertex_corners.h"
#include "normals/weighting.h"

namespace normals::detail {

// Per vertex, whichever of angle, max, quadric and jet has the smallest error on the quartic model of its
// three-ring (normal_errors.h; the first of them on a tie), the jet where no model fits. Bit-identical for any
// thread count. `one_rings`: one_rings(mesh, adjacency), which the caller's fits use too; `faces`: the face
// pass's normals and areas (prepare_faces, face_pass.h).
template <class T>
std::vector<Weighting> automatic_choices(const MeshView<T>& mesh, const VertexCorners& adjacency,
                                         const OneRings& one_rings, const PrecomputedFaces& faces, int threads);

// The preconditions of options.automatic_choices (vertex_normals.h), std::invalid_argument naming `caller`.
inline void check_given_choices(std::span<const Weighting> given, Weighting weighting, std::size_t vertices,
                                const char* caller) {
  if (given.empty()) return;
  const std::string name(caller);
  if (weighting != Weighting::automatic)
    throw std::invalid_argument(name + ": automatic_choices are for Weighting::automatic only");
  if (given.size() != vertices) throw std::invalid_argument(name + ": automatic_choices.size() != vertex count");
  for (const Weighting w : given)
    if (w != Weighting::angle && w != Weighting::max && w != Weighting::quadric && w != Weighting::jet)
      throw std::invalid_argument(name + ": automatic_choices hold a method automatic does not choose");
}

// What a fit method reads beyond each vertex's faces, built once per call for vertex and corner normals alike:
// the one-ring lists (one_rings_for), each vertex's start (max_fit_starts) and, for Weighting::automatic, each
// vertex's method (empty otherwise). Preconditions: max_fit_starts's.
struct FitInputs {
  OneRings one_rings;
  FitStarts starts;
  std::vector<Weighting> choices;  // automatic_choices', or a copy of the caller's (a byte per vertex)
};

// `given`: the caller's choices for Weighting::automatic (options.automatic_choices, which the caller checked by
// check_given_choices on entry), or empty to choose here.
template <class T>
FitInputs fit_inputs(const MeshView<T>& mesh, const VertexCorners& adjacency, Weighting weighting, int threads,
                     NormalsWorkspace& scratch, std::span<const Weighting> given) {
  FitInputs inputs{one_rings_for(mesh, adjacency, weighting, threads),
                   max_fit_starts(mesh, adjacency, threads, scratch),
                   std::vector<Weighting>(given.begin(), given.end())};
  if (weighting == Weighting::automatic && given.empty())
    inputs.choices =
        automatic_choices(mesh, adjacency, inputs.one_rings, {scratch.face_vectors, scratch.face_scalars}, threads);
  return inputs;
}

}  // namespace normals::detail
