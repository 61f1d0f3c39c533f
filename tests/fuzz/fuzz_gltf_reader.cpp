// libFuzzer target: the glTF reader (JSON or GLB by the first bytes), then normals and a write/read round trip.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_support.h"
#include "normals/io/gltf.h"
#include "normals/io/io_error.h"
#include "normals/io/mesh_file.h"
#include "normals/io/obj.h"
#include "normals/io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace normals;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const bool binary = bytes.starts_with("glTF");
  io::GltfDocument document;
  try {
    document = io::read_gltf(bytes, "fuzz.gltf", binary);
  } catch (const io::IoError&) {
    return 0;
  }
  fuzz::check_normals(document.mesh);
  std::string out;
  try {
    io::write_gltf(document, {std::vector<Vec3d>(document.mesh.vertex_count(), Vec3d{0, 0, 1}), {}}, {binary, ""}, out);
  } catch (const io::GltfWriteError&) {
    return 0;  // refused with a message rather than written unreadable: allowed
  }
  fuzz::check_same_mesh(document.mesh, io::read_gltf(out, "fuzz-out.gltf", binary).mesh);
  // Into OBJ (welded positions, texture coordinates, objects, materials): read back, the same faces.
  const std::size_t faces = document.mesh.face_count();
  const io::MeshFile file{io::FileFormat::gltf, document, {}, {}};
  io::WriteOptions options;
  options.material_library = "fuzz.mtl";
  std::string obj;
  io::write_mesh(file, io::FileFormat::obj, {std::vector<Vec3d>(document.mesh.vertex_count(), Vec3d{0, 0, 1}), {}},
                 options, obj);
  const io::ObjDocument back = io::read_obj(obj, "fuzz-out.obj");
  if (back.mesh.face_count() != faces) fuzz::fail("the OBJ written has other faces");
  // Its points and lines: a `p` a point, an `l` a segment, each naming vertices it has.
  std::size_t elements = 0, written = 0;
  for (const io::GltfLoosePrimitive& l : document.loose) elements += l.vertices.size() / (l.points ? 1 : 2);
  for (const io::ObjStatement& s : back.statements) {
    const std::string_view text = back.text.substr(s.begin, s.end - s.begin);
    if (s.kind != io::ObjStatementKind::other || !(io::is_statement(text, "l") || io::is_statement(text, "p")))
      continue;
    ++written;
    if (io::element_vertices(text, back.mesh.vertex_count(), back.mesh.vertex_count()).empty())
      fuzz::fail("the OBJ written has a point or line naming no vertex");
  }
  if (written != elements) fuzz::fail("the OBJ written has other points or lines");
  // Into PLY (colours, texture coordinates per vertex): read back, the same faces.
  std::string ply;
  io::write_mesh(file, io::FileFormat::ply, {std::vector<Vec3d>(document.mesh.vertex_count(), Vec3d{0, 0, 1}), {}},
                 options, ply);
  if (io::read_ply(ply, "fuzz-out.ply").mesh.face_count() != faces) fuzz::fail("the PLY written has other faces");
  // The split at creases, as `compute --crease` writes it: every attribute and morph target copied to the
  // split vertices, so every accessor index, view and range the file gives is used. Two normals alternating
  // over the corners split every vertex with more than one corner.
  if (document.mesh.corner_count() == 0) return 0;  // nothing per corner (read_mesh_file refuses such files)
  io::NormalsAttribute corners{{{0, 0, 1}, {1, 0, 0}}, std::vector<Index>(document.mesh.corner_count())};
  for (std::size_t c = 0; c < corners.corner_values.size(); ++c) corners.corner_values[c] = c % 2;
  std::string split;
  try {
    io::write_gltf(document, corners, {binary, ""}, split);
  } catch (const io::GltfWriteError&) {
    return 0;
  }
  const io::GltfDocument again = io::read_gltf(split, "fuzz-split.gltf", binary);
  if (again.mesh.face_count() != document.mesh.face_count()) fuzz::fail("the split changed the face count");
  return 0;
}
