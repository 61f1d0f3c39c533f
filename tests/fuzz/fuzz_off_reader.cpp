// libFuzzer target: the OFF reader, then normals of whatever it accepts.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "normals/io/io_error.h"
#include "normals/io/off.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const normals::PolygonMesh mesh = normals::io::read_off(std::string(reinterpret_cast<const char*>(data), size), "fuzz.off");
    normals::fuzz::check_normals(mesh);
  } catch (const normals::io::IoError&) {
  }
  return 0;
}
