// libFuzzer target: the PLY reader, then normals and a round trip through every encoding.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "normals/io/io_error.h"
#include "normals/io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace normals;
  io::PlyDocument document;
  try {
    document = io::read_ply(std::string(reinterpret_cast<const char*>(data), size), "fuzz.ply");
  } catch (const io::IoError&) {
    return 0;
  }
  fuzz::check_normals(document.mesh);
  io::NormalsAttribute normals{std::vector<Vec3d>(document.mesh.vertex_count(), Vec3d{0, 0, 1}), {}};
  for (const auto encoding :
       {io::PlyEncoding::ascii, io::PlyEncoding::binary_little_endian, io::PlyEncoding::binary_big_endian}) {
    std::string out;
    io::write_ply(document, normals, out, encoding);
    const io::PlyDocument again = io::read_ply(out, "fuzz-out.ply");
    fuzz::check_same_mesh(document.mesh, again.mesh);
  }
  return 0;
}
