// Mesh file throughput (MB/s of file): our readers and writers beside OpenMesh's read_mesh/write_mesh on the
// same files, a 655k-vertex icosphere as binary PLY (~25 MB) and ASCII OBJ, in one run.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include <benchmark/benchmark.h>

#include "normals/io/file_io.h"
#include "normals/io/mesh_file.h"
#include "peers.h"
#include "test_support.h"

namespace normals::bench {
namespace {

using peers::openmesh_load;
using peers::openmesh_read_vertex_count;
using peers::openmesh_save;

namespace fs = std::filesystem;

// The test files, written once per run into the system's temporary directory.
const std::string& sample_file(const std::string& extension) {
  static std::map<std::string, std::string> paths;
  auto it = paths.find(extension);
  if (it != paths.end()) return it->second;
  static const PolygonMesh mesh = testing::make_icosphere(8);
  io::MeshFile file;
  file.format = extension == "obj" ? io::FileFormat::obj : io::FileFormat::ply;
  file.document = mesh;
  const std::string path = (fs::temp_directory_path() / ("normals_io_bench." + extension)).string();
  std::vector<Vec3d> normals(mesh.vertex_count());
  for (std::size_t v = 0; v < normals.size(); ++v) normals[v] = normalized_or_zero(mesh.positions[v]);
  // Float positions in the PLY, as most real files have.
  PolygonMesh rounded = mesh;
  for (Vec3d& p : rounded.positions) p = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
  file.document = rounded;
  io::write_mesh_file(path, file, file.format, {normals, {}});
  return paths.emplace(extension, path).first->second;
}

// Before a write benchmark: the dirty pages an earlier one left (OpenMesh does not fsync) written out now, so
// that they are not flushed inside the next one's fsync.
void flush_earlier_writes() {
  ::sync();
}

void set_throughput(benchmark::State& state, const std::string& path) {
  state.counters["MB/s"] = benchmark::Counter(static_cast<double>(fs::file_size(path)) * 1e-6,
                                              benchmark::Counter::kIsIterationInvariantRate);
  state.counters["MB"] = static_cast<double>(fs::file_size(path)) * 1e-6;
}

// Args: threads (the OBJ reader parses parts of the text on each, the binary PLY reader parts of its records).
void our_read(benchmark::State& state, const char* extension) {
  const std::string& path = sample_file(extension);
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const io::MeshFile file = io::read_mesh_file(path, std::nullopt, {}, threads);
    benchmark::DoNotOptimize(file.mesh().positions.data());
  }
  set_throughput(state, path);
}

void our_write(benchmark::State& state, const char* extension) {
  const std::string& path = sample_file(extension);
  const io::MeshFile file = io::read_mesh_file(path);
  const std::vector<Vec3d> normals(file.mesh().vertex_count(), Vec3d{0, 0, 1});
  const std::string out = path + ".out." + extension;
  flush_earlier_writes();
  for (auto _ : state) io::write_mesh_file(out, file, file.format, {normals, {}});
  set_throughput(state, out);
  fs::remove(out);
}

// The memory-copy bound for a file of this size: its bytes copied once (from the page cache, as a reader gets
// them), into a buffer reused across iterations.
void copy_file_bytes(benchmark::State& state, const char* extension) {
  const std::string& path = sample_file(extension);
  const std::shared_ptr<const io::FileContents> contents = io::FileContents::open(path);
  const std::string_view bytes = contents->view();
  std::vector<char> copy(bytes.size());
  for (auto _ : state) {
    std::memcpy(copy.data(), bytes.data(), bytes.size());
    benchmark::DoNotOptimize(copy.data());
  }
  set_throughput(state, path);
}

// The bound for writing a file of this size: our output's bytes, made beforehand, copied piece by piece into
// one buffer of the size our writers drain and written from it by plain write() calls to a new file, each
// piece's disk write started at once, flushed (fsync) and renamed into place, as every writer of ours does: a
// writer that cost nothing to format. A writer's ratio to it is what its formatting costs beyond the system's share.
void plain_write(benchmark::State& state, const char* extension) {
  const std::string& path = sample_file(extension);
  const io::MeshFile file = io::read_mesh_file(path);
  const std::vector<Vec3d> normals(file.mesh().vertex_count(), Vec3d{0, 0, 1});
  std::string bytes;
  io::write_mesh(file, file.format, {normals, {}}, {}, bytes);
  const std::string out = path + ".plain." + extension;
  const std::string temporary = out + ".tmp";
  std::vector<char> piece(io::drain_threshold);
  flush_earlier_writes();
  for (auto _ : state) {
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    bool written = fd >= 0;
    for (std::size_t at = 0; written && at < bytes.size(); at += piece.size()) {
      const std::size_t size = std::min(bytes.size() - at, piece.size());
      std::memcpy(piece.data(), bytes.data() + at, size);
      written = ::write(fd, piece.data(), size) == static_cast<ssize_t>(size);
      ::sync_file_range(fd, static_cast<off_t>(at), static_cast<off_t>(size), SYNC_FILE_RANGE_WRITE);
    }
    if (!written || ::fsync(fd) != 0 || ::close(fd) != 0 || std::rename(temporary.c_str(), out.c_str()) != 0)
      state.SkipWithError("plain write failed");
  }
  set_throughput(state, out);
  fs::remove(out);
}

void openmesh_read(benchmark::State& state, const char* extension) {
  const std::string& path = sample_file(extension);
  for (auto _ : state) benchmark::DoNotOptimize(openmesh_read_vertex_count(path));
  set_throughput(state, path);
}

void openmesh_write(benchmark::State& state, const char* extension) {
  const std::string& path = sample_file(extension);
  const std::string out = path + ".openmesh." + extension;
  auto mesh = openmesh_load(path);
  flush_earlier_writes();
  for (auto _ : state) openmesh_save(*mesh, out);
  set_throughput(state, out);
  fs::remove(out);
}

BENCHMARK_CAPTURE(copy_file_bytes, binary_ply, "ply")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(our_read, binary_ply, "ply")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(openmesh_read, binary_ply, "ply")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(our_read, ascii_obj, "obj")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(openmesh_read, ascii_obj, "obj")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(plain_write, binary_ply, "ply")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(our_write, binary_ply, "ply")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(openmesh_write, binary_ply, "ply")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(plain_write, ascii_obj, "obj")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(our_write, ascii_obj, "obj")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(openmesh_write, ascii_obj, "obj")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace normals::bench
