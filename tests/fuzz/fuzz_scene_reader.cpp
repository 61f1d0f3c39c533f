// libFuzzer target: scene files (JSON), read by the strict JSON layer; an accepted scene plans without error.
#include <cstddef>
#include <cstdint>

#include "normals/io/io_error.h"
#include "normals/shading/plan.h"
#include "normals/shading/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace normals;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const shading::Scene scene = shading::parse_scene(text, "fuzz.json", ".");
    (void)shading::make_plan(scene).explain();
  } catch (const io::IoError&) {
  }
  return 0;
}
