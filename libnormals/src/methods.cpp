#include "normals/methods.h"

#include <array>
#include <stdexcept>

namespace normals {
namespace {

// A new method is one more entry here (and its implementation: see CONTRIBUTING.md).
constexpr std::array<MethodInfo, 7> methods{{
    {Weighting::uniform, "uniform", "every incident face counts the same (OpenMesh's update_normals)",
     MethodKind::weight, ""},
    {Weighting::area, "area", "faces weighted by area: the sum of area vectors", MethodKind::weight, ""},
    {Weighting::angle, "angle", "faces weighted by the corner angle (Thuermer & Wuethrich): the default",
     MethodKind::weight, ""},
    {Weighting::max, "max", "Nelson Max's weights, exact when the one-ring lies on a sphere", MethodKind::weight, ""},
    {Weighting::quadric, "quadric", "the max normal refined by a least-squares quadric fit: second order",
     MethodKind::fit, "one-ring (two-ring below 5 neighbours); no refinement beyond 30 degrees off the tangent plane"},
    {Weighting::jet, "jet", "the max normal refined by a least-squares cubic (jet) fit over the two-ring: third order",
     MethodKind::fit,
     "two-ring, at least 12 points, else the quadric; a corner's fan: the quadric over its faces; no refinement "
     "beyond 30 degrees off the tangent plane"},
    {Weighting::automatic, "auto",
     "per vertex, the method with the smallest estimated error (angle, max, quadric or jet): the most accurate",
     MethodKind::fit,
     "chosen on a quartic model of the three-ring (normal_errors.h); the jet where none fits; ~300x angle's cost"},
}};

}  // namespace

std::span<const MethodInfo> registered_methods() {
  return methods;
}

const MethodInfo* find_method(std::string_view name) {
  for (const MethodInfo& m : methods)
    if (m.name == name) return &m;
  return nullptr;
}

bool is_fit(Weighting weighting) {
  return method_info(weighting).kind == MethodKind::fit;
}

const MethodInfo& method_info(Weighting weighting) {
  for (const MethodInfo& m : methods)
    if (m.weighting == weighting) return m;
  throw std::invalid_argument("method_info: unregistered weighting");
}

std::string method_names(std::string_view separator) {
  std::string names;
  for (const MethodInfo& m : methods) {
    if (!names.empty()) names += separator;
    names += m.name;
  }
  return names;
}

std::string method_help() {
  std::string text;
  for (const MethodInfo& m : methods) {
    text += "  ";
    text += m.name;
    text.append(m.name.size() < 9 ? 9 - m.name.size() : 1, ' ');
    text += m.summary;
    if (m.kind == MethodKind::fit) text += " [fit]";
    text += "\n";
  }
  return text;
}

std::string unknown_method_message(std::string_view name) {
  return "unknown method '" + std::string(name) + "' (known: " + method_names() + ")";
}

Weighting parse_method(std::string_view name) {
  if (const MethodInfo* m = find_method(name)) return m->weighting;
  throw std::invalid_argument(unknown_method_message(name));
}

// weighting.h's names come from the registry too.
std::string_view to_string(Weighting weighting) {
  for (const MethodInfo& m : methods)
    if (m.weighting == weighting) return m.name;
  return "unknown";
}

std::optional<Weighting> parse_weighting(std::string_view name) {
  if (const MethodInfo* m = find_method(name)) return m->weighting;
  return std::nullopt;
}

std::span<const Weighting> all_weightings() {
  static constexpr auto weightings = [] {
    std::array<Weighting, methods.size()> all{};
    for (std::size_t i = 0; i < methods.size(); ++i) all[i] = methods[i].weighting;
    return all;
  }();
  return weightings;
}

}  // namespace normals
