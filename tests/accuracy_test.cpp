// The accuracy harness: measured convergence orders, the fit against the classic weightings, the peers.
#include "accuracy.h"

#include <map>

#include <gtest/gtest.h>

#include "normals/methods.h"

namespace normals {
namespace {

using accuracy::Row;
using surfaces::Tessellation;

// One run shared by the tests: three surfaces with both curvature signs or anisotropy, the regular and the
// irregular grid, the resolutions of the default grid.
const std::vector<Row>& measured() {
  static const std::vector<Row> rows = [] {
    accuracy::Grid grid;
    grid.surfaces = {"ellipsoid", "torus", "heightfield"};
    grid.tessellations = {Tessellation::uv, Tessellation::irregular};
    grid.resolutions = {32, 64, 128};
    grid.methods = {"uniform", "area",     "angle",         "max",  "quadric",  "jet",
                    "auto",    "openmesh", "openmesh-area", "cgal", "cgal-jet3"};
    grid.repetitions = 1;
    return accuracy::run(grid);
  }();
  return rows;
}

std::optional<double> order_of(const std::string& surface, Tessellation kind, const std::string& method) {
  static const std::vector<accuracy::Order> orders = accuracy::convergence_orders(measured());
  for (const accuracy::Order& o : orders)
    if (o.surface_name == surface && o.tessellation == kind && o.method == method) return o.order;
  ADD_FAILURE() << "no order for " << surface << " " << method;
  return std::nullopt;
}

TEST(Accuracy, ClassicWeightingsAreSecondOrderOnRegularGrids) {
  // Measured: 1.79 to 2.04 (area on the ellipsoid is the lowest).
  for (const std::string surface : {"ellipsoid", "torus", "heightfield"})
    for (const std::string method : {"uniform", "area", "angle"}) {
      const auto p = order_of(surface, Tessellation::uv, method);
      ASSERT_TRUE(p.has_value());
      EXPECT_NEAR(*p, 2.0, 0.3) << surface << " " << method;
    }
}

TEST(Accuracy, ClassicWeightingsAreFirstOrderOnIrregularMeshesAndTheFitSecondOrder) {
  // Measured: 0.97 to 1.34 for the weightings (Max on the height field the highest), 1.97 to 2.08 for the fit.
  for (const std::string surface : {"ellipsoid", "torus", "heightfield"}) {
    for (const std::string method : {"uniform", "area", "angle", "max"}) {
      const auto p = order_of(surface, Tessellation::irregular, method);
      ASSERT_TRUE(p.has_value());
      EXPECT_NEAR(*p, 1.1, 0.35) << surface << " " << method;
    }
    const auto fit = order_of(surface, Tessellation::irregular, "quadric");
    ASSERT_TRUE(fit.has_value());
    EXPECT_NEAR(*fit, 2.0, 0.3) << surface;
  }
}

TEST(Accuracy, TheFitBeatsTheBestClassicWeightingOnIrregularMeshesAtEveryResolution) {
  std::map<std::tuple<std::string, int>, std::map<std::string, double>> mean;
  for (const Row& r : measured())
    if (r.tessellation == Tessellation::irregular)
      mean[{r.surface_name, r.resolution}][r.method] = r.vertex_errors.mean;
  ASSERT_EQ(mean.size(), 9u);
  for (const auto& [key, by_method] : mean) {
    double best_classic = 1e300;
    for (const std::string method : {"uniform", "area", "angle", "max"})
      best_classic = std::min(best_classic, by_method.at(method));
    EXPECT_LT(by_method.at("quadric"), best_classic) << std::get<0>(key) << " N=" << std::get<1>(key);
  }
}

TEST(Accuracy, TheJetIsThirdOrderOnIrregularMeshes) {
  // Measured: 2.97 to 3.12.
  for (const std::string surface : {"ellipsoid", "torus", "heightfield"}) {
    const auto p = order_of(surface, Tessellation::irregular, "jet");
    ASSERT_TRUE(p.has_value());
    EXPECT_GE(*p, 2.7) << surface;
  }
}

TEST(Accuracy, TheJetHalvesTheQuadricsErrorAtTheFinestAndMatchesTheBestClassicAtTheCoarsest) {
  // Measured at N = 128: 0.05x (height field) to 0.27x (torus) the quadric's mean error; at N = 32 0.15x to
  // 1.02x the best classic weighting's (the torus's coarse inner side, where the fit is often refused).
  std::map<std::tuple<std::string, int>, std::map<std::string, double>> mean;
  for (const Row& r : measured())
    if (r.tessellation == Tessellation::irregular)
      mean[{r.surface_name, r.resolution}][r.method] = r.vertex_errors.mean;
  for (const auto& [key, by_method] : mean) {
    const auto& [surface, n] = key;
    if (n == 128) {
      EXPECT_LT(by_method.at("jet"), 0.5 * by_method.at("quadric")) << surface;
    }
    double best_classic = 1e300;
    for (const std::string method : {"uniform", "area", "angle", "max"})
      best_classic = std::min(best_classic, by_method.at(method));
    if (n == 32) {
      EXPECT_LT(by_method.at("jet"), 1.05 * best_classic) << surface;
    }
    // CGAL's jet fitting of the same degree over the same rings (unweighted) is less accurate wherever the
    // fit is not refused (measured 0.55-0.65x of its error at N = 64 and 128).
    if (n >= 64) {
      EXPECT_LT(by_method.at("jet"), by_method.at("cgal-jet3")) << surface << " N=" << n;
    }
  }
}

TEST(Accuracy, PeersComputeWhatTheirDocumentationSays) {
  // OpenMesh's update_normals sums unit face normals (our uniform); calc_vertex_normal_correct sums edge
  // cross products (our area). Same meshes, same errors, to rounding. CGAL's is its own method (the most
  // visible normal): it only has to give every vertex a normal.
  std::map<std::tuple<std::string, int, int>, std::map<std::string, double>> mean;
  for (const Row& r : measured())
    mean[{r.surface_name, static_cast<int>(r.tessellation), r.resolution}][r.method] = r.vertex_errors.mean;
  for (const auto& [key, m] : mean) {
    EXPECT_NEAR(m.at("openmesh"), m.at("uniform"), 1e-9 + 1e-9 * m.at("uniform"));
    EXPECT_NEAR(m.at("openmesh-area"), m.at("area"), 1e-9 + 1e-9 * m.at("area"));
  }
  for (const Row& r : measured())
    if (r.method == "cgal") {
      EXPECT_EQ(r.vertex_errors.missing, 0u);
    }
  for (const Row& r : measured()) ASSERT_TRUE(r.nanoseconds_per_vertex.has_value()) << r.method;
}

TEST(Accuracy, CreaseVerticesAreLeftOutAndMeasuredPerCorner) {
  accuracy::Grid grid;
  grid.surfaces = {"cylinder", "heightfield"};
  grid.tessellations = {Tessellation::uv};
  grid.resolutions = {24};
  grid.methods = {"angle", "exact"};
  grid.repetitions = 1;
  const std::vector<Row> rows = accuracy::run(grid);
  ASSERT_EQ(rows.size(), 4u);
  // Cylinder, angle: both rims (2 x 24 vertices) left out; with a 30 degree crease their corners are exact.
  EXPECT_EQ(rows[0].undefined, 48u);
  ASSERT_TRUE(rows[0].crease_corner_errors.has_value());
  EXPECT_LT(rows[0].crease_corner_errors->max, 1e-9);
  EXPECT_GT(rows[0].crease_corner_errors->count, 0u);
  // Height field: no crease, but its border is a boundary (4 x 12 vertices on a 12 x 12 grid).
  EXPECT_EQ(rows[2].undefined, 0u);
  EXPECT_EQ(rows[2].boundary, 48u);
  EXPECT_FALSE(rows[2].crease_corner_errors.has_value());
  EXPECT_EQ(rows[3].method, "exact");
  EXPECT_EQ(rows[3].vertex_errors.max, 0);
}

// The per-vertex error estimate on irregular meshes fine enough for a model of the three-ring: it ranks the
// vertices as their true errors do, bounds the truth almost everywhere, and is not far above it. Measured:
// rank correlation 0.88-1.00, 96-100% bounded, median estimate / truth 2.0-2.6.
TEST(Accuracy, TheErrorEstimateRanksAndBoundsTheTrueErrors) {
  std::size_t checked = 0;
  for (const Row& r : measured()) {
    if (r.tessellation != Tessellation::irregular || r.resolution < 64 || r.surface_name == "heightfield") continue;
    if (!parse_weighting(r.method)) {
      EXPECT_FALSE(r.estimate.has_value()) << r.method;
      continue;
    }
    ASSERT_TRUE(r.estimate.has_value()) << r.method;
    const std::string what = r.surface_name + " " + std::to_string(r.resolution) + " " + r.method;
    EXPECT_EQ(r.estimate->count, r.vertex_errors.count) << what;
    EXPECT_GE(r.estimate->rank_correlation, 0.8) << what;
    EXPECT_GE(r.estimate->bounded, 0.9) << what;
    EXPECT_GE(r.estimate->median_ratio, 1.0) << what;
    EXPECT_LE(r.estimate->median_ratio, 3.0) << what;
    ++checked;
  }
  EXPECT_EQ(checked, 2u * 2u * registered_methods().size());  // two surfaces, two resolutions, every method
}

TEST(Accuracy, FormatsAndUnknownMethods) {
  accuracy::Grid grid;
  grid.surfaces = {"sphere"};
  grid.tessellations = {Tessellation::ico};
  grid.resolutions = {12, 24};
  grid.methods = {"max", "exact"};
  grid.repetitions = 1;
  const std::vector<Row> rows = accuracy::run(grid);
  const auto orders = accuracy::convergence_orders(rows);
  const std::string csv = accuracy::format_rows(rows, orders, accuracy::Format::csv);
  EXPECT_EQ(
      csv.substr(0, csv.find('\n')),
      "surface,tessellation,resolution,vertices,mean_edge,method,count,missing,mean_deg,rms_deg,p95_deg,max_deg,"
      "ns_per_vertex,evaluations,undefined,boundary,crease_mean_deg,crease_max_deg,order,estimate_rank_correlation,"
      "estimate_bounded,estimate_median_ratio,estimate_ns_per_vertex");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  EXPECT_NE(accuracy::format_rows(rows, orders, accuracy::Format::json).find("\"method\": \"max\""), std::string::npos);
  // Max is exact on the sphere: the order table says so instead of fitting a slope to rounding.
  EXPECT_NE(accuracy::format_rows(rows, orders, accuracy::Format::table).find("exact"), std::string::npos);
  grid.methods = {"best"};
  EXPECT_THROW(accuracy::run(grid), std::invalid_argument);
  EXPECT_EQ(accuracy::check_method("best").substr(0, 40), "unknown method 'best' (known: uniform, a");
}

}  // namespace
}  // namespace normals
