#include "normals/io/ply.h"

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "normals/io/io_error.h"
#include "test_support.h"

namespace normals::io {
namespace {

const std::string ascii_tetra =
    "ply\n"
    "format ascii 1.0\n"
    "comment made by hand\n"
    "obj_info units mm\n"
    "element vertex 4\n"
    "property float x\nproperty float y\nproperty float z\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    "element face 4\n"
    "property list uchar int vertex_indices\n"
    "property int material\n"
    "comment between elements\n"
    "element edge 1\n"
    "property int vertex1\nproperty int vertex2\n"
    "end_header\n"
    "0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n0 0 1.5 10 20 30\n"
    "3 0 2 1 7\n3 0 1 3 7\n3 0 3 2 8\n3 1 2 3 8\n"
    "0 3\n";

std::string error_of(const std::string& bytes) {
  return testing::error_message([&] { read_ply(bytes, "in.ply"); });
}

NormalsAttribute four_normals() {
  return {{{0, 0, -1}, {0.6, 0, 0.8}, {0, 1, 0}, {0.25, 0.5, 0.75}}, {}};
}

// The normals as a float property holds them.
std::vector<Vec3d> four_normals_in_float() {
  std::vector<Vec3d> rounded;
  for (const Vec3d& n : four_normals().values)
    rounded.push_back({static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)});
  return rounded;
}

TEST(PlyReader, AsciiWithExtraPropertiesAndElements) {
  const PlyDocument d = read_ply(ascii_tetra, "in.ply");
  EXPECT_EQ(d.encoding, PlyEncoding::ascii);
  ASSERT_EQ(d.mesh.vertex_count(), 4u);
  EXPECT_EQ(d.mesh.positions[3], (Vec3d{0, 0, 1.5}));
  EXPECT_EQ(d.mesh.face_indices, (std::vector<Index>{0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}));
  ASSERT_EQ(d.elements.size(), 3u);
  EXPECT_EQ(d.find("vertex")->find("blue")->values, (std::vector<double>{0, 0, 255, 30}));
  EXPECT_EQ(d.find("face")->find("material")->values, (std::vector<double>{7, 7, 8, 8}));
  EXPECT_EQ(d.find("edge")->find("vertex2")->values, (std::vector<double>{3}));
  ASSERT_EQ(d.header_lines.size(), 3u);
  EXPECT_EQ(d.header_lines[2].text, "comment between elements");
  EXPECT_EQ(d.header_lines[2].before_element, 2u);
  EXPECT_TRUE(d.normals.empty());
}

TEST(PlyWriter, EveryEncodingRoundTripsEverything) {
  const PlyDocument original = read_ply(ascii_tetra, "in.ply");
  for (const PlyEncoding encoding :
       {PlyEncoding::ascii, PlyEncoding::binary_little_endian, PlyEncoding::binary_big_endian}) {
    std::string bytes;
    write_ply(original, four_normals(), bytes, encoding);
    const PlyDocument again = read_ply(bytes, "out.ply");
    EXPECT_EQ(again.encoding, encoding);
    EXPECT_EQ(again.mesh.positions, original.mesh.positions);
    EXPECT_EQ(again.mesh.face_indices, original.mesh.face_indices);
    EXPECT_EQ(again.normals, four_normals_in_float());
    ASSERT_EQ(again.elements.size(), 3u);
    for (std::size_t e = 0; e < 3; ++e) {
      for (const PlyProperty& p : original.elements[e].properties) {
        const PlyProperty* q = again.elements[e].find(p.name);
        ASSERT_NE(q, nullptr) << p.name;
        EXPECT_EQ(q->type, p.type) << p.name;
        EXPECT_EQ(q->values, p.values) << p.name;
      }
    }
    // nx, ny, nz are added to the vertex element as float, as its positions are float.
    EXPECT_EQ(again.find("vertex")->properties.size(), 9u);
    EXPECT_EQ(again.find("vertex")->find("ny")->type, PlyType::float32);
    EXPECT_EQ(again.header_lines.size(), 3u);
  }
}

// The binary writer (column by column) and the ASCII one (row by row) are separate loops: a document with lists
// in three elements, per-corner normals that split vertices and normal errors must read back the same from both.
TEST(PlyWriter, BinaryAndAsciiWritersAgreeOnListsSplitsAndErrors) {
  const std::string lists =
      "ply\nformat ascii 1.0\n"
      "element vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
      "property list uchar short tags\nproperty float normal_error\nproperty int8 label\n"
      "element face 4\nproperty list uchar uint vertex_indices\nproperty list ushort float texcoord\n"
      "element edge 1\nproperty uint16 vertex1\nproperty list uchar uchar marks\n"
      "end_header\n"
      "0 0 0 2 -5 7 0.5 -3\n1 0 0 0 0.25 4\n0 1 0 1 300 1 -128\n0 0 1.5 3 1 2 3 0 127\n"
      "3 0 2 1 2 0.5 1\n3 0 1 3 0\n3 0 3 2 4 1 2 3 4\n3 1 2 3 1 9\n"
      "65535 4 1 2 3 255\n";
  const PlyDocument original = read_ply(lists, "in.ply");
  // Every corner its own normal: each vertex is copied once per face it is in.
  NormalsAttribute split;
  for (std::size_t c = 0; c < original.mesh.face_indices.size(); ++c) {
    const double k = static_cast<double>(c);
    split.values.push_back(normalized_or_zero(Vec3d{1.0 + k, 2.0, -3.0 * k}));
    split.corner_values.push_back(static_cast<Index>(c));
  }
  const std::vector<float> errors{0.5f, 1.25f, 3.0f, 0.125f};
  std::string ascii;
  write_ply(original, split, ascii, PlyEncoding::ascii, {}, errors);
  const PlyDocument expected = read_ply(ascii, "ascii.ply");
  ASSERT_EQ(expected.find("vertex")->count, 12u);
  for (const PlyEncoding encoding : {PlyEncoding::binary_little_endian, PlyEncoding::binary_big_endian}) {
    std::string binary;
    write_ply(original, split, binary, encoding, {}, errors);
    const PlyDocument again = read_ply(binary, "binary.ply");
    EXPECT_EQ(again.mesh.positions, expected.mesh.positions);
    EXPECT_EQ(again.mesh.face_offsets, expected.mesh.face_offsets);
    EXPECT_EQ(again.mesh.face_indices, expected.mesh.face_indices);
    EXPECT_EQ(again.normals, expected.normals);
    ASSERT_EQ(again.elements.size(), expected.elements.size());
    for (std::size_t e = 0; e < expected.elements.size(); ++e) {
      ASSERT_EQ(again.elements[e].properties.size(), expected.elements[e].properties.size());
      for (std::size_t i = 0; i < expected.elements[e].properties.size(); ++i) {
        const PlyProperty& p = expected.elements[e].properties[i];
        const PlyProperty& q = again.elements[e].properties[i];
        EXPECT_EQ(q.name, p.name);
        EXPECT_EQ(q.type, p.type) << p.name;
        EXPECT_EQ(q.count_type, p.count_type) << p.name;
        EXPECT_EQ(q.values, p.values) << p.name;
        EXPECT_EQ(q.list_offsets, p.list_offsets) << p.name;
      }
    }
  }
  // The copies carry their source's tags, label and error: vertex 3's copies are the last three rows.
  const PlyElement& vertex = *expected.find("vertex");
  EXPECT_EQ(vertex.find("label")->values.back(), 127);
  EXPECT_EQ(vertex.find("normal_error")->values.back(), 0.125);
  EXPECT_EQ(vertex.find("tags")->values.back(), 3);
}

// The binary writer places a block of rows of one size by stride (triangles, quads: short integer lists made in
// registers; a float list item by item) and any other block by a cursor per row: blocks of triangles, of quads and
// of both, past the writer's block of 4096 rows, with a face property and a list of floats, read back as the
// ASCII writer's rows.
TEST(PlyWriter, BinaryRowsOfOneSizeAndOfManyAgreeWithAscii) {
  constexpr int triangles = 5000, quads = 4200, mixed = 300, vertices = 64;
  std::ostringstream text;
  text << "ply\nformat ascii 1.0\nelement vertex " << vertices
       << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << triangles + quads + mixed
       << "\nproperty list uchar int vertex_indices\nproperty ushort material\nproperty list uchar float weights\n"
          "end_header\n";
  for (int v = 0; v < vertices; ++v) text << v % 8 << " " << v / 8 << " " << v % 3 << "\n";
  const auto face = [&](int f, int corners) {
    text << corners;
    for (int k = 0; k < corners; ++k) text << " " << (f * 7 + k * 13) % vertices;
    text << " " << f % 65536 << " 3 " << 0.25 * f << " -1.5 " << f % 5 << "\n";
  };
  for (int f = 0; f < triangles; ++f) face(f, 3);
  for (int f = 0; f < quads; ++f) face(triangles + f, 4);
  for (int f = 0; f < mixed; ++f) face(triangles + quads + f, 3 + f % 3);
  const PlyDocument original = read_ply(text.str(), "in.ply");
  std::string ascii;
  write_ply(original, {}, ascii, PlyEncoding::ascii);
  const PlyDocument expected = read_ply(ascii, "ascii.ply");
  for (const PlyEncoding encoding : {PlyEncoding::binary_little_endian, PlyEncoding::binary_big_endian}) {
    std::string binary;
    write_ply(original, {}, binary, encoding);
    const PlyDocument again = read_ply(binary, "binary.ply");
    EXPECT_EQ(again.mesh.positions, expected.mesh.positions);
    EXPECT_EQ(again.mesh.face_offsets, expected.mesh.face_offsets);
    EXPECT_EQ(again.mesh.face_indices, expected.mesh.face_indices);
    const PlyElement& faces = *again.find("face");
    EXPECT_EQ(faces.find("material")->values, expected.find("face")->find("material")->values);
    EXPECT_EQ(faces.find("weights")->values, expected.find("face")->find("weights")->values);
    EXPECT_EQ(faces.find("weights")->list_offsets, expected.find("face")->find("weights")->list_offsets);
  }
  EXPECT_EQ(expected.mesh.face_indices, original.mesh.face_indices);
  EXPECT_EQ(expected.mesh.face_count(), std::size_t{triangles + quads + mixed});
}

TEST(PlyWriter, AsciiOutputIsExactText) {
  const PlyDocument original = read_ply(ascii_tetra, "in.ply");
  std::string bytes;
  write_ply(original, four_normals(), bytes);
  const std::string header_end = "end_header\n";
  const std::string body = bytes.substr(bytes.find(header_end) + header_end.size());
  EXPECT_EQ(body,
            "0 0 0 255 0 0 0 0 -1\n1 0 0 0 255 0 0.6 0 0.8\n0 1 0 0 0 255 0 1 0\n0 0 1.5 10 20 30 0.25 0.5 0.75\n"
            "3 0 2 1 7\n3 0 1 3 7\n3 0 3 2 8\n3 1 2 3 8\n0 3\n");
  EXPECT_NE(bytes.find("obj_info units mm\nelement vertex 4\n"), std::string::npos);
  EXPECT_NE(bytes.find("property float nx\nproperty float ny\nproperty float nz\nelement face 4\n"), std::string::npos);
}

TEST(PlyWriter, ExistingNormalsAreReplacedInPlace) {
  std::string with_normals = ascii_tetra;
  with_normals.replace(with_normals.find("property uchar red"), 0,
                       "property float nx\nproperty float ny\nproperty float nz\n");
  for (const char* row : {"0 0 0 ", "1 0 0 ", "0 1 0 ", "0 0 1.5 "}) {
    const std::size_t at =
        with_normals.find(std::string("\n") + row, with_normals.find("end_header")) + 1 + std::strlen(row);
    with_normals.insert(at, "9 9 9 ");
  }
  const PlyDocument d = read_ply(with_normals, "in.ply");
  EXPECT_EQ(d.normals[0], (Vec3d{9, 9, 9}));
  std::string bytes;
  write_ply(d, four_normals(), bytes);
  const PlyDocument again = read_ply(bytes, "out.ply");
  EXPECT_EQ(again.normals, four_normals_in_float());
  EXPECT_EQ(again.find("vertex")->properties[3].name, "nx");
  EXPECT_EQ(again.find("vertex")->properties.size(), 9u);
}

TEST(PlyWriter, NormalErrorsAreOneFloatPropertyReplacingAnyOfThatName) {
  const PlyDocument original = read_ply(ascii_tetra, "in.ply");
  const std::vector<float> errors{0.5f, 0.25f, 1.5f, 180.0f};
  std::string bytes;
  write_ply(original, four_normals(), bytes, std::nullopt, {}, errors);
  EXPECT_NE(bytes.find("property float nz\nproperty float normal_error\nelement face 4\n"), std::string::npos);
  const std::string body = bytes.substr(bytes.find("end_header\n") + 11);
  EXPECT_EQ(body.substr(0, body.find("\n3 ")),
            "0 0 0 255 0 0 0 0 -1 0.5\n1 0 0 0 255 0 0.6 0 0.8 0.25\n0 1 0 0 0 255 0 1 0 1.5\n"
            "0 0 1.5 10 20 30 0.25 0.5 0.75 180");
  // Its own output again, and a file with a list of that name: still one normal_error, a float.
  std::string again;
  write_ply(read_ply(bytes, "out.ply"), four_normals(), again, std::nullopt, {}, errors);
  EXPECT_EQ(again, bytes);
  std::string with_list = ascii_tetra;
  with_list.replace(with_list.find("property uchar red"), 0, "property list uchar float normal_error\n");
  for (const char* row : {"0 0 0 ", "1 0 0 ", "0 1 0 ", "0 0 1.5 "}) {
    const std::size_t at = with_list.find(std::string("\n") + row, with_list.find("end_header")) + 1 + std::strlen(row);
    with_list.insert(at, "2 7 7 ");
  }
  std::string replaced;
  write_ply(read_ply(with_list, "in.ply"), four_normals(), replaced, std::nullopt, {}, errors);
  EXPECT_EQ(replaced.find("normal_error"), replaced.rfind("normal_error"));
  EXPECT_NE(replaced.find("property float normal_error\n"), std::string::npos);
  EXPECT_EQ(read_ply(replaced, "out.ply").find("vertex")->find("normal_error")->values,
            (std::vector<double>{0.5, 0.25, 1.5, 180}));
  const std::vector<float> short_errors(3);
  EXPECT_THROW(write_ply(original, four_normals(), bytes, std::nullopt, {}, short_errors), std::invalid_argument);
}

TEST(PlyWriter, MeshDocumentUsesFloatOnlyWhenExact) {
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0.5, 0}};
  mesh.add_face({0, 1, 2});
  EXPECT_EQ(make_ply_document(mesh).find("vertex")->find("x")->type, PlyType::float32);
  mesh.positions[1].x = 0.1;
  const PlyDocument d = make_ply_document(mesh);
  EXPECT_EQ(d.find("vertex")->find("x")->type, PlyType::float64);
  std::string bytes;
  write_ply(d, {{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}}, {}}, bytes);
  EXPECT_NE(bytes.find("property double nx"), std::string::npos);
  EXPECT_EQ(read_ply(bytes, "x.ply").mesh.positions, mesh.positions);
}

std::string binary_triangle(bool truncate, float z_of_last) {
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float coordinates[9] = {0, 0, 0, 1, 0, 0, 0, 1, z_of_last};
  bytes.append(reinterpret_cast<const char*>(coordinates), sizeof coordinates);
  bytes.push_back(3);
  const int indices[3] = {0, 1, 2};
  bytes.append(reinterpret_cast<const char*>(indices), truncate ? 8 : 12);
  return bytes;
}

TEST(PlyReader, Binary) {
  const PlyDocument d = read_ply(binary_triangle(false, 0.25f), "in.ply");
  EXPECT_EQ(d.mesh.positions[2], (Vec3d{0, 1, 0.25}));
  EXPECT_EQ(d.mesh.face_indices, (std::vector<Index>{0, 1, 2}));
}

// A binary PLY large enough for the reader's parts (163842 vertices, 327680 faces): x y z, an own uchar
// property between them and the normals, and the faces; `edit` may change a face's record (its items) first.
std::string large_binary_ply(const std::function<void(std::size_t face, std::vector<int>& items)>& edit = {}) {
  const PolygonMesh mesh = testing::make_icosphere(7);
  std::string bytes = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(mesh.vertex_count()) +
                      "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
                      "property float nx\nproperty float ny\nproperty float nz\nelement face " +
                      std::to_string(mesh.face_count()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  const auto put = [&](auto value) { bytes.append(reinterpret_cast<const char*>(&value), sizeof value); };
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3d& p = mesh.positions[v];
    for (const double c : {p.x, p.y, p.z}) put(static_cast<float>(c));
    put(static_cast<std::uint8_t>(v % 251));
    for (const double c : {p.z, p.x, p.y}) put(static_cast<float>(c));
  }
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    std::vector<int> items(mesh.face_indices.begin() + 3 * f, mesh.face_indices.begin() + 3 * f + 3);
    if (edit) edit(f, items);
    put(static_cast<std::uint8_t>(items.size()));
    for (const int i : items) put(i);
  }
  return bytes;
}

void expect_same_document(const PlyDocument& a, const PlyDocument& b) {
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
  EXPECT_EQ(a.mesh.face_offsets, b.mesh.face_offsets);
  EXPECT_EQ(a.mesh.face_indices, b.mesh.face_indices);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.warnings, b.warnings);
  EXPECT_EQ(a.find("vertex")->find("red")->values, b.find("vertex")->find("red")->values);
}

// The parts' triangle layout holds only while every record before a part's is a triangle; each case puts
// what breaks it (a quad, an index out of range, a repeated vertex) into the last part.
TEST(PlyReader, BinaryRecordsReadInPartsAreTheDocumentOfOnePass) {
  const std::string plain = large_binary_ply();
  const PlyDocument one = read_ply(plain, "in.ply", {}, 1);
  EXPECT_EQ(one.mesh.face_indices.size(), 3 * 327680u);
  EXPECT_EQ(one.mesh.face_offsets[327680], 3 * 327680u);
  EXPECT_EQ(one.find("vertex")->find("red")->values[163841], 163841 % 251);
  EXPECT_EQ(one.normals[163841].x, one.mesh.positions[163841].z);
  for (const int threads : {2, 3, 8}) expect_same_document(one, read_ply(plain, "in.ply", {}, threads));

  constexpr std::size_t late = 300000;
  const std::string quad = large_binary_ply([](std::size_t f, std::vector<int>& items) {
    if (f == late) items.push_back(0);
  });
  const PlyDocument with_quad = read_ply(quad, "in.ply", {}, 3);
  EXPECT_EQ(with_quad.mesh.face_offsets[late + 1] - with_quad.mesh.face_offsets[late], 4u);
  EXPECT_EQ(with_quad.mesh.face_indices.size(), 3 * 327680u + 1);
  expect_same_document(read_ply(quad, "in.ply", {}, 1), with_quad);

  const std::string repeated = large_binary_ply([](std::size_t f, std::vector<int>& items) {
    if (f == late) items[2] = items[0];
  });
  const PlyDocument with_repeat = read_ply(repeated, "in.ply", {}, 3);
  EXPECT_EQ(with_repeat.warnings, (std::vector<std::string>{"face 300000 repeats a vertex (kept)"}));
  expect_same_document(read_ply(repeated, "in.ply", {}, 1), with_repeat);

  const std::string out_of_range = large_binary_ply([](std::size_t f, std::vector<int>& items) {
    if (f == late) items[1] = -1;
    if (f == late + 1) items[0] = 163842;
  });
  const std::string message = testing::error_message([&] { read_ply(out_of_range, "in.ply", {}, 3); });
  EXPECT_NE(message.find(": face 300000: vertex index -1 out of range (163842 vertices)"), std::string::npos);
  EXPECT_EQ(testing::error_message([&] { read_ply(out_of_range, "in.ply", {}, 1); }), message);
}

// Each part stops at its first coordinate that is not finite; the error is the earliest of all parts'.
TEST(PlyReader, TheFirstNonFiniteCoordinateIsTheErrorWhicheverPartFindsIt) {
  std::string bytes = large_binary_ply();
  const std::size_t data = bytes.find("end_header\n") + 11;
  constexpr std::size_t record = 3 * 4 + 1 + 3 * 4;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  std::memcpy(&bytes[data + 160000 * record + 4], &nan, 4);  // y of vertex 160000: the last part
  std::memcpy(&bytes[data + 50000 * record + 8], &inf, 4);   // z of vertex 50000: the first of two parts
  const std::string expected =
      "in.ply: byte " + std::to_string(data + 50000 * record) + ": vertex 50000: coordinate is not finite";
  for (const int threads : {1, 2, 3})
    EXPECT_EQ(testing::error_message([&] { read_ply(bytes, "in.ply", {}, threads); }), expected);
}

TEST(PlyReader, BadInputNamesFileWhereAndWhat) {
  const std::string header_size = std::to_string(binary_triangle(false, 0).find("end_header\n") + 11);
  EXPECT_EQ(error_of(binary_triangle(true, 0)),
            "in.ply: byte " + std::to_string(std::stoi(header_size) + 36 + 1 + 8) +
                ": truncated binary data while reading face 0 property 'vertex_indices'");
  EXPECT_EQ(error_of(binary_triangle(false, std::numeric_limits<float>::quiet_NaN())),
            "in.ply: byte " + std::to_string(std::stoi(header_size) + 24) + ": vertex 2: coordinate is not finite");

  // Each case: replace `from` by `to` in the valid file, expect this message.
  const struct {
    std::string from, to, message;
  } edits[] = {
      {"element vertex 4", "element vertex 999999999999",
       "in.ply:20: element 'vertex' declares 999999999999 records, more than the file's remaining 103 bytes can hold"},
      {"3 1 2 3 8", "3 1 2 4 8", "in.ply:27: face 3: vertex index 4 out of range (4 vertices)"},
      {"3 0 3 2 8", "2 0 3 8", "in.ply:26: face 2 has 2 vertices (a face needs at least 3)"},
      {"0 0 1.5", "0 0 abc", "in.ply:23: expected a number for vertex 3 property 'z', got 'abc'"},
      {"0 0 1.5 10", "0 0 1.5 300", "in.ply:23: vertex 3 property 'red': 300 out of range of uchar"},
      {"property float y", "property quad y", "in.ply:7: unknown PLY type 'quad'"},
  };
  for (const auto& edit : edits) {
    std::string bytes = ascii_tetra;
    bytes.replace(bytes.find(edit.from), edit.from.size(), edit.to);
    EXPECT_EQ(error_of(bytes), edit.message);
  }

  std::string short_data = ascii_tetra.substr(0, ascii_tetra.find("0 3\n"));
  EXPECT_EQ(error_of(short_data),
            "in.ply:28: element 'edge' declares 1 records, more than the file's remaining 1 bytes can hold");

  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelement vertex 0\n"), "in.ply:3: header ends without end_header");
  EXPECT_EQ(error_of("plyx\n"), "in.ply:1: not a PLY file (first line is not 'ply')");
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n"),
            "in.ply: no vertex element");
}

}  // namespace
}  // namespace normals::io

namespace normals::io {
namespace {

// A vertex of many distinct normals (past the eight a vertex's copies are chained for, then looked up): its first
// normal keeps the vertex, each further one a copy in the order first met, repeats find their copy.
TEST(PlyWriter, AVertexOfManyNormalsSplitsInTheOrderTheyCome) {
  PolygonMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<Index> keys{5, 6, 5, 7, 8, 9, 10, 11, 12, 13, 14, 6, 15, 5, 14, 16, 15};
  std::vector<Index> corner_values;
  for (const Index key : keys) {
    mesh.add_face({0, 1, 2});
    corner_values.insert(corner_values.end(), {key, 0, 1});
  }
  const VertexSplit split = split_vertices_by_corner_normals(mesh, corner_values);
  // Vertex 0's keys in first-come order: 5 (itself), then 6, 7, ..., 16 as copies 3, 4, ..., 13.
  const std::vector<Index> copy_of_key{0, 0, 0, 0, 0, 0, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13};
  ASSERT_EQ(split.source_vertex.size(), 14u);
  for (std::size_t f = 0; f < keys.size(); ++f) {
    EXPECT_EQ(split.corner_vertex[3 * f], copy_of_key[keys[f]]) << f;
    EXPECT_EQ(split.corner_vertex[3 * f + 1], 1u);
    EXPECT_EQ(split.corner_vertex[3 * f + 2], 2u);
  }
  for (Index g = 3; g < 14; ++g) {
    EXPECT_EQ(split.source_vertex[g], 0u);
    EXPECT_EQ(split.normal[g], g + 3);
  }
  EXPECT_EQ(split.normal[0], 5u);
  // The same grouping behind group_by_vertex.
  NormalsAttribute normals;
  for (Index k = 0; k < 17; ++k) normals.values.push_back({0, 0, static_cast<double>(k)});
  normals.corner_values = corner_values;
  const NormalsAttribute grouped = group_by_vertex(mesh, normals);
  EXPECT_EQ(grouped.corner_values, split.corner_vertex);
  ASSERT_EQ(grouped.values.size(), 14u);
  for (Index g = 0; g < 14; ++g) EXPECT_EQ(grouped.values[g].z, split.normal[g]) << g;
}

TEST(PlyWriter, PerCornerNormalsSplitOnlyWhereNeeded) {
  const std::string input =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 10\n1 0 0 11\n0 1 0 12\n1 1 1 13\n3 0 1 2\n3 1 3 2\n";
  const PlyDocument d = read_ply(input, "in.ply");
  // Face 0 flat +z, face 1 another normal: vertices 1 and 2 sit on both and are split.
  const NormalsAttribute normals{{{0, 0, 1}, {0, 0.6f, 0.8f}}, {0, 0, 0, 1, 1, 1}};
  const VertexSplit split = split_vertices_by_corner_normals(d.mesh, normals.corner_values);
  EXPECT_EQ(split.source_vertex, (std::vector<Index>{0, 1, 2, 3, 1, 2}));
  EXPECT_EQ(split.corner_vertex, (std::vector<Index>{0, 1, 2, 4, 3, 5}));
  EXPECT_EQ(split.added_vertices(4), 2u);
  std::string out;
  write_ply(d, normals, out);
  EXPECT_EQ(
      out.substr(out.find("end_header\n") + 11),
      "0 0 0 10 0 0 1\n1 0 0 11 0 0 1\n0 1 0 12 0 0 1\n1 1 1 13 0 0.6 0.8\n1 0 0 11 0 0.6 0.8\n0 1 0 12 0 0.6 0.8\n"
      "3 0 1 2\n3 4 3 5\n");
  EXPECT_NE(out.find("element vertex 6\n"), std::string::npos);
}

}  // namespace
}  // namespace normals::io

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <sys/resource.h>

#include "normals/io/file_io.h"
#include "normals/io/mesh_file.h"

namespace normals::io {
namespace {

std::string contents_of(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  return text.str();
}

// A file output is written in pieces as it grows (one or more drains for these sizes): the bytes must be those
// of the whole output made in memory, for OBJ and for PLY in each encoding.
TEST(FileOutput, DrainedFileEqualsTheOutputMadeInMemory) {
  const PolygonMesh mesh = testing::make_icosphere(7);
  std::vector<Vec3d> values(mesh.vertex_count());
  for (std::size_t v = 0; v < values.size(); ++v) values[v] = normalized_or_zero(mesh.positions[v]);
  const NormalsAttribute normals{values, {}};
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "normals_drain_test.out";
  for (const auto& [format, encoding] :
       {std::pair{FileFormat::obj, PlyEncoding::ascii}, std::pair{FileFormat::ply, PlyEncoding::ascii},
        std::pair{FileFormat::ply, PlyEncoding::binary_big_endian}}) {
    const MeshFile file = make_mesh_file(mesh, format);
    WriteOptions options;
    options.ply_encoding = encoding;
    std::string in_memory;
    write_mesh(file, format, normals, options, in_memory);
    ASSERT_GT(in_memory.size(), drain_threshold);
    write_mesh_file(path.string(), file, format, normals, options);
    EXPECT_TRUE(contents_of(path) == in_memory) << to_string(format);
  }
  std::filesystem::remove(path);
}

// A write that fails part way (here the file size limit, EFBIG, on the first or a later piece) is an IoError
// naming the output; the file it would replace keeps its content, and no temporary file stays.
TEST(FileOutput, AFailedWriteLeavesTheTargetAsItWas) {
  const PolygonMesh mesh = testing::make_icosphere(7);
  const std::vector<Vec3d> values(mesh.vertex_count(), Vec3d{0, 0, 1});
  const MeshFile file = make_mesh_file(mesh, FileFormat::obj);
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / "normals_failed_write_test";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  const std::string target = (folder / "out.obj").string();
  write_file_atomically(target, [](std::string& out) { out = "old content\n"; });
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto previous_handler = std::signal(SIGXFSZ, SIG_IGN);  // the write fails instead of killing the process
  for (const rlim_t limit : {rlim_t{100}, rlim_t{6} << 20}) {   // the first piece fails; the second
    rlimit small = saved;
    small.rlim_cur = limit;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    const std::string message = testing::error_message([&] {
      write_mesh_file(target, file, FileFormat::obj, {values, {}});
    });
    ::setrlimit(RLIMIT_FSIZE, &saved);
    EXPECT_EQ(message, target + ": cannot write: File too large") << limit;
    EXPECT_EQ(contents_of(target), "old content\n");
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder), std::filesystem::directory_iterator()), 1);
  }
  std::signal(SIGXFSZ, previous_handler);
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace normals::io
