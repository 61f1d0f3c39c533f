// Vertex normals: our weightings (double and float positions, 1 and 2 threads) beside OpenMesh, CGAL and a
// STREAM-style copy giving the memory-bandwidth bound, all on the same icosphere in one run.
//
// Library timings use caller-provided output buffers and a NormalsWorkspace reused across iterations, and an
// adjacency built once (the deforming-mesh case); "with adjacency" rebuilds it every iteration.
#include <cstring>
#include <map>
#include <memory>

#include <benchmark/benchmark.h>

#include "normals/corner_normals.h"
#include "normals/vertex_normals.h"
#include "peers.h"
#include "test_support.h"

namespace normals::bench {
namespace {

std::unique_ptr<peers::Peer> make_cgal_double_peer(const PolygonMesh& mesh) {
  return peers::make_peer(peers::PeerMethod::cgal, mesh);
}

// Icosphere levels: 6 -> 40,962 vertices; 8 -> 655,362; 9 -> 2,621,442.
const PolygonMesh& icosphere(int level) {
  static std::map<int, PolygonMesh> cache;
  auto it = cache.find(level);
  if (it == cache.end()) it = cache.emplace(level, testing::make_icosphere(level)).first;
  return it->second;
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
}

template <class T>
void our_vertex_normals(benchmark::State& state) {
  const PolygonMesh& mesh = icosphere(static_cast<int>(state.range(0)));
  const auto weighting = static_cast<Weighting>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  std::vector<Vec3<T>> positions(mesh.vertex_count());
  for (std::size_t v = 0; v < positions.size(); ++v)
    positions[v] = {static_cast<T>(mesh.positions[v].x), static_cast<T>(mesh.positions[v].y),
                    static_cast<T>(mesh.positions[v].z)};
  const MeshView<T> mesh_view{positions, mesh.face_offsets, mesh.face_indices};
  const VertexCorners adjacency = build_vertex_corners(mesh_view);
  std::vector<Vec3<T>> normals(mesh.vertex_count());
  NormalsWorkspace workspace;
  for (auto _ : state) {
    per_vertex_normals(mesh_view, adjacency, {weighting, threads}, std::span(normals), {}, &workspace);
    benchmark::DoNotOptimize(normals.data());
  }
  state.SetLabel(std::string(to_string(weighting)) + (sizeof(T) == 4 ? " float" : " double") + " t" +
                 std::to_string(threads));
  set_counters(state, mesh, minimum_bytes<T>(mesh));
}

// Corner normals with a crease, on the same mesh and buffers as vertex normals; the icosphere's neighbouring
// faces meet at a few degrees, so a 2-degree crease splits most vertices and 30 degrees none.
void our_corner_normals(benchmark::State& state) {
  const PolygonMesh& mesh = icosphere(static_cast<int>(state.range(0)));
  const auto crease = static_cast<double>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  const VertexCorners adjacency = build_vertex_corners(view(mesh));
  std::vector<Vec3d> normals(mesh.corner_count());
  NormalsWorkspace workspace;
  for (auto _ : state) {
    per_corner_normals(view(mesh), adjacency, {Weighting::angle, crease, threads}, {}, std::span(normals), &workspace);
    benchmark::DoNotOptimize(normals.data());
  }
  state.SetLabel("angle double t" + std::to_string(threads) + " crease " + std::to_string(state.range(1)));
  set_counters(state, mesh, minimum_bytes<double>(mesh));
}

void our_vertex_normals_with_adjacency(benchmark::State& state) {
  const PolygonMesh& mesh = icosphere(static_cast<int>(state.range(0)));
  const auto weighting = static_cast<Weighting>(state.range(1));
  std::vector<Vec3d> normals(mesh.vertex_count());
  NormalsWorkspace workspace;
  for (auto _ : state) {
    const VertexCorners adjacency = build_vertex_corners(view(mesh));
    per_vertex_normals(view(mesh), adjacency, {weighting, 1}, std::span(normals), {}, &workspace);
    benchmark::DoNotOptimize(normals.data());
  }
  state.SetLabel(std::string(to_string(weighting)) + " double t1, adjacency rebuilt");
  set_counters(state, mesh, minimum_bytes<double>(mesh));
}

void peer(benchmark::State& state, std::unique_ptr<peers::Peer> (*make)(const PolygonMesh&), const char* name) {
  const PolygonMesh& mesh = icosphere(static_cast<int>(state.range(0)));
  const std::unique_ptr<peers::Peer> p = make(mesh);
  for (auto _ : state) p->compute_vertex_normals();
  state.SetLabel(name);
  set_counters(state, mesh, minimum_bytes<double>(mesh));
}

// The bandwidth bound: copy as many bytes as the minimum vertex-normal pass moves (read half, write half).
void stream_copy(benchmark::State& state) {
  const PolygonMesh& mesh = icosphere(static_cast<int>(state.range(0)));
  const std::size_t bytes = static_cast<std::size_t>(minimum_bytes<double>(mesh) / 2);
  std::vector<char> from(bytes, 1), to(bytes, 0);
  for (auto _ : state) {
    std::memcpy(to.data(), from.data(), bytes);
    benchmark::DoNotOptimize(to.data());
  }
  state.SetLabel("memcpy of the minimum traffic");
  set_counters(state, mesh, 2.0 * static_cast<double>(bytes));
}

void sizes_weightings_threads(benchmark::internal::Benchmark* b) {
  for (const int level : {6, 8})
    for (const Weighting w : all_weightings())
      for (const int threads : {1, 2}) b->Args({level, static_cast<int>(w), threads});
}

BENCHMARK(stream_copy)->Arg(6)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(our_vertex_normals, double)
    ->Apply(sizes_weightings_threads)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_TEMPLATE(our_vertex_normals, float)
    ->Apply(sizes_weightings_threads)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(our_corner_normals)->ArgsProduct({{6, 8}, {2, 30}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(our_vertex_normals_with_adjacency)
    ->Args({8, static_cast<int>(Weighting::area)})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(peer, openmesh_update_normals, peers::make_openmesh_float_peer, "OpenMesh update_normals")
    ->Arg(6)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(peer, cgal_compute_vertex_normals, make_cgal_double_peer, "CGAL compute_vertex_normals")
    ->Arg(6)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace normals::bench

BENCHMARK_MAIN();
