// libFuzzer target: the OFF reader, then normals of whatever it accepts.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "normals/io/io_error.h"
#include "normals/io/off.h"
#include "normals/io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const normals::io::PlyDocument document =
        normals::io::read_off(std::string(reinterpret_cast<const char*>(data), size), "fuzz.off");
    normals::fuzz::check_normals(document.mesh);
    // What OFF read must be writable as PLY and read back the same.
    std::string out;
    normals::io::write_ply(document, {std::vector<normals::Vec3d>(document.mesh.vertex_count()), {}}, out);
    normals::fuzz::check_same_mesh(document.mesh, normals::io::read_ply(out, "fuzz-out.ply").mesh);
  } catch (const normals::io::IoError&) {
  }
  return 0;
}
