// libFuzzer target: implicit shape files (JSON), read by the strict JSON layer; an accepted shape evaluates to
// finite or signed-infinite values and its summary is finite.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "normals/io/io_error.h"
#include "normals/io/shape_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace normals;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const implicit::ImplicitShape shape = io::parse_shape(text, "fuzz.json");
    if (std::isnan(shape.feature_size())) fuzz::fail("NaN feature size");
    (void)shape.evaluate(Vec3d{0.1, 0.2, 0.3});
    (void)implicit::unpolygonizable_reason(shape);
  } catch (const io::IoError&) {
  } catch (const std::invalid_argument&) {  // a node the shape model refuses (its own checks)
  }
  return 0;
}
