// The harness's output: a table for people, CSV and JSON for programs, a gnuplot PNG for the README.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "accuracy.h"

namespace normals::accuracy {
namespace {

std::string number(double value, const char* format = "%.3g") {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string optional_number(const std::optional<double>& value, const char* format = "%.3g") {
  return value ? number(*value, format) : "-";
}

const Order* find_order(const std::vector<Order>& orders, const Row& row) {
  for (const Order& o : orders)
    if (o.surface_name == row.surface_name && o.tessellation == row.tessellation && o.method == row.method) return &o;
  return nullptr;
}

// Per mesh, auto's mean error against the best other registered method's; then each registered method's mean
// error averaged over every mesh that has them all.
std::string automatic_against_the_best(const std::vector<Row>& rows) {
  const std::string automatic(to_string(Weighting::automatic));
  std::map<std::tuple<std::string, int, int>, std::vector<const Row*>> meshes;
  std::vector<std::tuple<std::string, int, int>> order;
  for (const Row& r : rows) {
    if (!parse_weighting(r.method)) continue;
    const auto key = std::make_tuple(r.surface_name, static_cast<int>(r.tessellation), r.resolution);
    if (meshes[key].empty()) order.push_back(key);
    meshes[key].push_back(&r);
  }
  std::string out;
  std::map<std::string, double> sums;
  std::size_t counted = 0;
  char line[256];
  for (const auto& key : order) {
    const std::vector<const Row*>& group = meshes[key];
    const Row* own = nullptr;
    const Row* best = nullptr;
    for (const Row* r : group) {
      if (r->method == automatic)
        own = r;
      else if (!best || r->vertex_errors.mean < best->vertex_errors.mean)
        best = r;
    }
    if (!own || !best) continue;
    if (out.empty()) out = "\nauto against the best other registered method (mean error)\n";
    std::snprintf(line, sizeof line, "%-16s %-9s %4d  auto %9.3g  best %9.3g (%s)  ratio %.2f\n",
                  std::get<0>(key).c_str(), std::string(surfaces::to_string(own->tessellation)).c_str(),
                  own->resolution, own->vertex_errors.mean, best->vertex_errors.mean, best->method.c_str(),
                  best->vertex_errors.mean > 0 ? own->vertex_errors.mean / best->vertex_errors.mean : 1.0);
    out += line;
    for (const Row* r : group) sums[r->method] += r->vertex_errors.mean;
    ++counted;
  }
  if (counted == 0) return out;
  out += "mean error averaged over these " + std::to_string(counted) + " meshes:";
  for (const auto& [method, sum] : sums) {
    std::snprintf(line, sizeof line, " %s %.3g", method.c_str(), sum / static_cast<double>(counted));
    out += line;
  }
  return out + "\n";
}

std::string table(const std::vector<Row>& rows, const std::vector<Order>& orders) {
  std::string out;
  char line[512];
  const char* header = "%-34s %-9s %4s %7s %-17s %9s %9s %9s %9s %9s %5s %8s %17s %7s %6s %8s %8s\n";
  std::snprintf(line, sizeof line, header, "surface", "mesh", "N", "verts", "method", "mean deg", "rms deg", "p95 deg",
                "max deg", "ns/vert", "evals", "left out", "crease mean/max", "est rho", "bound", "est/true", "est ns");
  out += line;
  std::string previous;
  for (const Row& r : rows) {
    const std::string group =
        r.surface + std::string(surfaces::to_string(r.tessellation)) + std::to_string(r.resolution);
    if (!previous.empty() && group != previous) out += '\n';
    previous = group;
    const std::string left_out = std::to_string(r.undefined) + "+" + std::to_string(r.boundary);
    const std::string crease = r.crease_corner_errors
                                   ? number(r.crease_corner_errors->mean) + " / " + number(r.crease_corner_errors->max)
                                   : "-";
    const std::string evaluations = r.evaluations ? std::to_string(*r.evaluations) : "-";
    std::snprintf(line, sizeof line, "%-34s %-9s %4d %7zu %-17s %9s %9s %9s %9s %9s %5s %8s %17s %7s %6s %8s %8s\n",
                  r.surface.c_str(), std::string(surfaces::to_string(r.tessellation)).c_str(), r.resolution, r.vertices,
                  r.method.c_str(), number(r.vertex_errors.mean).c_str(), number(r.vertex_errors.rms).c_str(),
                  number(r.vertex_errors.p95).c_str(), number(r.vertex_errors.max).c_str(),
                  optional_number(r.nanoseconds_per_vertex, "%.0f").c_str(), evaluations.c_str(), left_out.c_str(),
                  crease.c_str(), r.estimate ? number(r.estimate->rank_correlation, "%.2f").c_str() : "-",
                  r.estimate ? (number(100 * r.estimate->bounded, "%.0f") + "%").c_str() : "-",
                  r.estimate ? number(r.estimate->median_ratio).c_str() : "-",
                  optional_number(r.estimate_nanoseconds_per_vertex, "%.0f").c_str());
    out += line;
  }

  // Orders: one line per surface and tessellation, one column per method.
  std::vector<std::string> methods;
  for (const Order& o : orders)
    if (std::find(methods.begin(), methods.end(), o.method) == methods.end()) methods.push_back(o.method);
  out += "\nconvergence order p (mean error ~ h^p, least squares over the resolutions)\n";
  std::snprintf(line, sizeof line, "%-16s %-9s", "surface", "mesh");
  out += line;
  for (const std::string& m : methods) {
    std::snprintf(line, sizeof line, " %13s", m.c_str());
    out += line;
  }
  out += '\n';
  std::set<std::pair<std::string, int>> done;
  for (const Order& o : orders) {
    if (!done.insert({o.surface_name, static_cast<int>(o.tessellation)}).second) continue;
    std::snprintf(line, sizeof line, "%-16s %-9s", o.surface_name.c_str(),
                  std::string(surfaces::to_string(o.tessellation)).c_str());
    out += line;
    for (const std::string& m : methods) {
      std::optional<double> p;
      bool exact = false;
      for (const Order& q : orders)
        if (q.surface_name == o.surface_name && q.tessellation == o.tessellation && q.method == m) {
          p = q.order;
          exact = q.exact;
        }
      std::snprintf(line, sizeof line, " %13s", exact ? "exact" : optional_number(p, "%.2f").c_str());
      out += line;
    }
    out += '\n';
  }
  out += automatic_against_the_best(rows);
  out +=
      "\nexact: every error below 1e-9 degrees (rounding); left out: vertices without an exact normal + "
      "boundary vertices; crease: per-corner error at the left-out crease vertices; est: the per-vertex error "
      "estimate (normal_errors.h): Spearman rank correlation with the true error, the share of vertices it bounds, "
      "the median estimate / true error, its cost\n";
  return out;
}

std::string csv(const std::vector<Row>& rows, const std::vector<Order>& orders) {
  std::string out =
      "surface,tessellation,resolution,vertices,mean_edge,method,count,missing,mean_deg,rms_deg,p95_deg,max_deg,"
      "ns_per_vertex,evaluations,undefined,boundary,crease_mean_deg,crease_max_deg,order,estimate_rank_correlation,"
      "estimate_bounded,estimate_median_ratio,estimate_ns_per_vertex\n";
  for (const Row& r : rows) {
    const Order* o = find_order(orders, r);
    out += "\"" + r.surface + "\"," + std::string(surfaces::to_string(r.tessellation)) + "," +
           std::to_string(r.resolution) + "," + std::to_string(r.vertices) + "," + number(r.mean_edge, "%.6g") + "," +
           r.method + "," + std::to_string(r.vertex_errors.count) + "," + std::to_string(r.vertex_errors.missing) +
           "," + number(r.vertex_errors.mean, "%.6g") + "," + number(r.vertex_errors.rms, "%.6g") + "," +
           number(r.vertex_errors.p95, "%.6g") + "," + number(r.vertex_errors.max, "%.6g") + "," +
           (r.nanoseconds_per_vertex ? number(*r.nanoseconds_per_vertex, "%.1f") : "") + "," +
           (r.evaluations ? std::to_string(*r.evaluations) : "") + "," + std::to_string(r.undefined) + "," +
           std::to_string(r.boundary) + "," +
           (r.crease_corner_errors ? number(r.crease_corner_errors->mean, "%.6g") : "") + "," +
           (r.crease_corner_errors ? number(r.crease_corner_errors->max, "%.6g") : "") + "," +
           (o && o->order ? number(*o->order, "%.3f") : "") + "," +
           (r.estimate ? number(r.estimate->rank_correlation, "%.4f") : "") + "," +
           (r.estimate ? number(r.estimate->bounded, "%.4f") : "") + "," +
           (r.estimate ? number(r.estimate->median_ratio, "%.4g") : "") + "," +
           (r.estimate_nanoseconds_per_vertex ? number(*r.estimate_nanoseconds_per_vertex, "%.1f") : "") + "\n";
  }
  return out;
}

nlohmann::json errors_json(const AngularErrors& e) {
  return {{"count", e.count}, {"missing", e.missing}, {"mean_deg", e.mean},
          {"rms_deg", e.rms}, {"p95_deg", e.p95},     {"max_deg", e.max}};
}

std::string json(const std::vector<Row>& rows, const std::vector<Order>& orders) {
  nlohmann::json out = {{"rows", nlohmann::json::array()}, {"orders", nlohmann::json::array()}};
  for (const Row& r : rows) {
    nlohmann::json row = {{"surface", r.surface},
                          {"tessellation", surfaces::to_string(r.tessellation)},
                          {"resolution", r.resolution},
                          {"vertices", r.vertices},
                          {"mean_edge", r.mean_edge},
                          {"method", r.method},
                          {"vertex_errors", errors_json(r.vertex_errors)},
                          {"undefined", r.undefined},
                          {"boundary", r.boundary}};
    row["ns_per_vertex"] = r.nanoseconds_per_vertex ? nlohmann::json(*r.nanoseconds_per_vertex) : nullptr;
    row["evaluations"] = r.evaluations ? nlohmann::json(*r.evaluations) : nullptr;
    row["crease_corner_errors"] = r.crease_corner_errors ? errors_json(*r.crease_corner_errors) : nullptr;
    row["estimate"] = r.estimate ? nlohmann::json{{"rank_correlation", r.estimate->rank_correlation},
                                                  {"bounded", r.estimate->bounded},
                                                  {"median_ratio", r.estimate->median_ratio},
                                                  {"ns_per_vertex", r.estimate_nanoseconds_per_vertex.value_or(0)}}
                                 : nlohmann::json(nullptr);
    out["rows"].push_back(row);
  }
  for (const Order& o : orders)
    out["orders"].push_back({{"surface", o.surface_name},
                             {"tessellation", surfaces::to_string(o.tessellation)},
                             {"method", o.method},
                             {"order", o.order ? nlohmann::json(*o.order) : nullptr}});
  return out.dump(2) + "\n";
}

// Appends "'FILE' using 1:2 with STYLE title 'TITLE', " (piecewise: GCC 12 warns falsely on "'" + string).
// Text as a gnuplot single-quoted string: a quote inside is doubled (a path or name with one broke the script,
// and could have run commands of its own).
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

void add_plot_item(std::string& list, const std::filesystem::path& data, const char* style, const std::string& title) {
  list += quoted(data.string()) + " using 1:2 with " + style + " title " + quoted(title) + ", ";
}

}  // namespace

std::string format_rows(const std::vector<Row>& rows, const std::vector<Order>& orders, Format format) {
  switch (format) {
    case Format::table: return table(rows, orders);
    case Format::csv: return csv(rows, orders);
    case Format::json: return json(rows, orders);
  }
  return {};
}

std::string plot_png(const std::vector<Row>& rows) {
  if (rows.empty()) throw std::runtime_error("nothing to plot");
  // The irregular meshes when measured (where the methods differ most), else the first tessellation.
  surfaces::Tessellation kind = rows.front().tessellation;
  for (const Row& r : rows)
    if (r.tessellation == surfaces::Tessellation::irregular) kind = r.tessellation;
  int finest = 0;
  for (const Row& r : rows) finest = std::max(finest, r.resolution);

  // Per method and resolution: the average over surfaces of the mean error, and the median time. The exact
  // normals are the bar, not a point on the plot.
  struct Cell {
    double error_sum = 0;
    int count = 0;
    std::vector<double> times;
  };
  std::map<std::string, std::map<int, Cell>> cells;
  std::vector<std::string> methods;
  for (const Row& r : rows) {
    // Mesh methods only: the implicit gradients (error 1e-15 to 1e-2, independent of the mesh) are in the table.
    if (r.tessellation != kind || r.method == "exact" || r.evaluations) continue;
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
    Cell& cell = cells[r.method][r.resolution];
    cell.error_sum += r.vertex_errors.mean;
    ++cell.count;
    if (r.nanoseconds_per_vertex) cell.times.push_back(*r.nanoseconds_per_vertex);
  }

  const std::filesystem::path directory =
      std::filesystem::temp_directory_path() / ("normals-plot-" + std::to_string(::getpid()));
  std::filesystem::create_directories(directory);
  std::string script = "set terminal pngcairo size 1400,600 font 'Liberation Sans,11'\n";
  // Into the private folder: the caller writes the bytes where they go (a temporary file beside a path that
  // named a folder was left behind when the rename failed).
  const std::filesystem::path png = directory / "plot.png";
  script += "set output " + quoted(png.string()) +
            "\nset multiplot layout 1,2\nset logscale xy\nset grid\n"
            "set key outside right top\n";
  std::string pareto = "set title 'Accuracy against cost: " + std::string(surfaces::to_string(kind)) +
                       " meshes, N = " + std::to_string(finest) +
                       " (average over surfaces)'\nset xlabel 'time per vertex (ns, one thread)'\n"
                       "set ylabel 'mean angular error (degrees)'\nplot ";
  std::string convergence = "set title 'Convergence: " + std::string(surfaces::to_string(kind)) +
                            " meshes (average over surfaces)'\nset xlabel 'resolution N (edges around the surface)'\n"
                            "set ylabel 'mean angular error (degrees)'\nplot ";
  int index = 0;
  bool any_pareto = false;
  for (const std::string& m : methods) {
    const std::filesystem::path data = directory / ("method" + std::to_string(index++) + ".dat");
    std::ofstream file(data);
    std::optional<std::pair<double, double>> at_finest;
    for (const auto& [resolution, cell] : cells[m]) {
      const double error = cell.error_sum / cell.count;
      std::vector<double> times = cell.times;
      std::sort(times.begin(), times.end());
      const double time = times.empty() ? NAN : times[times.size() / 2];
      file << resolution << ' ' << error << ' ' << time << '\n';
      if (resolution == finest && !times.empty()) at_finest = {time, error};
    }
    add_plot_item(convergence, data, "linespoints lw 2", m);
    if (at_finest) {
      const std::filesystem::path point = directory / ("point" + std::to_string(index) + ".dat");
      std::ofstream(point) << at_finest->first << ' ' << at_finest->second << '\n';
      add_plot_item(pareto, point, "points pt 7 ps 2", m);
      any_pareto = true;
    }
  }
  if (any_pareto) script += pareto.substr(0, pareto.size() - 2) + "\n";
  script += convergence.substr(0, convergence.size() - 2) + "\nunset multiplot\n";
  const std::filesystem::path script_path = directory / "plot.gp", messages = directory / "gnuplot.txt";
  std::ofstream(script_path) << script;
  // Through the shell, its arguments quoted for it; gnuplot's messages to a file (they went into our output).
  const auto shell_quoted = [](const std::string& text) {
    std::string out = "'";
    for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
  };
  const std::string command =
      "gnuplot " + shell_quoted(script_path.string()) + " >" + shell_quoted(messages.string()) + " 2>&1";
  const int status = std::system(command.c_str());
  const int exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::string said, bytes;
  {
    std::ifstream in(messages);
    std::getline(in, said);
    std::ifstream image(png, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(image), std::istreambuf_iterator<char>());
  }
  std::filesystem::remove_all(directory);
  if (exit_code == 127) throw std::runtime_error("gnuplot is not installed (Debian: gnuplot-nox)");
  if (exit_code != 0 || bytes.empty())
    throw std::runtime_error("gnuplot failed (exit status " + std::to_string(exit_code) + ")" +
                             (said.empty() ? "" : ": " + said));
  return bytes;
}

}  // namespace normals::accuracy
