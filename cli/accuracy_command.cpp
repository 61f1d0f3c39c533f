// `normals accuracy`: every method against the exact normals of analytic surfaces, with its cost.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "accuracy.h"
#include "commands.h"
#include "normals/io/file_io.h"
#include "parameters.h"

namespace normals::cli {
namespace {

struct AccuracyOptions {
  std::vector<std::string> surfaces;
  std::vector<std::string> tessellations;
  std::vector<std::string> resolutions;
  std::vector<std::string> methods;
  int repetitions = 5;
  std::string format = "table";
  std::string plot;
  std::string output;
};

int run_accuracy(const AccuracyOptions& options) {
  accuracy::Grid grid = accuracy::default_grid();
  grid.repetitions = options.repetitions;
  if (!options.surfaces.empty()) grid.surfaces = split_list(options.surfaces);
  if (!options.methods.empty()) grid.methods = split_list(options.methods);
  for (const std::string& m : grid.methods)
    if (const std::string why = accuracy::check_method(m); !why.empty()) throw CLI::ValidationError("--methods", why);
  if (!options.tessellations.empty()) {
    grid.tessellations.clear();
    for (const std::string& name : split_list(options.tessellations)) {
      const auto t = surfaces::parse_tessellation(name);
      if (!t) throw CLI::ValidationError("--tessellations", "unknown tessellation '" + name + "' (uv, ico, irregular)");
      grid.tessellations.push_back(*t);
    }
  }
  if (!options.resolutions.empty()) {
    grid.resolutions.clear();
    for (const std::string& text : split_list(options.resolutions)) {
      std::size_t end = 0;
      int n = 0;
      try {
        n = std::stoi(text, &end);
      } catch (const std::exception&) {
        end = 0;
      }
      if (end != text.size() || n < 3 || n > surfaces::max_resolution)
        throw CLI::ValidationError("--resolutions", "'" + text + "' is not a whole number in [3, " +
                                                        std::to_string(surfaces::max_resolution) + "]");
      grid.resolutions.push_back(n);
    }
  }
  accuracy::Format format;
  if (options.format == "table")
    format = accuracy::Format::table;
  else if (options.format == "csv")
    format = accuracy::Format::csv;
  else if (options.format == "json")
    format = accuracy::Format::json;
  else
    throw CLI::ValidationError("--format", "unknown format '" + options.format + "' (table, csv, json)");

  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> skipped;
  const std::vector<accuracy::Row> rows = accuracy::run(grid, &skipped);
  const std::string text = accuracy::format_rows(rows, accuracy::convergence_orders(rows), format);
  if (options.output.empty() || options.output == "-")
    std::fwrite(text.data(), 1, text.size(), stdout);
  else
    io::write_file_atomically(options.output, [&](std::string& out) { out = text; });
  if (!options.plot.empty())
    io::write_file_atomically(options.plot, [&](std::string& out) { out = accuracy::plot_png(rows); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const std::string& s : skipped) std::fprintf(stderr, "note: %s\n", s.c_str());
  std::fprintf(stderr, "accuracy: %zu measurements in %.1f s\n", rows.size(), seconds);
  return 0;
}

}  // namespace

Command add_accuracy_command(CLI::App& app) {
  auto options = std::make_shared<AccuracyOptions>();
  CLI::App* sub = app.add_subcommand(
      "accuracy", "Measure every normal method against exact normals of analytic surfaces, with its cost");
  sub->add_option("--surfaces", options->surfaces, "Comma-separated surfaces (default: all)");
  sub->add_option("--tessellations", options->tessellations, "Comma-separated: uv, ico, irregular (default: all)");
  sub->add_option("--resolutions", options->resolutions, "Comma-separated resolutions (default: 32,64,128)");
  sub->add_option("--methods", options->methods,
                  "Comma-separated: weightings, exact, openmesh, openmesh-area, cgal (default: all)");
  sub->add_option("--repetitions", options->repetitions, "Timed runs per measurement; the median is reported")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  sub->add_option("--format", options->format, "table | csv | json")->capture_default_str();
  sub->add_option("--plot", options->plot, "Also write a PNG plot (gnuplot): error against time and resolution");
  sub->add_option("-o,--output", options->output, "Write the table here instead of standard output");
  return [options] { return run_accuracy(*options); };
}

}  // namespace normals::cli
