// libFuzzer target: the STL reader (ascii and binary), then normals of whatever it accepts.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "normals/io/io_error.h"
#include "normals/io/stl.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const normals::io::StlMesh stl =
        normals::io::read_stl(std::string(reinterpret_cast<const char*>(data), size), "fuzz.stl");
    if (stl.corners_read != stl.mesh.corner_count()) normals::fuzz::fail("corner count");
    normals::fuzz::check_normals(stl.mesh);
  } catch (const normals::io::IoError&) {
  }
  return 0;
}
