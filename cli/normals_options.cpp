#include "normals_options.h"

#include <algorithm>
#include <cmath>

#include "normals/io/sharp_edges.h"
#include "normals/methods.h"

namespace normals::cli {

CLI::Validator number_in(double low, double high) {
  const std::string range = "[" + CLI::detail::to_string(low) + ", " + CLI::detail::to_string(high) + "]";
  return CLI::Validator(
      [low, high, range](std::string& text) -> std::string {
        double x = 0;
        if (!CLI::detail::lexical_cast(text, x)) return "'" + text + "' is not a number";
        if (!(x >= low && x <= high)) return "'" + text + "' is not in " + range;
        return {};
      },
      "NUMBER in " + range);
}

NormalsOptionHandles add_normals_options(CLI::App& command, NormalsOptions& options, const NormalsOptionSet& set) {
  NormalsOptionHandles handles;
  const auto keep = [&handles](CLI::Option* option) {
    handles.all.push_back(option);
    return option;
  };
  std::vector<std::string> names;
  for (const MethodInfo& m : registered_methods()) names.emplace_back(m.name);
  if (set.exact) names.emplace_back("exact");
  handles.method =
      keep(command
               .add_option(set.method_flag, options.method,
                           "Normal method: " + method_names(", ") + (set.exact ? ", or exact (analytic surfaces)" : ""))
               ->check(CLI::IsMember(names))
               ->capture_default_str());
  handles.crease = keep(
      command
          .add_option("--crease", options.crease,
                      "Corner normals: edges whose faces meet at more than DEG degrees are sharp (0: all, 180: none)")
          ->check(number_in(0, 180)));
  if (set.sharp_sources) {
    keep(command.add_flag("--ignore-smoothing-groups", options.ignore_smoothing_groups,
                          "Do not take OBJ smoothing groups (s) as sharp edges"));
    keep(command.add_flag("--keep-sharp-from-normals", options.keep_sharp_from_normals,
                          "Every edge across which the file's own normals differ stays sharp"));
    keep(command.add_flag("--ignore-normal-splits", options.ignore_normal_splits,
                          "Welded copies of a vertex with different normals of the file's own do not keep their edge "
                          "sharp"));
  }
  if (set.sharp_edge_file)
    keep(command.add_option("--sharp-edges", options.sharp_edges_file,
                            "File of sharp edges, one a line: two 0-based vertex indices"));
  if (set.weld_and_orient) {
    keep(command
             .add_option("--weld", options.weld,
                         "Weld vertices by position within EPS times the bounding-box diagonal (default: exactly "
                         "equal positions); the file's vertices are kept")
             ->expected(0, 1)
             ->default_str("0")
             ->check(number_in(0, 1)));
    keep(
        command.add_flag("--no-weld", options.no_weld, "Compute over the file's vertices as they are, seams included"));
    keep(command.add_flag("--orient", options.orient,
                          "Make faces consistently oriented per connected component (outward when closed) first"));
  }
  if (set.threads)
    keep(command
             .add_option("--threads", options.threads,
                         "Worker threads (0: all cores); results are identical for any count")
             ->check(CLI::NonNegativeNumber)
             ->capture_default_str());
  return handles;
}

bool NormalsOptionHandles::any_given() const {
  return std::any_of(all.begin(), all.end(), [](const CLI::Option* o) { return o->count() > 0; });
}

io::NormalsRequest normals_request(const NormalsOptions& options, std::size_t vertex_count) {
  if (options.no_weld && options.weld) throw CLI::ValidationError("--no-weld", "cannot be combined with --weld");
  if (options.keep_sharp_from_normals && options.ignore_normal_splits)
    throw CLI::ValidationError("--ignore-normal-splits", "cannot be combined with --keep-sharp-from-normals");
  io::NormalsRequest request;
  request.method = parse_method(options.method);
  request.crease_degrees = options.crease;
  request.smoothing_groups = !options.ignore_smoothing_groups;
  request.sharp_from_normals = options.keep_sharp_from_normals ? io::SharpFromNormals::all
                               : options.ignore_normal_splits  ? io::SharpFromNormals::off
                                                               : io::SharpFromNormals::splits;
  if (!options.sharp_edges_file.empty())
    request.sharp_edges = io::read_sharp_edge_list(options.sharp_edges_file, vertex_count);
  request.weld = options.no_weld ? std::nullopt : std::optional<double>(options.weld.value_or(0.0));
  request.orient = options.orient;
  request.threads = options.threads;
  return request;
}

}  // namespace normals::cli
