// The registry of normal methods: each is registered once here (its name, a one-line description, whether it
// is a per-corner weight or a fit, its default parameters), and every command's help, validation and error
// messages, and every place that runs "all methods" (compute, render, compare, accuracy, the benchmarks),
// take them from it.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "normals/weighting.h"

namespace normals {

enum class MethodKind {
  weight,  // n_v = normalize(sum of w_c n_f): a weight per corner (vertex_normals.h)
  fit,     // a weighted sum refined by fitting a surface to the neighbourhood
};

struct MethodInfo {
  Weighting weighting;
  std::string_view name;     // as typed on a command line: "angle"
  std::string_view summary;  // one line, for --help
  MethodKind kind;
  std::string_view parameters;  // its fixed parameters, in words ("" for none)
};

// Every registered method, in the order help lists them (cheapest classic weightings first).
std::span<const MethodInfo> registered_methods();

// Whether the method fits a surface to the neighbourhood (MethodKind::fit) rather than weighting corners.
bool is_fit(Weighting weighting);

// The method named `name`, or nullptr.
const MethodInfo* find_method(std::string_view name);
const MethodInfo& method_info(Weighting weighting);

// "uniform, area, angle, max, quadric": for help texts and messages.
std::string method_names(std::string_view separator = ", ");
// One line per method, "  name  summary", for a command's --help footer.
std::string method_help();
// "unknown method 'x' (known: uniform, area, ...)".
std::string unknown_method_message(std::string_view name);

// The method named `name`; throws std::invalid_argument(unknown_method_message(name)) otherwise.
Weighting parse_method(std::string_view name);

}  // namespace normals
