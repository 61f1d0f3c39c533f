// libFuzzer target: the OBJ reader, then normals and a write/read round trip of whatever it accepts.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "normals/io/io_error.h"
#include "normals/io/mesh_file.h"
#include "normals/io/obj.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace normals;
  io::ObjDocument document;
  try {
    document = io::read_obj(std::string(reinterpret_cast<const char*>(data), size), "fuzz.obj");
  } catch (const io::IoError&) {
    return 0;  // rejected with a message: the expected outcome for most inputs
  }
  fuzz::check_normals(document.mesh);
  io::NormalsAttribute normals{std::vector<Vec3d>(document.mesh.vertex_count(), Vec3d{0, 0, 1}), {}};
  std::string out;
  io::write_obj(document, normals, out);
  const io::ObjDocument again = io::read_obj(out, "fuzz-out.obj");
  fuzz::check_same_mesh(document.mesh, again.mesh);
  if (again.mesh.positions != document.mesh.positions) fuzz::fail("round trip changed a position");
  // Into glTF (a primitive per material, texture coordinates): read back, the same triangles.
  io::MeshFile file{io::FileFormat::obj, document, {}, {}};
  std::string gltf;
  try {
    io::write_mesh(file, io::FileFormat::glb, normals, {}, gltf);
  } catch (const io::IoError&) {
    return 0;  // positions beyond float range: refused
  } catch (const io::GltfWriteError&) {
    return 0;
  }
  std::size_t triangles = 0;
  for (std::size_t f = 0; f < document.mesh.face_count(); ++f)
    triangles += document.mesh.face_offsets[f + 1] - document.mesh.face_offsets[f] - 2;
  if (io::read_gltf(gltf, "fuzz-out.glb", true).mesh.face_count() != triangles)
    fuzz::fail("the glTF written has other triangles");
  return 0;
}
