// libFuzzer target: the .mtl reader, then its writer: every factor finite and in [0, 1], and the text written
// reads back to the same materials.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_support.h"
#include "normals/io/mtl.h"

namespace {

bool in_unit_range(double x) {
  return std::isfinite(x) && x >= 0 && x <= 1;
}

bool same(const normals::io::Material& a, const normals::io::Material& b) {
  return a.name == b.name && a.base_color == b.base_color && a.emissive == b.emissive && a.metallic == b.metallic &&
         a.roughness == b.roughness && a.base_color_texture == b.base_color_texture;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace normals;
  const io::MaterialLibrary library =
      io::parse_mtl(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.mtl");
  for (const io::Material& m : library.materials) {
    for (const double x : m.base_color)
      if (!in_unit_range(x)) fuzz::fail("base colour outside [0, 1]");
    for (const double x : m.emissive)
      if (!in_unit_range(x)) fuzz::fail("emission outside [0, 1]");
    if (!in_unit_range(m.metallic) || !in_unit_range(m.roughness)) fuzz::fail("factor outside [0, 1]");
  }
  const io::MaterialLibrary again = io::parse_mtl(io::mtl_text(library.materials), "fuzz-out.mtl");
  if (again.materials.size() != library.materials.size()) fuzz::fail("round trip changed the material count");
  for (std::size_t i = 0; i < again.materials.size(); ++i)
    if (!same(again.materials[i], library.materials[i])) fuzz::fail("round trip changed a material");
  if (!again.problems.empty() || !again.ignored.empty()) fuzz::fail("the text written does not read cleanly");
  return 0;
}
