// `normals compare A B` and `normals compare A --method M`: how far apart two sets of normals are.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.h"
#include "normals/angular_error.h"
#include "normals/io/file_normals.h"
#include "normals/io/mesh_file.h"
#include "normals/methods.h"
#include "normals_options.h"

namespace normals::cli {
namespace {

struct CompareOptions {
  std::string first;
  std::string second;
  NormalsOptions normals;
  bool with_method = false;  // --method given
};

bool usable(Vec3d n) {
  return is_finite(n) && n != Vec3d{};
}

void print(const std::string& what, std::span<const Vec3d> a, std::span<const Vec3d> b, const char* element) {
  std::vector<Vec3d> kept_a, kept_b;
  std::size_t left_out = 0, worst = 0;
  double worst_angle = -1;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!usable(a[i]) || !usable(b[i])) {
      ++left_out;
      continue;
    }
    kept_a.push_back(a[i]);
    kept_b.push_back(b[i]);
    const double angle = angle_degrees(a[i], b[i]);
    if (angle > worst_angle) {
      worst_angle = angle;
      worst = i;
    }
  }
  if (kept_a.empty())  // statistics of nothing would read as a perfect match
    throw std::invalid_argument(what + ": no " + element + " has a usable normal on both sides (" +
                                std::to_string(left_out) + " left out)");
  const AngularErrors e = angular_errors(kept_a, kept_b);
  std::printf("%s, per %s: %zu compared, %zu left out (no usable normal on one side)\n", what.c_str(), element, e.count,
              left_out);
  std::printf("angle (degrees): mean %.6g  rms %.6g  p95 %.6g  max %.6g\n", e.mean, e.rms, e.p95, e.max);
  if (worst_angle >= 0) std::printf("largest at %s %zu\n", element, worst);
}

int run_compare(const CompareOptions& options) {
  if (options.second.empty() == !options.with_method)
    throw CLI::ValidationError("compare", "give either a second file B or --method M");
  const io::MeshFile a = io::read_mesh_file(options.first, std::nullopt, {}, options.normals.threads);
  const std::optional<io::NormalsAttribute> own = io::file_normals(a);
  const PolygonMesh& mesh = a.mesh();

  if (options.with_method) {
    if (!own) throw std::invalid_argument(options.first + ": has no normals of its own to compare with");
    const io::FileNormals computed = io::compute_file_normals(a, normals_request(options.normals, mesh.vertex_count()));
    // Set against the file's normals as compute would have written them: rounded to their storage precision.
    io::NormalsAttribute method = computed.normals;
    if (io::stores_normals_as_float(a))
      for (Vec3d& n : method.values) n = {double(float(n.x)), double(float(n.y)), double(float(n.z))};
    const std::string what =
        options.first + " against " + options.normals.method +
        (options.normals.crease ? " with a crease of " + std::to_string(*options.normals.crease) + " deg" : "");
    if (!own->per_corner() && !method.per_corner())
      print(what, own->values, method.values, "vertex");
    else
      print(what, io::per_corner_values(mesh, *own), io::per_corner_values(mesh, method), "corner");
    return 0;
  }

  const io::MeshFile b = io::read_mesh_file(options.second, std::nullopt, {}, options.normals.threads);
  const std::optional<io::NormalsAttribute> other = io::file_normals(b);
  if (!own) throw std::invalid_argument(options.first + ": has no normals");
  if (!other) throw std::invalid_argument(options.second + ": has no normals");
  const PolygonMesh& mesh_b = b.mesh();
  if (mesh.face_offsets != mesh_b.face_offsets)
    throw std::invalid_argument(options.first + " and " + options.second +
                                ": different faces (counts or sizes); compare needs the same topology");
  const std::string what = options.first + " against " + options.second;
  // Per vertex when both are per vertex over the same vertices; per corner otherwise (a PLY written with
  // crease normals has its vertices split, but its corners still match the original's).
  if (!own->per_corner() && !other->per_corner() && mesh.face_indices == mesh_b.face_indices &&
      own->values.size() == other->values.size())
    print(what, own->values, other->values, "vertex");
  else
    print(what, io::per_corner_values(mesh, *own), io::per_corner_values(mesh_b, *other), "corner");
  return 0;
}

}  // namespace

Command add_compare_command(CLI::App& app) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* sub =
      app.add_subcommand("compare", "Angular differences between the normals of two files, or of a file and a method");
  sub->add_option("A", options->first, "Mesh with normals")->required();
  sub->add_option("B", options->second, "Second mesh with normals, same faces");
  NormalsOptionSet set;
  set.method_flag = "--method,-w,--weighting";
  CLI::Option* method = add_normals_options(*sub, options->normals, set).method;
  sub->footer(
      "With --method: A's own normals against the normals compute would write for A with the same options.\n"
      "Methods:\n" +
      method_help());
  return [options, method] {
    options->with_method = method->count() > 0;
    return run_compare(*options);
  };
}

}  // namespace normals::cli
