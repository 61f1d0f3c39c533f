// The vertex-normal weightings; their names, descriptions and the list of all are the registry's (methods.h).
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace normals {

// How the unit normals n_f of the faces around a vertex are weighted in n_v = normalize(sum_f w_f n_f).
// e1, e2 are the two edges leaving the vertex in face f, theta the interior corner angle between them.
enum class Weighting {
  uniform,  // w = 1 (per corner).
  area,     // w = area of f: the sum of area vectors.
  angle,    // w = theta, in (0, 2 pi): Thuermer & Wuethrich 1998.
  max,      // w = |sin theta| / (|e1| |e2|): Nelson Max 1999, exact when the one-ring lies on a sphere.
  quadric,  // Not a weight: the Max-weighted normal refined by a weighted least-squares quadric over the
            // one-ring (two-ring below five neighbours; a corner's fan uses its own faces only; no refinement
            // at a sharp feature, where a neighbour lies over 30 degrees off the tangent plane). O(h^2) on
            // irregular meshes where every weighting above is O(h): more accurate than all of them from
            // about 30 edges around a surface on; on coarser meshes Max is. About 20x the cost of angle (~1 us/vertex).
  jet,      // Not a weight: the Max-weighted normal refined by a weighted least-squares cubic height function
            // over the two-ring (quadric_fit.h), O(h^3) on irregular meshes; the quadric fit where the two-ring
            // has too few points or the cubic is ill-conditioned, and for a corner's fan (its own faces only).
  automatic,  // Per vertex, whichever of angle, max, quadric and jet has the smallest estimated error there
              // (normal_errors.h: each run on the vertex's neighbourhood moved onto a quartic model of its
              // three-ring); the jet where no model fits. A corner's fan takes its vertex's choice.
};
// The rings of quadric, jet and automatic do not widen through a vertex of more than 1024 corners, or of
// faces that bring it more neighbours than 1024 triangles would (a hub: the apex of a huge fan), so a hub's
// neighbours fit their own neighbourhoods, not its whole ring each; and a
// polygon of 16 or more corners joins a ring by the vertex's two neighbours along it, not by all its corners.
// The fits keep their start (the max normal) at a vertex or fan with such a polygon, whose side of the
// surface those rings leave unsampled; the error estimates leave its normal as it is on the model.

std::string_view to_string(Weighting weighting);
std::optional<Weighting> parse_weighting(std::string_view name);
std::span<const Weighting> all_weightings();

}  // namespace normals
