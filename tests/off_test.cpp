#include "normals/io/off.h"

#include <gtest/gtest.h>

#include "normals/io/io_error.h"
#include "test_support.h"

namespace normals::io {
namespace {

std::string error_of(const std::string& text) {
  return testing::error_message([&] { read_off(text, "in.off"); });
}

TEST(OffReader, PolygonsCommentsAndColourVariant) {
  const PlyDocument document = read_off(
      "COFF\n# comment\n5 2 0\n0 0 0 1 0 0 1\n1 0 0 1 0 0 1\n1 1 0 1 0 0 1\n0 1 0 1 0 0 1\n"
      "0.5 0.5 1 1 0 0 1\n4 0 1 2 3\n3 0 1 4 255 0 0\n",
      "in.off");
  const PolygonMesh& mesh = document.mesh;
  EXPECT_EQ(mesh.vertex_count(), 5u);
  EXPECT_EQ(mesh.positions[4], (Vec3d{0.5, 0.5, 1}));
  EXPECT_EQ(mesh.face_offsets, (std::vector<Index>{0, 4, 7}));
  EXPECT_EQ(mesh.face_indices, (std::vector<Index>{0, 1, 2, 3, 0, 1, 4}));
  // Vertex colours are floats here (0..1); face colours are given on one face only, so they are dropped.
  EXPECT_EQ(document.find("vertex")->find("alpha")->type, PlyType::float32);
  EXPECT_EQ(document.find("vertex")->find("red")->values, (std::vector<double>{1, 1, 1, 1, 1}));
  EXPECT_EQ(document.find("face")->find("red"), nullptr);
  EXPECT_EQ(document.warnings,
            (std::vector<std::string>{"face colours are not 3 or 4 numbers on every face: dropped"}));
}

TEST(OffReader, NormalsAndIntegerColoursBecomePlyProperties) {
  const PlyDocument document = read_off(
      "CNOFF\n3 1 0\n0 0 0 0 0 1 255 0 0\n1 0 0 0 0 1 0 255 0\n0 1 0 0 0 1 0 0 255\n3 0 1 2 10 20 30 40\n", "in.off");
  EXPECT_EQ(document.normals, (std::vector<Vec3d>{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}}));
  const PlyElement& vertex = *document.find("vertex");
  ASSERT_EQ(vertex.properties.size(), 9u);
  EXPECT_EQ(vertex.find("green")->type, PlyType::uint8);
  EXPECT_EQ(vertex.find("green")->values, (std::vector<double>{0, 255, 0}));
  EXPECT_EQ(document.find("face")->find("alpha")->values, (std::vector<double>{40}));
  std::string out;
  write_ply(document, {{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}}, {}}, out, PlyEncoding::ascii);
  EXPECT_EQ(out.substr(out.find("end_header\n") + 11),
            "0 0 0 0 0 1 255 0 0\n1 0 0 0 0 1 0 255 0\n0 1 0 0 0 1 0 0 255\n3 0 1 2 10 20 30 40\n");
}

TEST(OffReader, CountsOnTheHeaderLine) {
  EXPECT_EQ(read_off("OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "in.off").mesh.face_count(), 1u);
}

TEST(OffReader, BadInput) {
  EXPECT_EQ(error_of("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
            "in.off:6: face 0: vertex index 3 out of range (3 vertices)");
  EXPECT_EQ(error_of("OFF\n3 1 0\n0 0 0\n1 0 0\n"), "in.off:4: unexpected end of file: expected a vertex line");
  EXPECT_EQ(error_of("OFF\n3000000 1 0\n"), "in.off:2: vertex count 3000000 is impossible for a file of this size");
  EXPECT_EQ(error_of("PLY\n"), "in.off:1: not an OFF file (expected OFF, COFF, NOFF or CNOFF, got 'PLY')");
  EXPECT_EQ(error_of("OFF\n3 1 0\n0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n"), "in.off:5: vertex 2: coordinate is not finite");
  EXPECT_EQ(error_of("OFF\n3 1 0\n0 0 0\n1 0\n"), "in.off:4: vertex 1: expected 3 numbers");
  EXPECT_EQ(error_of("4OFF\n"), "in.off:1: the 4OFF variant is not supported (OFF, COFF, NOFF, CNOFF are)");
  EXPECT_EQ(error_of("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n"),
            "in.off:6: face 0 has 2 vertices (a face needs at least 3)");
}

}  // namespace
}  // namespace normals::io
