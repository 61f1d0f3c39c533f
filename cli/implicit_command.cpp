// `normals implicit SHAPE --gradient METHOD -o OUT.ply`: a polygonized implicit surface with gradient normals.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <string>

#include <sys/resource.h>

#include "commands.h"
#include "normals/implicit/gradient.h"
#ifdef NORMALS_HAVE_POLYGONIZE
#include "normals/implicit/polygonize.h"
#endif
#include "normals/io/mesh_file.h"
#include "normals/io/shape_file.h"
#include "normals_options.h"
#include "parameters.h"

namespace normals::cli {
namespace {

#ifdef NORMALS_HAVE_POLYGONIZE
// Mesh_3 has no budget of its own, and some legal shapes (a tiny facet size on a large shape) take hours:
// the process's CPU time is limited around it, and running out ends the program with a message.
void on_time_limit(int) {
  static const char message[] =
      "error: implicit: polygonizing ran out of its time budget (--time-limit SECONDS raises it; 0: none)\n";
  (void)!::write(2, message, sizeof message - 1);
  ::_exit(1);
}

// Limits the CPU time from now on to `seconds` more (none for 0); returns the limit it replaced.
rlimit limit_cpu_time(double seconds) {
  rlimit previous{};
  ::getrlimit(RLIMIT_CPU, &previous);
  if (seconds <= 0) return previous;
  rusage used{};
  ::getrusage(RUSAGE_SELF, &used);
  const double spent = static_cast<double>(used.ru_utime.tv_sec + used.ru_stime.tv_sec);
  rlimit limit = previous;
  const auto wanted = static_cast<rlim_t>(std::ceil(spent + seconds));
  if (limit.rlim_max != RLIM_INFINITY && wanted > limit.rlim_max) return previous;  // a tighter limit is set
  limit.rlim_cur = wanted;
  ::signal(SIGXCPU, on_time_limit);
  ::setrlimit(RLIMIT_CPU, &limit);
  return previous;
}
#endif

PolygonMesh polygonized(const implicit::ImplicitShape& shape, double facet_size, double time_limit) {
#ifdef NORMALS_HAVE_POLYGONIZE
  const rlimit previous = limit_cpu_time(time_limit);
  PolygonMesh mesh = implicit::polygonize(shape, {.facet_size = facet_size});
  ::setrlimit(RLIMIT_CPU, &previous);  // the budget is polygonizing's: computing and writing are not limited
  ::signal(SIGXCPU, SIG_DFL);
  return mesh;
#else
  (void)shape;
  (void)facet_size;
  (void)time_limit;
  throw std::runtime_error("implicit: this program was built without CGAL, so without its polygonizer (CGAL Mesh_3)");
#endif
}

struct ImplicitOptions {
  std::string shape;
  std::vector<std::string> parameters;
  std::string shape_file;
  std::string gradient = "dual";
  std::optional<double> step;
  bool single_precision = false;
  double facet_size = 0;
  double time_limit = 300;  // CPU seconds for polygonizing; 0: none
  std::string output;
  bool quiet = false;
};

int run_implicit(const ImplicitOptions& options) {
  if (options.shape.empty() == options.shape_file.empty())
    throw CLI::ValidationError("implicit", "give either a SHAPE name or --shape-file");
  const auto method = implicit::parse_gradient_method(options.gradient);
  if (!method) throw CLI::ValidationError("--gradient", "unknown method '" + options.gradient + "'");
  const auto format = io::format_from_extension(options.output);
  if (!format || (*format != io::FileFormat::ply && *format != io::FileFormat::obj))
    throw CLI::ValidationError("-o", "implicit writes .ply or .obj");
  if (options.step && !(*options.step > 0 && std::isfinite(*options.step)))
    throw CLI::ValidationError("--step", "must be positive and finite");
  const implicit::ImplicitShape shape = [&] {
    if (!options.shape_file.empty()) return io::read_shape_file(options.shape_file);
    try {
      return implicit::make_implicit_shape(options.shape, parse_parameters(options.parameters, "--param"));
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--param", e.what());
    }
  }();

  const std::string name = options.shape_file.empty() ? "implicit " + options.shape : options.shape_file;
  if (options.single_precision)
    if (const std::string why = implicit::float_unevaluable_reason(shape); !why.empty())
      throw std::invalid_argument(name + ": --float: " + why);
  auto start = std::chrono::steady_clock::now();
  const PolygonMesh mesh = [&] {
    try {
      return polygonized(shape, options.facet_size, options.time_limit);
    } catch (const std::invalid_argument& e) {  // a shape refused: say which
      throw std::invalid_argument(name + ": " + e.what());
    }
  }();
  const double mesh_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  start = std::chrono::steady_clock::now();
  io::NormalsAttribute normals;
  std::size_t creases = 0, singular = 0, near_crease = 0;
  const double facet = options.facet_size > 0 ? options.facet_size : shape.feature_size() / 3;
  double largest_value = 0;
  const implicit::GradientOptions gradient{*method, options.step};
  for (const Vec3d& p : mesh.positions) {
    implicit::GradientStatus status;
    if (options.single_precision) {
      const auto n = implicit::implicit_normal(
          shape, Vec3f{static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)}, gradient);
      normals.values.push_back({n.normal.x, n.normal.y, n.normal.z});
      status = n.status;
    } else {
      const auto n = implicit::implicit_normal(shape, p, gradient);
      normals.values.push_back(n.normal);
      status = n.status;
    }
    creases += status == implicit::GradientStatus::crease;
    singular += status == implicit::GradientStatus::singular;
    largest_value = std::max(largest_value, std::fabs(shape.evaluate(p)));
    // Vertices this close to a CSG crease get one side's normal: a mesh shades them as if smooth.
    near_crease += shape.crease_margin(p) < 0.5 * facet;
  }
  const double normal_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  const io::MeshFile file = io::make_mesh_file(mesh, *format);
  io::write_mesh_file(options.output, file, *format, normals);
  if (!options.quiet)
    std::fprintf(stderr,
                 "%zu vertices, %zu triangles (Mesh_3, %.0f ms); %s normals in %.1f ms: %zu flagged at a crease, %zu "
                 "singular (zero normal), %zu within half a facet of a CSG crease; largest |f| at a vertex %.2g\n",
                 mesh.vertex_count(), mesh.face_count(), mesh_ms, options.gradient.c_str(), normal_ms, creases,
                 singular, near_crease, largest_value);
  return 0;
}

}  // namespace

Command add_implicit_command(CLI::App& app) {
  auto options = std::make_shared<ImplicitOptions>();
  CLI::App* sub = app.add_subcommand("implicit", "Polygonize an implicit surface (CGAL Mesh_3) with gradient normals");
  const std::string names = join_names(implicit::implicit_shape_names());
  sub->add_option("SHAPE", options->shape, "Shape: " + names);
  sub->add_option("--param", options->parameters, "Shape parameter NAME=VALUE (repeatable); cx, cy, cz move it");
  sub->add_option("--shape-file", options->shape_file, "A CSG tree in JSON instead of a named shape");
  sub->add_option("--gradient", options->gradient, "analytic | dual | forward | central | central4 | tetrahedral")
      ->capture_default_str();
  sub->add_option("--step", options->step, "Finite-difference step (default: the automatic rule)");
  sub->add_flag("--float", options->single_precision, "Evaluate the gradients in float");
  sub->add_option("--facet-size", options->facet_size, "Largest facet circumradius (default: feature size / 3)")
      ->check(number_in(0, 1e100));
  sub->add_option("--time-limit", options->time_limit, "CPU seconds polygonizing may take (0: no limit)")
      ->check(number_in(0, 1e9))
      ->capture_default_str();
  sub->add_option("-o,--output", options->output, "Output .ply or .obj")->required();
  sub->add_flag("-q,--quiet", options->quiet, "No summary on stderr");
  return [options] { return run_implicit(*options); };
}

}  // namespace normals::cli
