#include "normals/io/stl.h"

#include <cstring>

#include <gtest/gtest.h>

#include "test_support.h"

namespace normals::io {
namespace {

std::string binary_stl(const std::vector<std::array<float, 9>>& triangles, std::size_t drop_bytes = 0) {
  std::string bytes(80, ' ');
  const auto count = static_cast<std::uint32_t>(triangles.size());
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& t : triangles) {
    const float normal[3] = {0, 0, 0};
    bytes.append(reinterpret_cast<const char*>(normal), 12);
    bytes.append(reinterpret_cast<const char*>(t.data()), 36);
    bytes.append(2, '\0');
  }
  bytes.resize(bytes.size() - drop_bytes);
  return bytes;
}

TEST(StlReader, BinaryWeldsByExactPosition) {
  const StlMesh stl = read_stl(binary_stl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {1, 0, 0, 1, 1, 0, 0, 1, 0}}), "in.stl");
  EXPECT_TRUE(stl.binary);
  EXPECT_EQ(stl.corners_read, 6u);
  EXPECT_EQ(stl.mesh.vertex_count(), 4u);
  EXPECT_EQ(stl.welded_vertices, 2u);
  EXPECT_EQ(stl.mesh.face_indices, (std::vector<Index>{0, 1, 2, 1, 3, 2}));
  EXPECT_EQ(stl.mesh.positions[3], (Vec3d{1, 1, 0}));
}

TEST(StlReader, AsciiIncludingABinaryLookalikeName) {
  const StlMesh stl = read_stl(
      "solid part\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n      vertex 0 1 0\n"
      "    endloop\n  endfacet\n  facet normal 0 0 1\n outer loop\n vertex 1 0 0\n vertex 1 1 0\n vertex 0 1 0\n"
      " endloop\n endfacet\nendsolid part\n",
      "in.stl");
  EXPECT_FALSE(stl.binary);
  EXPECT_EQ(stl.mesh.vertex_count(), 4u);
  EXPECT_EQ(stl.mesh.face_indices, (std::vector<Index>{0, 1, 2, 1, 3, 2}));
}

TEST(StlReader, BadInput) {
  const auto error_of = [](const std::string& bytes) {
    return testing::error_message([&] { read_stl(bytes, "in.stl"); });
  };
  EXPECT_EQ(error_of(binary_stl({{0, 0, 0, 1, 0, 0, 0, 1, 0}}, 10)),
            "in.stl: byte 80: binary STL header says 1 triangles (134 bytes), but the file has 124 bytes");
  EXPECT_EQ(error_of(binary_stl({{0, 0, 0, 1, 0, 0, 0, 1, std::nanf("")}})),
            "in.stl: byte 120: triangle 0: coordinate is not finite");
  EXPECT_EQ(error_of("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\nendloop\n"),
            "in.stl:5: vertex: expected 3 coordinates");
  EXPECT_EQ(error_of("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"),
            "in.stl:8: unexpected end of file: expected 'endfacet'");
  EXPECT_EQ(
      error_of(
          "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"),
      "in.stl:9: file ends without 'endsolid'");
  EXPECT_EQ(error_of("hello"), "in.stl: not an STL file (too short for binary, no 'solid' for ascii)");
}

}  // namespace
}  // namespace normals::io
