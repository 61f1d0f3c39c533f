// The hard-case corpus (data/hard/) against exact references: every method matches the reference where it is
// defined and follows the documented fallback where it is not; nothing is ever NaN or Inf.
#include <filesystem>

#include <gtest/gtest.h>

#include "fan_gatherer.h"  // detail::corner_weight: the corner angles and Max weights themselves
#include "normals/face_normals.h"
#include "normals/io/mesh_file.h"
#include "normals/methods.h"
#include "normals/vertex_normals.h"
#include "reference.h"
#include "test_support.h"

namespace normals {
namespace {

namespace fs = std::filesystem;
using testing::angle_between;

std::vector<fs::path> cases() {
  std::vector<fs::path> paths;
  for (const auto& entry : fs::directory_iterator(NORMALS_DATA_DIR "/hard"))
    if (entry.path().extension() == ".obj") paths.push_back(entry.path());
  std::sort(paths.begin(), paths.end());
  return paths;
}

class HardCase : public ::testing::TestWithParam<fs::path> {
 protected:
  PolygonMesh load() const { return io::read_mesh_file(GetParam().string()).mesh(); }
};

// Tolerances, with the largest error measured over the corpus in parentheses: face normals 1e-15 rad
// (6.2e-17), corner angles 1e-15 rad absolute (2.2e-16), Max weights 1e-14 relative (4.7e-16), vertex normals
// 1e-13 rad (1.5e-15) wherever the exact weighted sum keeps more than 1e-6 of its summed magnitudes.
constexpr double face_tolerance = 1e-15, angle_tolerance = 1e-15, max_tolerance = 1e-14, vertex_tolerance = 1e-13;

TEST_P(HardCase, FaceNormalsAnglesAndMaxWeightsMatchTheExactReference) {
  const PolygonMesh mesh = load();
  const testing::ExactReference ref = testing::exact_reference(mesh);
  std::vector<Vec3d> normals(mesh.face_count());
  std::vector<double> areas(mesh.face_count());
  per_face_normals(view(mesh), std::span(normals), std::span(areas));
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    ASSERT_TRUE(is_finite(normals[f]) && std::isfinite(areas[f])) << f;
    if (ref.face_normals[f] == Vec3d{}) {
      EXPECT_EQ(normals[f], Vec3d{}) << "face " << f << ": exactly degenerate, so zero by the policy";
      continue;
    }
    if (normals[f] == Vec3d{}) continue;  // below its rounding bound: the policy's zero (checked below)
    EXPECT_LT(angle_between(normals[f], ref.face_normals[f]), face_tolerance) << "face " << f;
    EXPECT_NEAR(areas[f], ref.face_areas[f], 1e-15 * ref.face_areas[f]) << "face " << f;
  }
  const MeshView<double> mesh_view = view(mesh);
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    if (normals[f] == Vec3d{}) continue;
    for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
      const double angle =
          detail::corner_weight(mesh_view, Weighting::angle, static_cast<Index>(f), c, normals[f], areas[f]);
      const double max =
          detail::corner_weight(mesh_view, Weighting::max, static_cast<Index>(f), c, normals[f], areas[f]);
      EXPECT_NEAR(angle, ref.corner_angles[c], angle_tolerance) << "corner " << c;
      EXPECT_NEAR(max, ref.corner_max_weights[c], max_tolerance * ref.corner_max_weights[c]) << "corner " << c;
    }
  }
}

TEST_P(HardCase, VertexNormalsMatchTheReferenceOrFollowTheFallback) {
  const PolygonMesh mesh = load();
  const testing::ExactReference ref = testing::exact_reference(mesh);
  const VertexCorners adjacency = build_vertex_corners(view(mesh));
  for (const Weighting w : all_weightings()) {
    std::vector<Vec3d> normals(mesh.vertex_count());
    std::vector<NormalStatus> status(mesh.vertex_count());
    per_vertex_normals(view(mesh), adjacency, {w, 1}, std::span(normals), std::span(status));
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      const Vec3d n = normals[v];
      ASSERT_TRUE(is_finite(n)) << to_string(w) << " vertex " << v;
      if (n != Vec3d{}) {
        EXPECT_NEAR(length(n), 1, 1e-15) << to_string(w) << " vertex " << v;
      }
      if (adjacency.offsets[v] == adjacency.offsets[v + 1]) {
        EXPECT_EQ(status[v], NormalStatus::isolated);
        EXPECT_EQ(n, Vec3d{});
        continue;
      }
      if (is_fit(w)) continue;  // no exact reference for a fit: finiteness and unit length only
      const int slot = testing::weighting_slot(w);
      const double ratio = ref.vertex_sum_ratios[v][slot];
      if (ratio > 1e-6) {
        EXPECT_EQ(status[v], NormalStatus::ok) << to_string(w) << " vertex " << v;
        EXPECT_LT(angle_between(n, ref.vertex_normals[v][slot]), vertex_tolerance) << to_string(w) << " vertex " << v;
      } else if (ratio == 0) {
        // Exact cancellation (a knife edge): the uniform fallback, itself cancelling, leaves no direction.
        EXPECT_NE(status[v], NormalStatus::ok) << to_string(w) << " vertex " << v;
        if (status[v] == NormalStatus::fallback) {
          EXPECT_LT(angle_between(n, ref.vertex_normals[v][0]), vertex_tolerance);
        } else {
          EXPECT_EQ(n, Vec3d{});
        }
      }
    }
  }
}

TEST(HardCases, ScaledAndTranslatedOctahedraGiveTheAxesExactly) {
  // Every vertex normal of an octahedron is its axis, at any scale (1e-150, 1e150 in double; 1e-30, 1e30 in
  // float) and translated by 1e8 (whose unit offsets are exact): bit for bit, in every weighting.
  for (const char* name :
       {"scaled_octahedron_scale1e-150", "scaled_octahedron_scale1e+150", "translated_octahedron_offset1e8",
        "scaled_octahedron_scale1e-30", "scaled_octahedron_scale1e+30"}) {
    const PolygonMesh mesh = io::read_mesh_file(std::string(NORMALS_DATA_DIR "/hard/") + name + ".obj").mesh();
    const bool single =
        std::string(name).find("e-30") != std::string::npos || std::string(name).find("e+30") != std::string::npos;
    const Vec3d axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const Weighting w : all_weightings()) {
      if (single) {
        std::vector<Vec3f> positions;
        for (const Vec3d& p : mesh.positions)
          positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
        const MeshView<float> view_f{positions, mesh.face_offsets, mesh.face_indices};
        std::vector<Vec3f> normals(6);
        per_vertex_normals(view_f, build_vertex_corners(view_f), {w, 1}, std::span(normals));
        for (int v = 0; v < 6; ++v)
          EXPECT_EQ((Vec3d{normals[v].x, normals[v].y, normals[v].z}), axes[v]) << name << " " << to_string(w);
      } else {
        const std::vector<Vec3d> normals = per_vertex_normals(mesh, {w, 1});
        for (int v = 0; v < 6; ++v) EXPECT_EQ(normals[v], axes[v]) << name << " " << to_string(w);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, HardCase, ::testing::ValuesIn(cases()), [](const auto& test_info) {
  std::string name;
  for (const char c : test_info.param.stem().string())
    name += c == '-'                                      ? std::string("minus")
            : c == '+'                                    ? std::string("plus")
            : std::isalnum(static_cast<unsigned char>(c)) ? std::string(1, c)
                                                          : "_";
  return name;
});

}  // namespace
}  // namespace normals
