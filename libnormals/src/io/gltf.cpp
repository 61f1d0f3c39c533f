// The only library translation unit that includes tinygltf (Debian's libtinygltf-dev, implementation in the shared
// library); image decoding is never used.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include "normals/io/gltf.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "normals/io/io_error.h"

namespace normals::io {

struct GltfModel {
  tinygltf::Model model;
};

namespace {

// Images are carried as they are: neither decoded on reading nor re-encoded on writing.
bool keep_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}
bool keep_image_uri(const std::string*, const std::string*, const tinygltf::Image* image, bool, std::string* out_uri,
                    void*) {
  *out_uri = image->uri;
  return true;
}

// Element `i` of an accessor as doubles (components), checking every bound on the way.
class AccessorReader {
 public:
  AccessorReader(const tinygltf::Model& model, int index, const std::string& path, const std::string& what)
      : path_(path), what_(what) {
    if (index < 0 || index >= static_cast<int>(model.accessors.size()))
      fail("accessor " + std::to_string(index) + " does not exist");
    accessor_ = &model.accessors[static_cast<std::size_t>(index)];
    if (accessor_->sparse.isSparse) fail("sparse accessors are not supported");
    if (accessor_->bufferView < 0 || accessor_->bufferView >= static_cast<int>(model.bufferViews.size()))
      fail("accessor without a buffer view");
    const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(accessor_->bufferView)];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size())) fail("buffer view without a buffer");
    const std::vector<unsigned char>& data = model.buffers[static_cast<std::size_t>(view.buffer)].data;
    components_ = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor_->type));
    component_size_ = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(accessor_->componentType));
    if (components_ <= 0 || component_size_ <= 0) fail("unknown accessor type");
    stride_ = view.byteStride ? view.byteStride : static_cast<std::size_t>(components_ * component_size_);
    const std::size_t element = static_cast<std::size_t>(components_ * component_size_);
    const std::size_t begin = view.byteOffset + accessor_->byteOffset;
    if (accessor_->count > 0 &&
        (begin > data.size() || (accessor_->count - 1) * stride_ + element > data.size() - begin ||
         accessor_->byteOffset + (accessor_->count - 1) * stride_ + element > view.byteLength))
      fail("accessor reaches beyond its buffer");
    base_ = data.data() + begin;
  }
  std::size_t count() const { return accessor_->count; }
  int components() const { return components_; }
  int component_type() const { return accessor_->componentType; }
  double get(std::size_t i, int component) const {
    const unsigned char* p = base_ + i * stride_ + static_cast<std::size_t>(component * component_size_);
    switch (accessor_->componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: return load<float>(p);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return load<std::uint32_t>(p);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return load<std::uint16_t>(p);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return load<std::uint8_t>(p);
      case TINYGLTF_COMPONENT_TYPE_SHORT: return load<std::int16_t>(p);
      case TINYGLTF_COMPONENT_TYPE_BYTE: return load<std::int8_t>(p);
      default: fail("unsupported component type");
    }
  }
  [[noreturn]] void fail(const std::string& what) const { throw IoError(path_, 0, -1, what_ + ": " + what); }

 private:
  template <class T>
  static double load(const unsigned char* p) {
    T value;
    std::memcpy(&value, p, sizeof value);
    return static_cast<double>(value);
  }
  const std::string& path_;
  std::string what_;
  const tinygltf::Accessor* accessor_ = nullptr;
  int components_ = 0, component_size_ = 0;
  std::size_t stride_ = 0;
  const unsigned char* base_ = nullptr;
};

// The model as .gltf or .glb bytes. tinygltf accepts some models on reading that it then writes in a form it
// cannot read back (members of the wrong JSON type, say): the output is read back once, and refused rather
// than written when that fails.
std::string serialize(const tinygltf::Model& model, bool binary) {
  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(keep_image_uri, nullptr);
  std::ostringstream stream;
  if (!writer.WriteGltfSceneToStream(&model, stream, !binary, binary))
    throw GltfWriteError("tinygltf could not write the model");
  std::string bytes = stream.str();
  tinygltf::Model check;
  tinygltf::TinyGLTF reader;
  reader.SetImageLoader(keep_image, nullptr);
  std::string error, warning;
  const bool ok = binary ? reader.LoadBinaryFromMemory(&check, &error, &warning,
                                                       reinterpret_cast<const unsigned char*>(bytes.data()),
                                                       static_cast<unsigned int>(bytes.size()), ".")
                         : reader.LoadASCIIFromString(&check, &error, &warning, bytes.data(),
                                                      static_cast<unsigned int>(bytes.size()), ".");
  if (!ok) throw GltfWriteError("the model cannot be written so that it reads back (tinygltf: " + error + ")");
  return bytes;
}

}  // namespace

GltfDocument read_gltf(std::string_view bytes, const std::string& path, bool binary) {
  GltfDocument document;
  document.binary = binary;
  document.model = std::make_shared<GltfModel>();
  tinygltf::Model& model = document.model->model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_image, nullptr);
  std::string error, warning;
  const std::string base_dir = path == "-" ? "." : std::filesystem::path(path).parent_path().string();
  const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &error, &warning,
                                                       reinterpret_cast<const unsigned char*>(bytes.data()),
                                                       static_cast<unsigned int>(bytes.size()), base_dir)
                         : loader.LoadASCIIFromString(&model, &error, &warning, bytes.data(),
                                                      static_cast<unsigned int>(bytes.size()), base_dir);
  if (!ok) throw IoError(path, 0, -1, "not a readable glTF file: " + (error.empty() ? warning : error));
  if (!warning.empty()) document.warnings.push_back(" tinygltf: " + warning);
  for (std::size_t b = 0; b < model.buffers.size(); ++b)
    if (model.buffers[b].data.empty())
      throw IoError(path, 0, -1, "buffer " + std::to_string(b) + " is empty (glTF requires byteLength >= 1)");

  PolygonMesh& mesh = document.mesh;
  std::vector<Vec3d> own_normals;
  bool all_have_normals = true;
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p) {
      const tinygltf::Primitive& primitive = model.meshes[m].primitives[p];
      const std::string what = "mesh " + std::to_string(m) + " primitive " + std::to_string(p);
      const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
          mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        document.warnings.push_back(" " + what + ": points or lines, no normals (kept)");
        continue;
      }
      const auto position = primitive.attributes.find("POSITION");
      if (position == primitive.attributes.end()) throw IoError(path, 0, -1, what + ": no POSITION attribute");
      const AccessorReader positions(model, position->second, path, what + " POSITION");
      if (positions.components() != 3 || positions.component_type() != TINYGLTF_COMPONENT_TYPE_FLOAT)
        positions.fail("POSITION must be float VEC3");
      const auto first = static_cast<Index>(mesh.positions.size());
      for (std::size_t i = 0; i < positions.count(); ++i) {
        const Vec3d point{positions.get(i, 0), positions.get(i, 1), positions.get(i, 2)};
        if (!is_finite(point)) positions.fail("vertex " + std::to_string(i) + ": coordinate is not finite");
        mesh.positions.push_back(point);
      }
      std::vector<Index> order;  // the primitive's vertex sequence, as given by its indices or implied
      if (primitive.indices >= 0) {
        const AccessorReader indices(model, primitive.indices, path, what + " indices");
        const int type = indices.component_type();
        if (indices.components() != 1 ||
            (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
             type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
          indices.fail("indices must be unsigned integer scalars");
        for (std::size_t i = 0; i < indices.count(); ++i) {
          const double index = indices.get(i, 0);
          if (index >= static_cast<double>(positions.count()))
            indices.fail("index " + std::to_string(static_cast<std::uint64_t>(index)) + " out of range (" +
                         std::to_string(positions.count()) + " vertices)");
          order.push_back(static_cast<Index>(index));
        }
      } else {
        for (std::size_t i = 0; i < positions.count(); ++i) order.push_back(static_cast<Index>(i));
      }
      const auto first_face = static_cast<Index>(mesh.face_count());
      const auto add = [&](Index a, Index b, Index c) { mesh.add_face({first + a, first + b, first + c}); };
      if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (order.size() % 3 != 0)
          throw IoError(path, 0, -1,
                        what + ": index count " + std::to_string(order.size()) + " is not a multiple of 3");
        for (std::size_t i = 0; i + 2 < order.size(); i += 3) add(order[i], order[i + 1], order[i + 2]);
      } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (std::size_t i = 0; i + 2 < order.size(); ++i)
          i % 2 == 0 ? add(order[i], order[i + 1], order[i + 2]) : add(order[i + 1], order[i], order[i + 2]);
      } else {
        for (std::size_t i = 1; i + 1 < order.size(); ++i) add(order[0], order[i], order[i + 1]);
      }
      document.primitives.push_back({static_cast<int>(m), static_cast<int>(p), first,
                                     static_cast<Index>(positions.count()), first_face,
                                     static_cast<Index>(mesh.face_count() - first_face)});
      const auto normal = primitive.attributes.find("NORMAL");
      if (normal != primitive.attributes.end()) {
        const AccessorReader normals(model, normal->second, path, what + " NORMAL");
        if (normals.components() == 3 && normals.count() == positions.count())
          for (std::size_t i = 0; i < normals.count(); ++i)
            own_normals.push_back({normals.get(i, 0), normals.get(i, 1), normals.get(i, 2)});
        else
          all_have_normals = false;
      } else {
        all_have_normals = false;
      }
    }
  }
  if (all_have_normals && own_normals.size() == mesh.vertex_count()) document.normals = std::move(own_normals);
  return document;
}

namespace {

// Appends bytes to buffer 0, 4-byte aligned, as a new buffer view; returns the view's index.
int append_view(tinygltf::Model& model, const std::vector<unsigned char>& bytes, int target) {
  if (model.buffers.empty()) model.buffers.emplace_back();
  std::vector<unsigned char>& buffer = model.buffers.front().data;
  buffer.resize((buffer.size() + 3) / 4 * 4);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = buffer.size();
  view.byteLength = bytes.size();
  view.target = target;
  buffer.insert(buffer.end(), bytes.begin(), bytes.end());
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size() - 1);
}

// A copy of accessor `index` whose element i is the old element sources[i]; returns the new accessor.
int copy_elements(tinygltf::Model& model, int index, const std::vector<Index>& sources) {
  const tinygltf::Accessor old = model.accessors[static_cast<std::size_t>(index)];
  if (old.sparse.isSparse || old.bufferView < 0)
    throw GltfWriteError("glTF: a sparse accessor (or one without data) cannot be split at creases");
  const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(old.bufferView)];
  const auto size = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(old.componentType) *
                                             tinygltf::GetNumComponentsInType(old.type));
  const std::size_t stride = view.byteStride ? view.byteStride : size;
  const std::vector<unsigned char>& data = model.buffers[static_cast<std::size_t>(view.buffer)].data;
  std::vector<unsigned char> bytes(sources.size() * size);
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const std::size_t from = view.byteOffset + old.byteOffset + sources[i] * stride;
    if (sources[i] >= old.count || from + size > data.size())
      throw GltfWriteError("glTF: an accessor is shorter than its primitive's vertex count");
    std::memcpy(bytes.data() + i * size, data.data() + from, size);
  }
  tinygltf::Accessor copy = old;
  copy.bufferView = append_view(model, bytes, TINYGLTF_TARGET_ARRAY_BUFFER);
  copy.byteOffset = 0;
  copy.count = sources.size();
  model.accessors.push_back(copy);
  return static_cast<int>(model.accessors.size() - 1);
}

// Float VEC3 normals as a new accessor (with the min and max glTF requires of attributes).
int normal_accessor(tinygltf::Model& model, const std::vector<Vec3d>& values) {
  std::vector<unsigned char> bytes(values.size() * 12);
  std::array<double, 3> low{1, 1, 1}, high{-1, -1, -1};
  for (std::size_t v = 0; v < values.size(); ++v) {
    const float components[3] = {static_cast<float>(values[v].x), static_cast<float>(values[v].y),
                                 static_cast<float>(values[v].z)};
    std::memcpy(bytes.data() + v * 12, components, sizeof components);
    for (int i = 0; i < 3; ++i) {
      low[i] = std::min(low[i], double(components[i]));
      high[i] = std::max(high[i], double(components[i]));
    }
  }
  tinygltf::Accessor accessor;
  accessor.bufferView = append_view(model, bytes, TINYGLTF_TARGET_ARRAY_BUFFER);
  accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  accessor.type = TINYGLTF_TYPE_VEC3;
  accessor.count = values.size();
  accessor.minValues.assign(low.begin(), low.end());
  accessor.maxValues.assign(high.begin(), high.end());
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size() - 1);
}

// The primitive as an indexed triangle list of `indices` (32-bit, in a new accessor).
void set_triangle_list(tinygltf::Model& model, tinygltf::Primitive& primitive,
                       const std::vector<std::uint32_t>& indices) {
  std::vector<unsigned char> bytes(indices.size() * 4);
  if (!bytes.empty()) std::memcpy(bytes.data(), indices.data(), bytes.size());  // memcpy of null is undefined
  tinygltf::Accessor accessor;
  accessor.bufferView = append_view(model, bytes, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  accessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  accessor.type = TINYGLTF_TYPE_SCALAR;
  accessor.count = indices.size();
  model.accessors.push_back(accessor);
  primitive.indices = static_cast<int>(model.accessors.size() - 1);
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
}

// Per-corner normals: each primitive keeps its vertices (in their order, with the normal of their first
// corner's fan) and gains a copy for each further fan, attributes and morph targets copied.
void split_primitive(tinygltf::Model& model, const GltfDocument& document, const GltfPrimitive& p,
                     const VertexSplit& split, const NormalsAttribute& normals, std::vector<Index>& local) {
  constexpr Index unset = ~Index(0);
  const PolygonMesh& mesh = document.mesh;
  std::vector<Index> sources(p.vertex_count);
  for (Index v = 0; v < p.vertex_count; ++v) sources[v] = v;
  std::vector<Index> outputs(p.vertex_count);  // per local vertex: the split's output vertex
  for (Index v = 0; v < p.vertex_count; ++v) outputs[v] = p.first_vertex + v;
  std::vector<std::uint32_t> indices;
  const Index first_corner = mesh.face_offsets[p.first_face];
  const Index last_corner = mesh.face_offsets[p.first_face + p.face_count];
  for (Index c = first_corner; c < last_corner; ++c) {
    const Index o = split.corner_vertex[c];
    if (o < mesh.vertex_count()) {
      local[o] = o - p.first_vertex;
    } else if (local[o] == unset) {
      local[o] = static_cast<Index>(sources.size());
      sources.push_back(split.source_vertex[o] - p.first_vertex);
      outputs.push_back(o);
    }
    indices.push_back(local[o]);
  }
  for (Index c = first_corner; c < last_corner; ++c) local[split.corner_vertex[c]] = unset;

  tinygltf::Primitive& primitive =
      model.meshes[static_cast<std::size_t>(p.mesh)].primitives[static_cast<std::size_t>(p.primitive)];
  for (auto& [name, accessor] : primitive.attributes)
    if (name != "NORMAL") accessor = copy_elements(model, accessor, sources);
  for (auto& target : primitive.targets)
    for (auto& [name, accessor] : target) accessor = copy_elements(model, accessor, sources);
  std::vector<Vec3d> values(outputs.size());
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const Index n = split.normal[outputs[i]];
    values[i] = n < normals.values.size() ? normals.values[n] : Vec3d{};  // a vertex no corner uses: zero
  }
  primitive.attributes["NORMAL"] = normal_accessor(model, values);
  set_triangle_list(model, primitive, indices);
}

}  // namespace

void write_gltf(const GltfDocument& document, const NormalsAttribute& normals, bool binary, std::string& out) {
  if (!normals.per_corner() && normals.values.size() != document.mesh.vertex_count())
    throw std::invalid_argument("write_gltf: one normal per vertex expected");
  tinygltf::Model model = document.model->model;  // a copy: the document stays as read
  if (document.primitives.empty()) {
    out += serialize(model, binary);
    return;
  }
  if (normals.per_corner()) {
    const VertexSplit split = split_vertices_by_corner_normals(document.mesh, normals.corner_values);
    std::vector<Index> local(split.source_vertex.size(), ~Index(0));
    for (const GltfPrimitive& p : document.primitives) split_primitive(model, document, p, split, normals, local);
    out += serialize(model, binary);
    return;
  }
  if (model.buffers.empty()) model.buffers.emplace_back();
  std::vector<unsigned char>& buffer = model.buffers.front().data;
  for (const GltfPrimitive& p : document.primitives) {
    buffer.resize((buffer.size() + 3) / 4 * 4);  // float data 4-byte aligned
    const std::size_t offset = buffer.size();
    buffer.resize(offset + std::size_t(p.vertex_count) * 12);
    std::array<double, 3> low{1, 1, 1}, high{-1, -1, -1};
    for (Index v = 0; v < p.vertex_count; ++v) {
      const Vec3d n = normals.values[p.first_vertex + v];
      const float components[3] = {static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)};
      std::memcpy(buffer.data() + offset + std::size_t(v) * 12, components, sizeof components);
      for (int i = 0; i < 3; ++i) {
        low[i] = std::min(low[i], double(components[i]));
        high[i] = std::max(high[i], double(components[i]));
      }
    }
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = std::size_t(p.vertex_count) * 12;
    view.target = TINYGLTF_TARGET_ARRAY_BUFFER;
    model.bufferViews.push_back(view);
    tinygltf::Accessor accessor;
    accessor.bufferView = static_cast<int>(model.bufferViews.size() - 1);
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    accessor.type = TINYGLTF_TYPE_VEC3;
    accessor.count = p.vertex_count;
    accessor.minValues.assign(low.begin(), low.end());
    accessor.maxValues.assign(high.begin(), high.end());
    model.accessors.push_back(accessor);
    tinygltf::Primitive& primitive =
        model.meshes[static_cast<std::size_t>(p.mesh)].primitives[static_cast<std::size_t>(p.primitive)];
    primitive.attributes["NORMAL"] = static_cast<int>(model.accessors.size() - 1);
    if (document.faces_rewritten) {
      const PolygonMesh& mesh = document.mesh;
      std::vector<std::uint32_t> indices;
      for (Index c = mesh.face_offsets[p.first_face]; c < mesh.face_offsets[p.first_face + p.face_count]; ++c)
        indices.push_back(mesh.face_indices[c] - p.first_vertex);
      set_triangle_list(model, primitive, indices);
    }
  }
  out += serialize(model, binary);
}

}  // namespace normals::io
