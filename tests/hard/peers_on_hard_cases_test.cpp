// What the peers return on the hard cases, beside ours: the README's table comes from this test's output.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "normals/io/mesh_file.h"
#include "normals/vertex_normals.h"
#include "peers.h"

namespace normals {
namespace {

namespace fs = std::filesystem;

struct Counts {
  std::size_t non_finite = 0, zero = 0, not_unit = 0;
};

Counts count(const std::vector<Vec3d>& normals) {
  Counts c;
  for (const Vec3d& n : normals) {
    if (!is_finite(n))
      ++c.non_finite;
    else if (n == Vec3d{})
      ++c.zero;
    else if (std::fabs(length(n) - 1) > 1e-6)
      ++c.not_unit;
  }
  return c;
}

std::string cell(const Counts& c) {
  if (c.non_finite + c.zero + c.not_unit == 0) return "all unit";
  std::string s;
  if (c.non_finite) s += std::to_string(c.non_finite) + " NaN ";
  if (c.zero) s += std::to_string(c.zero) + " zero ";
  if (c.not_unit) s += std::to_string(c.not_unit) + " not unit";
  return s;
}

TEST(HardCases, OursNeverNanWhereThePeersMayBe) {
  std::vector<fs::path> paths;
  for (const auto& entry : fs::directory_iterator(NORMALS_DATA_DIR "/hard"))
    if (entry.path().extension() == ".obj") paths.push_back(entry.path());
  std::sort(paths.begin(), paths.end());
  std::printf(
      "| case | vertices | ours, every weighting (zeros: the documented fallback) | OpenMesh update_normals | "
      "CGAL compute_vertex_normals |\n|---|---:|---|---|---|\n");
  for (const fs::path& path : paths) {
    const PolygonMesh mesh = io::read_mesh_file(path.string()).mesh();
    // One cell when every weighting returns the same kind of result, else one entry per weighting.
    std::string ours, first;
    bool same = true;
    for (const Weighting w : all_weightings()) {
      const Counts c = count(per_vertex_normals(mesh, {w, 1}));
      EXPECT_EQ(c.non_finite, 0u) << path << " " << to_string(w);
      EXPECT_EQ(c.not_unit, 0u) << path << " " << to_string(w);
      if (first.empty()) first = cell(c);
      same = same && cell(c) == first;
      ours += (ours.empty() ? "" : ", ") + std::string(to_string(w)) + ": " + cell(c);
    }
    std::string row =
        "| " + path.stem().string() + " | " + std::to_string(mesh.vertex_count()) + " | " + (same ? first : ours);
    for (const peers::PeerMethod method : {peers::PeerMethod::openmesh, peers::PeerMethod::cgal}) {
      std::vector<Vec3d> normals(mesh.vertex_count());
      const auto peer = peers::make_peer(method, mesh);
      peer->compute_vertex_normals();
      peer->vertex_normals(normals);
      row += " | " + cell(count(normals));
    }
    std::printf("%s |\n", row.c_str());
  }
}

}  // namespace
}  // namespace normals
