// Normals on meshes from 41k to 2.6M vertices: face normals, vertex normals for every weighting (double and
// float positions, 1 and 2 threads), corner normals with a crease, beside OpenMesh update_normals, CGAL
// compute_vertex_normals and a STREAM-style copy giving this machine's memory-bandwidth bound, in one run.
//
// Meshes (the first argument of every benchmark): 0 icosphere 41k vertices, 1 icosphere 655k, 2 icosphere
// 2.6M, 3 the 655k icosphere with faces shuffled and vertices renumbered at random (no locality left),
// 4 refined_elephant.off (44k vertices, the largest real mesh of the CGAL data).
//
// Library timings use caller-provided output buffers and a NormalsWorkspace reused across iterations, with
// the adjacency built once: the deforming-mesh case (same connectivity, new positions), which is what a
// renderer or simulation calls every frame. "adjacency rebuilt" includes building it every iteration.
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>
#include <thread>

#include <benchmark/benchmark.h>

#include "neighbour_rings.h"
#include "normals/corner_normals.h"
#include "normals/face_normals.h"
#include "normals/io/mesh_file.h"
#include "normals/methods.h"
#include "normals/normal_errors.h"
#include "normals/vertex_normals.h"
#include "peers.h"
#include "quadric_fit.h"
#include "test_support.h"

namespace normals::bench {
namespace {

constexpr int mesh_kinds = 5;

PolygonMesh make_bench_mesh(int id) {
  switch (id) {
    case 0: return testing::make_icosphere(6);
    case 1: return testing::make_icosphere(8);
    case 2: return testing::make_icosphere(9);
    case 3: return testing::shuffle(testing::make_icosphere(8), 2026).mesh;
    default: return io::read_mesh_file(NORMALS_CGAL_MESH_DIR "/refined_elephant.off").mesh();
  }
}

// Made once per run (the 2.6M icosphere takes seconds), outside every timed region.
const PolygonMesh& bench_mesh(int id) {
  static std::map<int, PolygonMesh> cache;
  auto it = cache.find(id);
  if (it == cache.end()) it = cache.emplace(id, make_bench_mesh(id)).first;
  return it->second;
}

const char* mesh_name(int id) {
  constexpr const char* names[mesh_kinds] = {"ico41k", "ico655k", "ico2.6M", "shuffled655k", "elephant44k"};
  return names[id];
}

// Bytes a vertex-normal pass must move at least: read positions and indices, write normals once.
template <class T>
double minimum_bytes(const PolygonMesh& mesh) {
  return static_cast<double>(mesh.vertex_count() * sizeof(Vec3<T>) * 2 + mesh.corner_count() * sizeof(Index) +
                             mesh.face_offsets.size() * sizeof(Index));
}

void set_counters(benchmark::State& state, const PolygonMesh& mesh, double bytes) {
  state.counters["ns_per_vertex"] =
      benchmark::Counter(static_cast<double>(mesh.vertex_count()) * 1e-9,
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["GB/s"] = benchmark::Counter(bytes * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["vertices"] = static_cast<double>(mesh.vertex_count());
}

template <class T>
std::vector<Vec3<T>> positions_as(const PolygonMesh& mesh) {
  std::vector<Vec3<T>> positions(mesh.vertex_count());
  for (std::size_t v = 0; v < positions.size(); ++v)
    positions[v] = {static_cast<T>(mesh.positions[v].x), static_cast<T>(mesh.positions[v].y),
                    static_cast<T>(mesh.positions[v].z)};
  return positions;
}

// Args: mesh, weighting, threads.
template <class T>
void vertex_normals(benchmark::State& state) {
  const PolygonMesh& mesh = bench_mesh(static_cast<int>(state.range(0)));
  const auto weighting = static_cast<Weighting>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  const std::vector<Vec3<T>> positions = positions_as<T>(mesh);
  const MeshView<T> mesh_view{positions, mesh.face_offsets, mesh.face_indices};
  const VertexCorners adjacency = build_vertex_corners(mesh_view);
  std::vector<Vec3<T>> normals(mesh.vertex_count());
  NormalsWorkspace workspace;
  // Steady state, as for a caller recomputing every frame: the workspace's pages touched before timing.
  per_vertex_normals(mesh_view, adjacency, {weighting, threads}, std::span(normals), {}, &workspace);
  for (auto _ : state) {
    per_vertex_normals(mesh_view, adjacency, {weighting, threads}, std::span(normals), {}, &workspace);
    benchmark::DoNotOptimize(normals.data());
  }
  state.SetLabel(std::string(mesh_name(static_cast<int>(state.range(0)))) + " " + std::string(to_string(weighting)) +
                 (sizeof(T) == 4 ? " float" : " double") + " t" + std::to_string(threads));
  set_counters(state, mesh, minimum_bytes<T>(mesh));
}

// Args: mesh, threads.
void face_normals(benchmark::State& state) {
  const PolygonMesh& mesh = bench_mesh(static_cast<int>(state.range(0)));
  const int threads = static_cast<int>(state.range(1));
  std::vector<Vec3d> normals(mesh.face_count());
  std::vector<double> areas(mesh.face_count());
  for (auto _ : state) {
    per_face_normals(view(mesh), std::span(normals), std::span(areas), {threads});
    benchmark::DoNotOptimize(normals.data());
  }
  state.SetLabel(std::string(mesh_name(static_cast<int>(state.range(0)))) + " faces double t" +
                 std::to_string(threads));
  set_counters(state, mesh,
               static_cast<double>(mesh.vertex_count() * sizeof(Vec3d) + mesh.corner_count() * sizeof(Index) +
                                   mesh.face_count() * (sizeof(Vec3d) + sizeof(double))));
}

// Corner normals with a crease, angle weighting, in the steady state (workspace warmed as above). The icosphere's
// neighbouring faces meet at a few degrees (level 8: ~0.5), so 0.1 degrees splits every vertex and 30 none; the
// elephant has both kinds. Args: mesh, crease in tenths of a degree, threads.
void corner_normals(benchmark::State& state) {
  const PolygonMesh& mesh = bench_mesh(static_cast<int>(state.range(0)));
  const double crease = static_cast<double>(state.range(1)) / 10;
  const int threads = static_cast<int>(state.range(2));
  const VertexCorners adjacency = build_vertex_corners(view(mesh));
  std::vector<Vec3d> normals(mesh.corner_count());
  NormalsWorkspace workspace;
  per_corner_normals(view(mesh), adjacency, {Weighting::angle, crease, threads}, {}, std::span(normals), &workspace);
  for (auto _ : state) {
    per_corner_normals(view(mesh), adjacency, {Weighting::angle, crease, threads}, {}, std::span(normals), &workspace);
    benchmark::DoNotOptimize(normals.data());
  }
  state.SetLabel(std::string(mesh_name(static_cast<int>(state.range(0)))) + " corners angle crease " +
                 std::to_string(crease) + " t" + std::to_string(threads));
  set_counters(state, mesh, minimum_bytes<double>(mesh));
}

// Args: mesh, weighting, threads (for the adjacency and the normals).
void vertex_normals_with_adjacency(benchmark::State& state) {
  const PolygonMesh& mesh = bench_mesh(static_cast<int>(state.range(0)));
  const auto weighting = static_cast<Weighting>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  std::vector<Vec3d> normals(mesh.vertex_count());
  NormalsWorkspace workspace;
  for (auto _ : state) {
    const VertexCorners adjacency = build_vertex_corners(view(mesh), threads);
    per_vertex_normals(view(mesh), adjacency, {weighting, threads}, std::span(normals), {}, &workspace);
    benchmark::DoNotOptimize(normals.data());
  }
  state.SetLabel(std::string(mesh_name(static_cast<int>(state.range(0)))) + " " + std::string(to_string(weighting)) +
                 " double t" + std::to_string(threads) + ", adjacency rebuilt");
  set_counters(state, mesh, minimum_bytes<double>(mesh));
}

std::unique_ptr<peers::Peer> make_cgal_peer(const PolygonMesh& mesh) {
  return peers::make_peer(peers::PeerMethod::cgal, mesh);
}
// CGAL's jet fitting of degree 3 over the same rings as our jet (the accuracy harness compares their errors).
std::unique_ptr<peers::Peer> make_cgal_jet3_peer(const PolygonMesh& mesh) {
  return peers::make_peer(peers::PeerMethod::cgal_jet3, mesh);
}

// Args: mesh.
void peer(benchmark::State& state, std::unique_ptr<peers::Peer> (*make)(const PolygonMesh&), const char* name) {
  const PolygonMesh& mesh = bench_mesh(static_cast<int>(state.range(0)));
  std::unique_ptr<peers::Peer> p;
  try {
    p = make(mesh);
  } catch (const std::invalid_argument& e) {  // not built
    state.SkipWithError(e.what());
    return;
  }
  for (auto _ : state) p->compute_vertex_normals();
  state.SetLabel(std::string(mesh_name(static_cast<int>(state.range(0)))) + " " + name);
  set_counters(state, mesh, minimum_bytes<double>(mesh));
}

// The references for the policy's cost: area-weighted vertex normals as a plain indexed loop, no policy at all
// (no degenerate-face test, no vanishing-sum test, no fallback, no NaN guard; triangles only), as one writes
// it in a few lines; then with the parts of the policy that no implementation of it can leave out, each on the
// one before, so that together they are the floor under `area`:
//   lane   each sum carries the 1-norms of its terms beside it (32 bytes a vertex, not 24) and is kept only
//          when plainly nonzero against them (the vanishing test);
//   check  the mesh's structure checked on entry (check_structure: no index may read outside the positions).
enum class PlainParts { none, lane, lane_and_check };

template <PlainParts parts>
using PlainSum = std::array<double, parts == PlainParts::none ? 3 : 4>;

// The plain loop's scatter over the triangles [begin, end).
template <PlainParts parts>
void plain_area_sums(const PolygonMesh& mesh, std::size_t begin, std::size_t end, PlainSum<parts>* sums) {
  const Index* f = mesh.face_indices.data();
  for (std::size_t c = 3 * begin; c < 3 * end; c += 3) {
    const Vec3d& a = mesh.positions[f[c]];
    const Vec3d n = cross(mesh.positions[f[c + 1]] - a, mesh.positions[f[c + 2]] - a);
    for (std::size_t k = 0; k < 3; ++k) {
      PlainSum<parts>& sum = sums[f[c + k]];
      sum[0] += n.x;
      sum[1] += n.y;
      sum[2] += n.z;
      if constexpr (parts != PlainParts::none) sum[3] += std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z);
    }
  }
}

// The plain loop's normalization of vertices [begin, end) from the sum of one or two sum arrays.
template <PlainParts parts>
void plain_area_normals(std::span<const PlainSum<parts>* const> sums, std::size_t begin, std::size_t end,
                        Vec3d* normals) {
  for (std::size_t v = begin; v < end; ++v) {
    PlainSum<parts> s = sums[0][v];
    if (sums.size() > 1)
      for (std::size_t k = 0; k < s.size(); ++k) s[k] += sums[1][v][k];
    const double squared = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
    double length = std::sqrt(squared);
    if constexpr (parts != PlainParts::none) length = squared > 0x1p-80 * s[3] * s[3] ? length : 1.0;
    normals[v] = (1 / length) * Vec3d{s[0], s[1], s[2]};
  }
}

template <PlainParts parts>
void plain_area_loop(benchmark::State& state) {
  const PolygonMesh& mesh = bench_mesh(static_cast<int>(state.range(0)));
  std::vector<PlainSum<parts>> sums(mesh.vertex_count());
  std::vector<Vec3d> normals(mesh.vertex_count());
  const PlainSum<parts>* arrays[] = {sums.data()};
  for (auto _ : state) {
    if constexpr (parts == PlainParts::lane_and_check) check_structure(view(mesh), "plain_area_loop");
    std::fill(sums.begin(), sums.end(), PlainSum<parts>{});
    plain_area_sums<parts>(mesh, 0, mesh.face_count(), sums.data());
    plain_area_normals<parts>(arrays, 0, mesh.vertex_count(), normals.data());
    benchmark::DoNotOptimize(normals.data());
  }
  constexpr const char* labels[] = {
      " plain indexed area loop (reference)", " plain indexed area loop with the 1-norm lane (reference)",
      " plain indexed area loop with the 1-norm lane and the structure check (reference)"};
  state.SetLabel(std::string(mesh_name(static_cast<int>(state.range(0)))) + labels[static_cast<int>(parts)]);
  set_counters(state, mesh, minimum_bytes<double>(mesh));
}

// What a second thread gives the plain loop (no policy), as one writes it with std::thread: each thread sums
// half of the faces into its own array (cleared by itself), then normalizes half of the vertices from both
// arrays. No bits are kept identical across thread counts, unlike ours. Args: mesh.
void plain_area_loop_two_threads(benchmark::State& state) {
  constexpr PlainParts parts = PlainParts::none;
  const PolygonMesh& mesh = bench_mesh(static_cast<int>(state.range(0)));
  std::vector<PlainSum<parts>> sums[2] = {std::vector<PlainSum<parts>>(mesh.vertex_count()),
                                          std::vector<PlainSum<parts>>(mesh.vertex_count())};
  std::vector<Vec3d> normals(mesh.vertex_count());
  const PlainSum<parts>* arrays[] = {sums[0].data(), sums[1].data()};
  const std::size_t faces = mesh.face_count(), vertices = mesh.vertex_count();
  for (auto _ : state) {
    const auto sum_half = [&](int half) {
      std::fill(sums[half].begin(), sums[half].end(), PlainSum<parts>{});
      plain_area_sums<parts>(mesh, half * faces / 2, (half + 1) * faces / 2, sums[half].data());
    };
    std::thread other(sum_half, 1);
    sum_half(0);
    other.join();
    std::thread second([&] { plain_area_normals<parts>(arrays, vertices / 2, vertices, normals.data()); });
    plain_area_normals<parts>(arrays, 0, vertices / 2, normals.data());
    second.join();
    benchmark::DoNotOptimize(normals.data());
  }
  state.SetLabel(std::string(mesh_name(static_cast<int>(state.range(0)))) +
                 " plain indexed area loop on two threads (reference)");
  set_counters(state, mesh, minimum_bytes<double>(mesh));
}

// Each vertex's neighbourhood as `gather` leaves it in the rings (its points, in one array) and its Max normal,
// made beforehand for the references below.
struct Neighbourhoods {
  std::vector<std::size_t> offsets{0};
  std::vector<Vec3d> points;
  std::vector<Vec3d> starts;
};

template <class Gather>
Neighbourhoods neighbourhoods(const PolygonMesh& mesh, const VertexCorners& adjacency,
                              const detail::OneRings& one_rings, Gather gather) {
  Neighbourhoods n;
  n.starts.resize(mesh.vertex_count());
  per_vertex_normals(view(mesh), adjacency, {Weighting::max, 1}, std::span(n.starts));
  const MeshView<double> mesh_view = view(mesh);
  detail::NeighbourRings<double> rings(mesh_view, adjacency, &one_rings);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    gather(rings, static_cast<Index>(v));
    const std::span<Vec3d> points = rings.points(rings.size());
    n.points.insert(n.points.end(), points.begin(), points.end());
    n.offsets.push_back(n.points.size());
  }
  return n;
}

// The parts of the jet and of its error estimate, one thread (references, not the methods), over neighbourhoods
// and Max starts made beforehand: `part` 0 times the jet's fit alone over its neighbourhoods (the two-ring, wider
// below 12 points; frame, canonical order, moments, and the cubics solved jet_batch at a time as the jet does:
// prepare_jet_system, solve_jet_systems), 1 the jet's gather alone (the rings and their positions), 2 the
// estimate's quartic model fit alone over the three-rings (fit_quartic_model), which an estimate of any method
// pays before it runs the method on the model. What the jet spends beyond parts 0 and 1 is its start and its
// bookkeeping. Args: mesh, part.
void fit_parts(benchmark::State& state) {
  const PolygonMesh& mesh = bench_mesh(static_cast<int>(state.range(0)));
  const int part = static_cast<int>(state.range(1));
  const MeshView<double> mesh_view = view(mesh);
  const VertexCorners adjacency = build_vertex_corners(mesh_view);
  const detail::OneRings one_rings = detail::one_rings(mesh_view, adjacency, 1);
  const Neighbourhoods n =
      part == 2 ? neighbourhoods(mesh, adjacency, one_rings, [](auto& rings, Index v) { rings.start_model_rings(v); })
                : neighbourhoods(mesh, adjacency, one_rings, [](auto& rings, Index v) { rings.start_jet_rings(v); });
  std::vector<Vec3d> scratch, normals(mesh.vertex_count());
  detail::NeighbourRings<double> rings(mesh_view, adjacency, &one_rings);
  std::array<detail::JetSystem, detail::jet_batch> systems;
  std::array<detail::JetSystem*, detail::jet_batch> queued;
  std::array<std::size_t, detail::jet_batch> queued_vertex;
  std::size_t count = 0;
  const auto solve_queued = [&] {  // as the jet does it: the cubics of up to jet_batch vertices at once
    detail::solve_jet_systems(std::span(queued).first(count));
    for (std::size_t k = 0; k < count; ++k)
      normals[queued_vertex[k]] = queued[k]->solved ? detail::jet_system_normal(*queued[k]).value_or(queued[k]->n0)
                                                    : queued[k]->n0;  // the quadric fallback: rare, left out
    count = 0;
  };
  for (auto _ : state) {
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      if (part == 1) {
        rings.start_jet_rings(static_cast<Index>(v));
        const std::span<const Vec3d> points = rings.points(rings.size());
        normals[v] = points.empty() ? Vec3d{} : points[0];  // an isolated vertex has none
        continue;
      }
      scratch.assign(n.points.begin() + n.offsets[v], n.points.begin() + n.offsets[v + 1]);
      if (part == 0) {
        std::optional<Vec3d> immediate;
        if (!detail::prepare_jet_system(mesh.positions[v], n.starts[v], scratch, systems[count], immediate)) {
          normals[v] = immediate.value_or(n.starts[v]);
          continue;
        }
        queued[count] = &systems[count];
        queued_vertex[count] = v;
        if (++count == detail::jet_batch) solve_queued();
      } else {
        const std::optional<detail::QuarticModel> model =
            detail::fit_quartic_model(mesh.positions[v], n.starts[v], scratch);
        normals[v] = model ? model->normal() : n.starts[v];
      }
    }
    solve_queued();
    benchmark::DoNotOptimize(normals.data());
  }
  constexpr const char* labels[] = {" the jet's fit alone, neighbourhoods made beforehand (reference)",
                                    " the jet's two-ring gather alone (reference)",
                                    " the error estimate's model fit alone, three-rings made beforehand (reference)"};
  state.SetLabel(std::string(mesh_name(static_cast<int>(state.range(0)))) + labels[part]);
  set_counters(state, mesh, 0);
}

// The references for the fits' cost: a weighted least-squares height fit written from the textbook formula,
// with nothing of the method's policy: a frame from n0 alone, each point's row of monomials (x^a y^b, 1 <= a + b
// <= degree), the normal equations accumulated as outer products (weight 1 / |q - p|^2, as the fits), a
// Cholesky solve, and no scaling, canonical order, conditioning or sharp-feature test (a failed pivot keeps
// n0, so that no NaN reaches the sums). A yardstick, not a floor: the fit as one first writes it, against which
// the jet's fit (the estimate's model fit), which gives the same normals where neither falls back, is measured.
template <int degree>
Vec3d plain_height_fit_normal(Vec3d p, Vec3d n0, std::span<const Vec3d> points) {
  constexpr int n = (degree + 1) * (degree + 2) / 2 - 1;  // the slopes x and y first
  if (points.size() < static_cast<std::size_t>(n)) return n0;
  const Vec3d t1 = normalized_or_zero(std::fabs(n0.x) > 0.5 ? cross(n0, {0, 1, 0}) : cross(n0, {1, 0, 0}));
  const Vec3d t2 = cross(n0, t1);
  double m[n][n] = {}, r[n] = {};
  for (const Vec3d& q : points) {
    const Vec3d d = q - p;
    const double x = dot(d, t1), y = dot(d, t2), z = dot(d, n0), w = 1 / dot(d, d);
    double xp[degree + 1] = {1}, yp[degree + 1] = {1}, f[n];
    for (int k = 1; k <= degree; ++k) xp[k] = xp[k - 1] * x, yp[k] = yp[k - 1] * y;
    int k = 0;
    for (int total = 1; total <= degree; ++total)
      for (int b = 0; b <= total; ++b) f[k++] = xp[total - b] * yp[b];
    for (int i = 0; i < n; ++i) {
      r[i] += w * z * f[i];
      for (int j = 0; j <= i; ++j) m[i][j] += w * f[i] * f[j];
    }
  }
  for (int j = 0; j < n; ++j) {  // Cholesky, m = L L^T in the lower triangle
    for (int k = 0; k < j; ++k) m[j][j] -= m[j][k] * m[j][k];
    if (!(m[j][j] > 0)) return n0;
    m[j][j] = std::sqrt(m[j][j]);
    for (int i = j + 1; i < n; ++i) {
      for (int k = 0; k < j; ++k) m[i][j] -= m[i][k] * m[j][k];
      m[i][j] /= m[j][j];
    }
  }
  for (int i = 0; i < n; ++i) {  // L y = r, then L^T s = y
    for (int k = 0; k < i; ++k) r[i] -= m[i][k] * r[k];
    r[i] /= m[i][i];
  }
  for (int i = n - 1; i >= 0; --i) {
    for (int k = i + 1; k < n; ++k) r[i] -= m[k][i] * r[k];
    r[i] /= m[i][i];
  }
  return normalized_or_zero(n0 - r[0] * t1 - r[1] * t2);
}

// The plain fit over the jet's neighbourhoods (degree 3) or the estimate's three-rings (degree 4), made
// beforehand with the Max starts, as fit_parts. Args: mesh, degree.
void plain_height_fit(benchmark::State& state) {
  const PolygonMesh& mesh = bench_mesh(static_cast<int>(state.range(0)));
  const int degree = static_cast<int>(state.range(1));
  const VertexCorners adjacency = build_vertex_corners(view(mesh));
  const detail::OneRings one_rings = detail::one_rings(view(mesh), adjacency, 1);
  const Neighbourhoods n =
      degree == 4 ? neighbourhoods(mesh, adjacency, one_rings, [](auto& rings, Index v) { rings.start_model_rings(v); })
                  : neighbourhoods(mesh, adjacency, one_rings, [](auto& rings, Index v) { rings.start_jet_rings(v); });
  std::vector<Vec3d> normals(mesh.vertex_count());
  for (auto _ : state) {
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      const std::span<const Vec3d> points(n.points.data() + n.offsets[v], n.offsets[v + 1] - n.offsets[v]);
      normals[v] = degree == 4 ? plain_height_fit_normal<4>(mesh.positions[v], n.starts[v], points)
                               : plain_height_fit_normal<3>(mesh.positions[v], n.starts[v], points);
    }
    benchmark::DoNotOptimize(normals.data());
  }
  state.SetLabel(std::string(mesh_name(static_cast<int>(state.range(0)))) +
                 (degree == 4 ? " plain textbook quartic fit, three-rings made beforehand (reference)"
                              : " plain textbook cubic fit, two-rings made beforehand (reference)"));
  set_counters(state, mesh, 0);
}

// The bandwidth bound: copy as many bytes as the minimum vertex-normal pass moves (read half, write half).
// Args: mesh, threads.
void stream_copy(benchmark::State& state) {
  const PolygonMesh& mesh = bench_mesh(static_cast<int>(state.range(0)));
  const int threads = static_cast<int>(state.range(1));
  const std::size_t bytes = static_cast<std::size_t>(minimum_bytes<double>(mesh) / 2);
  std::vector<char> from(bytes, 1), to(bytes, 0);
  for (auto _ : state) {
    if (threads == 1) {
      std::memcpy(to.data(), from.data(), bytes);
    } else {
      std::thread other([&] { std::memcpy(to.data() + bytes / 2, from.data() + bytes / 2, bytes - bytes / 2); });
      std::memcpy(to.data(), from.data(), bytes / 2);
      other.join();
    }
    benchmark::DoNotOptimize(to.data());
  }
  state.SetLabel(std::string(mesh_name(static_cast<int>(state.range(0)))) + " memcpy of the minimum traffic t" +
                 std::to_string(threads));
  set_counters(state, mesh, 2.0 * static_cast<double>(bytes));
}

void every_mesh(benchmark::internal::Benchmark* b) {
  for (int m = 0; m < mesh_kinds; ++m) b->Arg(m);
}
void every_mesh_and_thread_count(benchmark::internal::Benchmark* b) {
  for (int m = 0; m < mesh_kinds; ++m)
    for (const int threads : {1, 2}) b->Args({m, threads});
}
// The fits cost ~1-3 us per vertex: the big icospheres at one thread count only; auto (~40 us) the small meshes.
void every_mesh_weighting_and_thread_count(benchmark::internal::Benchmark* b) {
  for (int m = 0; m < mesh_kinds; ++m)
    for (const Weighting w : all_weightings())
      for (const int threads : {1, 2})
        if ((!is_fit(w) || m != 2 || threads == 2) && (w != Weighting::automatic || m == 0 || m == 4))
          b->Args({m, static_cast<int>(w), threads});
}

// Args: mesh, weighting, threads.
void normal_errors(benchmark::State& state) {
  const PolygonMesh& mesh = bench_mesh(static_cast<int>(state.range(0)));
  const auto weighting = static_cast<Weighting>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  const VertexCorners adjacency = build_vertex_corners(view(mesh));
  std::vector<float> degrees(mesh.vertex_count());
  for (auto _ : state) {
    per_vertex_normal_errors(view(mesh), adjacency, {.method = weighting, .threads = threads}, std::span(degrees));
    benchmark::DoNotOptimize(degrees.data());
  }
  state.SetLabel(std::string(mesh_name(static_cast<int>(state.range(0)))) + " error estimate of " +
                 std::string(to_string(weighting)) + " t" + std::to_string(threads));
  set_counters(state, mesh, 0);
}

BENCHMARK(stream_copy)->Apply(every_mesh_and_thread_count)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(plain_area_loop, PlainParts::none)->Apply(every_mesh)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(plain_area_loop, PlainParts::lane)->Apply(every_mesh)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(plain_area_loop, PlainParts::lane_and_check)
    ->Apply(every_mesh)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(plain_area_loop_two_threads)->Apply(every_mesh)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(face_normals)->Apply(every_mesh_and_thread_count)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(vertex_normals, double)
    ->Apply(every_mesh_weighting_and_thread_count)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_TEMPLATE(vertex_normals, float)
    ->Apply(every_mesh_weighting_and_thread_count)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(normal_errors)
    ->ArgsProduct({{0, 4}, {static_cast<int>(Weighting::angle), static_cast<int>(Weighting::jet)}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(fit_parts)->ArgsProduct({{0, 4}, {0, 1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(plain_height_fit)->ArgsProduct({{0, 4}, {3, 4}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(corner_normals)
    ->ArgsProduct({{0, 1, 2, 3, 4}, {1, 300}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(vertex_normals_with_adjacency)
    ->ArgsProduct({{1, 2}, {static_cast<int>(Weighting::area)}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(peer, openmesh_update_normals, peers::make_openmesh_float_peer, "OpenMesh update_normals")
    ->Apply(every_mesh)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(peer, cgal_compute_vertex_normals, make_cgal_peer, "CGAL compute_vertex_normals")
    ->Apply(every_mesh)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// ~30 us a vertex: the two small meshes only.
BENCHMARK_CAPTURE(peer, cgal_jet3, make_cgal_jet3_peer, "CGAL Monge_via_jet_fitting degree 3")
    ->Arg(0)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace normals::bench

BENCHMARK_MAIN();
