#include "normals/weighting.h"

#include <array>

namespace normals {
namespace {
constexpr std::array weightings{Weighting::uniform, Weighting::area, Weighting::angle, Weighting::max,
                                Weighting::quadric};
}

std::string_view to_string(Weighting weighting) {
  switch (weighting) {
    case Weighting::uniform: return "uniform";
    case Weighting::area: return "area";
    case Weighting::angle: return "angle";
    case Weighting::max: return "max";
    case Weighting::quadric: return "quadric";
  }
  return "unknown";
}

std::optional<Weighting> parse_weighting(std::string_view name) {
  for (const Weighting w : weightings)
    if (to_string(w) == name) return w;
  return std::nullopt;
}

std::span<const Weighting> all_weightings() {
  return weightings;
}

}  // namespace normals
