#include "normals/io/stl.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "normals/io/io_error.h"
#include "normals/io/text_scanner.h"

namespace normals::io {
namespace {

// Welds corners with bit-identical positions (so -0 and +0 stay apart, as they are different bits).
class Welder {
 public:
  explicit Welder(StlMesh& out) : out_(out) {}
  Index add(Vec3d p) {
    ++out_.corners_read;
    const Key key{std::bit_cast<std::uint64_t>(p.x), std::bit_cast<std::uint64_t>(p.y),
                  std::bit_cast<std::uint64_t>(p.z)};
    const auto [it, inserted] = index_.try_emplace(key, static_cast<Index>(out_.mesh.positions.size()));
    if (inserted) out_.mesh.positions.push_back(p);
    return it->second;
  }
  void reserve(std::size_t corners) { index_.reserve(corners / 2); }

 private:
  struct Key {
    std::uint64_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
      h ^= (k.y + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2));
      h ^= (k.z + 0x85157AF5ull + (h << 6) + (h >> 2));
      return static_cast<std::size_t>(h);
    }
  };
  StlMesh& out_;
  std::unordered_map<Key, Index, Hash> index_;
};

StlMesh read_binary(std::string_view bytes, const std::string& path, std::uint32_t triangles,
                    const Progress& progress) {
  StlMesh result;
  result.binary = true;
  Welder welder(result);
  welder.reserve(std::size_t(triangles) * 3);
  result.mesh.face_indices.reserve(std::size_t(triangles) * 3);
  result.mesh.face_offsets.reserve(std::size_t(triangles) + 1);
  for (std::uint32_t t = 0; t < triangles; ++t) {
    const std::size_t record = 84 + std::size_t(t) * 50;
    if (progress && (t & 0xffff) == 0) progress(record, bytes.size());
    Index corners[3];
    for (int k = 0; k < 3; ++k) {
      float xyz[3];
      std::memcpy(xyz, bytes.data() + record + 12 + 12 * k, sizeof xyz);  // STL is little-endian, as is the host
      const Vec3d p{xyz[0], xyz[1], xyz[2]};
      if (!is_finite(p))
        throw IoError(path, 0, static_cast<std::int64_t>(record + 12 + 12 * k),
                      "triangle " + std::to_string(t) + ": coordinate is not finite");
      corners[k] = welder.add(p);
    }
    result.mesh.add_face({corners[0], corners[1], corners[2]});
  }
  result.welded_vertices = result.corners_read - result.mesh.vertex_count();
  return result;
}

StlMesh read_ascii(std::string_view text, const std::string& path, const Progress& progress) {
  StlMesh result;
  Welder welder(result);
  TextScanner scanner(text);
  std::size_t line = 1;
  auto fail = [&](const std::string& what) -> void { throw IoError(path, line, -1, what); };
  // Moves to the next non-blank token, counting lines.
  auto next_token = [&]() -> std::string_view {
    while (true) {
      const std::string_view token = scanner.token();
      if (!token.empty()) return token;
      if (scanner.at_end()) return {};
      scanner.rest_of_line();
      ++line;
    }
  };
  auto expect = [&](std::string_view word) {
    const std::string_view token = next_token();
    if (token.empty()) fail("unexpected end of file: expected '" + std::string(word) + "'");
    if (token != word) fail("expected '" + std::string(word) + "', got '" + std::string(token) + "'");
  };
  expect("solid");
  scanner.rest_of_line();  // the solid's name
  ++line;
  while (true) {
    const std::string_view token = next_token();
    if (token == "endsolid") break;
    if (token.empty()) fail("file ends without 'endsolid'");
    if (progress && (result.mesh.face_count() & 0xffff) == 0) progress(scanner.position(), text.size());
    if (token != "facet") fail("expected 'facet' or 'endsolid', got '" + std::string(token) + "'");
    scanner.rest_of_line();  // the facet normal, ignored: normals are what this tool computes
    ++line;
    expect("outer");
    expect("loop");
    Index corners[3];
    for (Index& corner : corners) {
      expect("vertex");
      Vec3d p;
      for (int k = 0; k < 3; ++k) {
        if (!scanner.read_double(p[k])) fail("vertex: expected 3 coordinates");
        if (!std::isfinite(p[k])) fail("vertex: coordinate is not finite");
      }
      corner = welder.add(p);
    }
    result.mesh.add_face({corners[0], corners[1], corners[2]});
    expect("endloop");
    expect("endfacet");
  }
  result.welded_vertices = result.corners_read - result.mesh.vertex_count();
  return result;
}

}  // namespace

StlMesh read_stl(std::string_view bytes, const std::string& path, const Progress& progress) {
  if (bytes.size() >= 84) {
    std::uint32_t triangles;
    std::memcpy(&triangles, bytes.data() + 80, sizeof triangles);
    if (bytes.size() == 84 + std::size_t(triangles) * 50) {
      StlMesh result = read_binary(bytes, path, triangles, progress);
      if (progress) progress(bytes.size(), bytes.size());
      return result;
    }
  }
  const std::size_t start = bytes.find_first_not_of(" \t\r\n");
  if (start != std::string::npos && bytes.compare(start, 5, "solid") == 0) {
    StlMesh result = read_ascii(bytes, path, progress);
    if (progress) progress(bytes.size(), bytes.size());
    return result;
  }
  if (bytes.size() >= 84) {
    std::uint32_t triangles;
    std::memcpy(&triangles, bytes.data() + 80, sizeof triangles);
    throw IoError(path, 0, 80,
                  "binary STL header says " + std::to_string(triangles) + " triangles (" +
                      std::to_string(84 + std::size_t(triangles) * 50) + " bytes), but the file has " +
                      std::to_string(bytes.size()) + " bytes");
  }
  throw IoError(path, 0, -1, "not an STL file (too short for binary, no 'solid' for ascii)");
}

}  // namespace normals::io
