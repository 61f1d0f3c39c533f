// The only library translation unit that includes tinygltf (Debian's libtinygltf-dev, implementation in the shared
// library); image decoding is never used.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include "normals/io/gltf.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include <nlohmann/json.hpp>

#include "byte_range.h"
#include "confined_file.h"
#include "io/json_reader.h"
#include "normals/io/io_error.h"
#include "normals/io/text_scanner.h"
#include "relative_reference.h"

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

// What a glTF file may make us read: only the buffers it names, and only regular files inside its own folder
// (after resolving "..", symbolic links and the current directory, which tinygltf also searches). Images
// are never opened (they are carried by URI, not decoded).
struct Confinement {
  std::filesystem::path directory;             // canonical
  std::vector<std::filesystem::path> allowed;  // canonical paths of the buffer URIs
};

std::string url_decoded(const std::string& uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// A relative path as a URI reference: everything but unreserved characters and '/' percent-encoded.
std::string url_encoded(const std::string& path) {
  std::string out;
  for (const char c : path) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '.' || c == '_' || c == '~' || c == '/') {
      out += c;
    } else {
      static constexpr char hex[] = "0123456789ABCDEF";
      out += '%';
      out += hex[u >> 4];
      out += hex[u & 15];
    }
  }
  return out;
}

std::optional<std::filesystem::path> confined_path(const std::string& path, const Confinement& c) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  if (ec || std::find(c.allowed.begin(), c.allowed.end(), p) == c.allowed.end()) return std::nullopt;
  return detail::file_inside(c.directory, p);
}

bool confined_exists(const std::string& path, void* data) {
  return confined_path(path, *static_cast<const Confinement*>(data)).has_value();
}

std::string unexpanded(const std::string& path, void*) {
  return path;  // no "~" or environment expansion: a URI names a file beside the model
}

bool confined_read(std::vector<unsigned char>* out, std::string* error, const std::string& path, void* data) {
  const std::optional<std::filesystem::path> p = confined_path(path, *static_cast<const Confinement*>(data));
  if (!p) {
    *error = "not a file beside the model";
    return false;
  }
  std::optional<std::vector<unsigned char>> content = detail::regular_file_content(*p);
  if (!content) {
    *error = "cannot open";
    return false;
  }
  *out = std::move(*content);
  return true;
}

bool no_write(std::string* error, const std::string&, const std::vector<unsigned char>&, void*) {
  *error = "writing external files is not done here";
  return false;
}

// The JSON of a .gltf, or the JSON chunk of a .glb (empty when the container is malformed: tinygltf then says
// what is wrong).
std::string_view gltf_json(std::string_view bytes, bool binary) {
  if (!binary) return bytes;
  if (bytes.size() < 20) return {};
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  if (bytes.compare(16, 4, "JSON") != 0 || length > bytes.size() - 20) return {};
  return bytes.substr(20, length);
}

// Reads the structure of the JSON without building it: refuses nesting beyond the depth limit (tinygltf's
// recursive parser would overflow the stack) and collects the buffers' URIs and the required extensions.
class GltfScan : public nlohmann::json_sax<nlohmann::json> {
 public:
  std::vector<std::string> buffer_uris;
  std::vector<std::string> extensions_required;
  bool too_deep = false;

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t& text) override {
    // ["buffers"][i]["uri"]: the document's key "buffers", an array, an object's key "uri".
    if (stack_.size() == 3 && stack_[0].key == "buffers" && !stack_[1].object && stack_[2].key == "uri")
      buffer_uris.push_back(text);
    if (stack_.size() == 2 && stack_[0].key == "extensionsRequired" && !stack_[1].object)
      extensions_required.push_back(text);
    return value();
  }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(true); }
  bool key(string_t& text) override {
    stack_.back().key = text;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(false); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

 private:
  struct Frame {
    bool object;
    std::string key;
  };
  bool open(bool object) {
    if (stack_.size() >= static_cast<std::size_t>(detail::json_depth_limit)) {
      too_deep = true;
      return false;
    }
    stack_.push_back({object, {}});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return value();
  }
  bool value() { return true; }
  std::vector<Frame> stack_;
};

// tinygltf's messages, one per line with a trailing newline: joined into one line, in words.
std::string one_line(const std::string& text) {
  std::string out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    // nlohmann's exception class ("[json.exception.parse_error.101] ") is no word for a user: dropped.
    for (std::size_t at; (at = line.find("[json.exception.")) != std::string::npos;) {
      const std::size_t end = line.find("] ", at);
      if (end == std::string::npos) break;
      line.erase(at, end + 2 - at);
    }
    if (line.empty()) continue;
    out += (out.empty() ? "" : "; ") + line;
  }
  return out;
}

// tinygltf's warnings without the lines about images it could not load: they are not opened on purpose.
std::string without_image_notes(const std::string& warning, const tinygltf::Model& model) {
  std::string out;
  std::istringstream lines(warning);
  for (std::string line; std::getline(lines, line);) {
    bool image = line.starts_with("Failed to load external 'uri' for image");
    for (const tinygltf::Image& i : model.images)
      image = image || (!i.uri.empty() && line.find("File not found : " + url_decoded(i.uri)) == 0);
    if (!image) out += line + "\n";
  }
  return out;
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
    // The view inside its buffer, the accessor's elements inside its view: every sum and product checked.
    if (!detail::bytes_inside(view.byteOffset, view.byteLength, data.size()))
      fail("buffer view " + std::to_string(accessor_->bufferView) + " reaches beyond its buffer");
    if (!detail::elements_inside(accessor_->byteOffset, accessor_->count, stride_, element, view.byteLength))
      fail("accessor reaches beyond its buffer view");
    base_ = data.data() + view.byteOffset + accessor_->byteOffset;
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

// Appends the primitive's attribute `name`, N components (float, or normalized unsigned byte or short, as glTF
// allows for TEXCOORD_0 and COLOR_0; a colour of three components gets alpha 1), to `out`; returns whether every
// primitive so far had a finite one.
template <std::size_t N>
bool read_unit_attribute(const tinygltf::Model& model, const tinygltf::Primitive& primitive, const char* name,
                         std::size_t count, const std::string& path, const std::string& what, bool so_far,
                         std::vector<std::array<double, N>>& out) {
  const auto found = primitive.attributes.find(name);
  if (!so_far || found == primitive.attributes.end()) return false;
  const AccessorReader values(model, found->second, path, what + " " + name);
  const int components = values.components();
  if ((components != static_cast<int>(N) && !(N == 4 && components == 3)) || values.count() != count) return false;
  const int type = values.component_type();
  const double scale = type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1.0 / 255
                       : type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 1.0 / 65535
                                                                        : 1.0;
  for (std::size_t i = 0; i < count; ++i) {
    std::array<double, N> value;
    value.fill(1);
    for (int k = 0; k < components; ++k) {
      value[static_cast<std::size_t>(k)] = values.get(i, k) * scale;
      if (!std::isfinite(value[static_cast<std::size_t>(k)])) return false;  // not values to carry
    }
    out.push_back(value);
  }
  return true;
}

// Counts the elements a file's accessors make us read against what its size allows: throws beyond it.
using ElementCounter = std::function<void(std::size_t, const std::string&)>;

// A primitive's POSITION (float VEC3, each finite), appended to `out`; returns how many.
std::size_t append_positions(const tinygltf::Model& model, int accessor, const std::string& path,
                             const std::string& what, const ElementCounter& count_elements, std::vector<Vec3d>& out) {
  const AccessorReader positions(model, accessor, path, what + " POSITION");
  count_elements(positions.count(), what + " POSITION");
  if (positions.components() != 3 || positions.component_type() != TINYGLTF_COMPONENT_TYPE_FLOAT)
    positions.fail("POSITION must be float VEC3");
  for (std::size_t i = 0; i < positions.count(); ++i) {
    const Vec3d point{positions.get(i, 0), positions.get(i, 1), positions.get(i, 2)};
    if (!is_finite(point)) positions.fail("vertex " + std::to_string(i) + ": coordinate is not finite");
    out.push_back(point);
  }
  return positions.count();
}

// A primitive's vertex sequence: its indices (unsigned integers, each below `vertex_count`), or every vertex in
// order where it has none.
std::vector<Index> vertex_order(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                                std::size_t vertex_count, const std::string& path, const std::string& what,
                                const ElementCounter& count_elements) {
  std::vector<Index> order;
  if (primitive.indices < 0) {
    for (std::size_t i = 0; i < vertex_count; ++i) order.push_back(static_cast<Index>(i));
    return order;
  }
  const AccessorReader indices(model, primitive.indices, path, what + " indices");
  count_elements(indices.count(), what + " indices");
  const int type = indices.component_type();
  if (indices.components() != 1 ||
      (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
       type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
    indices.fail("indices must be unsigned integer scalars");
  for (std::size_t i = 0; i < indices.count(); ++i) {
    const double index = indices.get(i, 0);
    if (index >= static_cast<double>(vertex_count))
      indices.fail("index " + std::to_string(static_cast<std::uint64_t>(index)) + " out of range (" +
                   std::to_string(vertex_count) + " vertices)");
    order.push_back(static_cast<Index>(index));
  }
  return order;
}

// A POINTS, LINES, LINE_LOOP or LINE_STRIP primitive as points or segments, its positions and colours its own.
GltfLoosePrimitive read_loose_primitive(const tinygltf::Model& model, const tinygltf::Primitive& primitive, int mode,
                                        const std::string& path, const std::string& what,
                                        const ElementCounter& count_elements) {
  GltfLoosePrimitive loose;
  loose.material = primitive.material;
  loose.points = mode == TINYGLTF_MODE_POINTS;
  const auto position = primitive.attributes.find("POSITION");
  if (position == primitive.attributes.end()) throw IoError(path, 0, -1, what + ": no POSITION attribute");
  const std::size_t count = append_positions(model, position->second, path, what, count_elements, loose.positions);
  const std::vector<Index> order = vertex_order(model, primitive, count, path, what, count_elements);
  if (loose.points) {
    loose.vertices = order;
  } else {
    const std::size_t step = mode == TINYGLTF_MODE_LINE ? 2 : 1;  // strips and loops share their vertices
    for (std::size_t i = 0; i + 1 < order.size(); i += step)
      loose.vertices.insert(loose.vertices.end(), {order[i], order[i + 1]});
    if (mode == TINYGLTF_MODE_LINE_LOOP && order.size() > 2)
      loose.vertices.insert(loose.vertices.end(), {order.back(), order.front()});
  }
  if (!read_unit_attribute(model, primitive, "COLOR_0", count, path, what, true, loose.colours)) loose.colours.clear();
  return loose;
}

// The materials as far as other formats can carry them: name, the metallic-roughness factors, emission, base
// colour texture's URI.
void read_materials(const tinygltf::Model& model, GltfDocument& document) {
  for (const tinygltf::Mesh& mesh : model.meshes) document.mesh_names.push_back(mesh.name);
  for (const tinygltf::Material& m : model.materials) {
    Material material;
    material.name = m.name;
    const std::vector<double>& factor = m.pbrMetallicRoughness.baseColorFactor;
    for (std::size_t i = 0; i < 4 && i < factor.size(); ++i) material.base_color[i] = factor[i];
    for (std::size_t i = 0; i < 3 && i < m.emissiveFactor.size(); ++i) material.emissive[i] = m.emissiveFactor[i];
    material.metallic = m.pbrMetallicRoughness.metallicFactor;
    material.roughness = m.pbrMetallicRoughness.roughnessFactor;
    const int texture = m.pbrMetallicRoughness.baseColorTexture.index;
    if (texture >= 0 && static_cast<std::size_t>(texture) < model.textures.size()) {
      const int image = model.textures[static_cast<std::size_t>(texture)].source;
      if (image >= 0 && static_cast<std::size_t>(image) < model.images.size()) {
        const std::string& uri = model.images[static_cast<std::size_t>(image)].uri;
        if (!uri.starts_with("data:")) material.base_color_texture = url_decoded(uri);
      }
    }
    document.materials.push_back(std::move(material));
  }
}

// The model as .gltf or .glb bytes. tinygltf accepts some models on reading that it then writes in a form it
// cannot read back (members of the wrong JSON type, say): the output is read back once, and refused rather
// than written when that fails.
std::string serialize(tinygltf::Model&& model, bool binary) {
  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(keep_image_uri, nullptr);
  std::ostringstream stream;
  bool written = false;
  try {
    written = writer.WriteGltfSceneToStream(&model, stream, !binary, binary);
  } catch (const std::exception& e) {  // nlohmann's, from a string that is not UTF-8, say
    throw GltfWriteError(std::string("tinygltf could not write the model: ") + e.what());
  }
  if (!written) throw GltfWriteError("tinygltf could not write the model");
  model = {};  // before the model read back: not two models held at once (many primitives cost much each)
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

// Every attribute and morph target of a primitive names an accessor that exists and lies inside its buffer
// (the writer copies them at creases): checked here, where the file is named, without reading the data.
void check_attributes(const tinygltf::Model& model, const tinygltf::Primitive& primitive, const std::string& path,
                      const std::string& what) {
  const auto check = [&](const std::string& name, int index) {
    const std::string here = what + " " + name;
    if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size())
      throw IoError(path, 0, -1, here + ": accessor " + std::to_string(index) + " does not exist");
    const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
    const int size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
    const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
    if (size <= 0 || components <= 0) throw IoError(path, 0, -1, here + ": unknown accessor type");
    if (a.bufferView < 0) return;  // all zeros (or sparse): no bytes of its own
    if (static_cast<std::size_t>(a.bufferView) >= model.bufferViews.size())
      throw IoError(path, 0, -1, here + ": buffer view " + std::to_string(a.bufferView) + " does not exist");
    const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
    if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size())
      throw IoError(path, 0, -1, here + ": buffer " + std::to_string(view.buffer) + " does not exist");
    const std::size_t element = static_cast<std::size_t>(size * components);
    const std::size_t stride = view.byteStride ? view.byteStride : element;
    if (!detail::bytes_inside(view.byteOffset, view.byteLength,
                              model.buffers[static_cast<std::size_t>(view.buffer)].data.size()) ||
        !detail::elements_inside(a.byteOffset, a.count, stride, element, view.byteLength))
      throw IoError(path, 0, -1, here + ": accessor reaches beyond its buffer");
  };
  for (const auto& [name, index] : primitive.attributes) check(name, index);
  for (std::size_t t = 0; t < primitive.targets.size(); ++t)
    for (const auto& [name, index] : primitive.targets[t]) check("target " + std::to_string(t) + " " + name, index);
}

// glTF's rule for extensionsRequired: a loader that does not support one must not load the asset. Those
// that change nothing of how the meshes' accessors decode are supported by keeping them as they are
// (materials, texture formats and transforms, lights, instancing, variants, metadata; quantised attributes are
// read or refused one by one). Any other, compressed geometry above all (whose accessors have no data of
// their own), is refused by name.
void check_required_extensions(const std::vector<std::string>& required, const std::string& path) {
  for (const std::string& name : required) {
    const bool kept = name.starts_with("KHR_materials_") || name == "KHR_texture_transform" ||
                      name == "KHR_texture_basisu" || name == "EXT_texture_webp" || name == "EXT_texture_avif" ||
                      name == "KHR_lights_punctual" || name == "KHR_mesh_quantization" ||
                      name == "EXT_mesh_gpu_instancing" || name == "KHR_xmp_json_ld";
    if (kept) continue;
    const bool compressed =
        name == "KHR_draco_mesh_compression" || name == "EXT_meshopt_compression" || name == "KHR_meshopt_compression";
    throw IoError(path, 0, -1,
                  "requires the extension " + name + ", which this reader does not support" +
                      (compressed ? " (compressed geometry: decompress it first, e.g. gltf-transform copy)" : ""));
  }
}

}  // namespace

GltfDocument read_gltf(std::string_view bytes, const std::string& path, bool binary) {
  GltfDocument document;
  document.binary = binary;
  document.model = std::make_shared<GltfModel>();
  tinygltf::Model& model = document.model->model;
  GltfScan scan;
  const std::string_view json = gltf_json(bytes, binary);
  nlohmann::json::sax_parse(json.begin(), json.end(), &scan, nlohmann::json::input_format_t::json, false, true);
  if (scan.too_deep)
    throw IoError(path, 0, -1, "nested deeper than " + std::to_string(detail::json_depth_limit) + " levels");
  // Before tinygltf, which fails on a compressed primitive's accessors with a message about their views.
  check_required_extensions(scan.extensions_required, path);
  std::error_code ec;
  const std::string base_dir = path == "-" ? "." : std::filesystem::path(path).parent_path().string();
  document.directory = base_dir.empty() ? "." : base_dir;
  Confinement confinement;
  confinement.directory =
      std::filesystem::weakly_canonical(std::filesystem::absolute(base_dir.empty() ? "." : base_dir, ec), ec);
  for (const std::string& uri : scan.buffer_uris)
    if (!uri.starts_with("data:"))
      confinement.allowed.push_back(std::filesystem::weakly_canonical(confinement.directory / url_decoded(uri), ec));
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_image, nullptr);
  loader.SetFsCallbacks({confined_exists, unexpanded, confined_read, no_write, &confinement});
  std::string error, warning;
  const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &error, &warning,
                                                       reinterpret_cast<const unsigned char*>(bytes.data()),
                                                       static_cast<unsigned int>(bytes.size()), base_dir)
                         : loader.LoadASCIIFromString(&model, &error, &warning, bytes.data(),
                                                      static_cast<unsigned int>(bytes.size()), base_dir);
  if (!ok) throw IoError(path, 0, -1, "not a readable glTF file: " + one_line(error.empty() ? warning : error));
  if (const std::string rest = one_line(without_image_notes(warning, model)); !rest.empty())
    document.warnings.push_back(" tinygltf: " + rest);
  for (std::size_t b = 0; b < model.buffers.size(); ++b)
    if (model.buffers[b].data.empty())
      throw IoError(path, 0, -1, "buffer " + std::to_string(b) + " is empty (glTF requires byteLength >= 1)");

  PolygonMesh& mesh = document.mesh;
  std::vector<Vec3d> own_normals;
  bool all_have_normals = true;
  std::vector<std::array<double, 2>> own_texcoords;
  bool all_have_texcoords = true;
  std::vector<std::array<double, 4>> own_colours;
  bool all_have_colours = true;
  // Primitives that repeat another's POSITION, indices and mode share its vertices and faces: read once, so
  // a small file cannot make us hold its data thousands of times over. What is read beyond that is bounded
  // by what the file could hold without sharing.
  std::map<std::tuple<int, int, int>, std::size_t> first_reader;
  std::size_t elements = 0;
  const std::size_t element_budget = 8 * bytes.size() + (std::size_t{1} << 20);
  const ElementCounter count_elements = [&](std::size_t n, const std::string& what) {
    elements += n;
    if (elements > element_budget)
      throw IoError(path, 0, -1,
                    what + ": the accessors refer to more data than the file holds (over " +
                        std::to_string(element_budget) + " elements from " + std::to_string(bytes.size()) + " bytes)");
  };
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p) {
      const tinygltf::Primitive& primitive = model.meshes[m].primitives[p];
      const std::string what = "mesh " + std::to_string(m) + " primitive " + std::to_string(p);
      const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
      if (mode > TINYGLTF_MODE_TRIANGLE_FAN) {
        document.warnings.push_back(" " + what + ": mode " + std::to_string(mode) + " is none of glTF's (kept)");
        continue;
      }
      if (mode < TINYGLTF_MODE_TRIANGLES) {
        try {
          GltfLoosePrimitive loose = read_loose_primitive(model, primitive, mode, path, what, count_elements);
          loose.mesh = static_cast<int>(m);
          loose.primitive = static_cast<int>(p);
          loose.first_face = static_cast<Index>(mesh.face_count());
          document.loose.push_back(std::move(loose));
        } catch (const IoError& e) {  // no normals need them: the triangles are still read
          document.warnings.push_back(" " + e.description() + " (points or lines: not read, kept)");
        }
        continue;
      }
      const auto position = primitive.attributes.find("POSITION");
      if (position == primitive.attributes.end()) throw IoError(path, 0, -1, what + ": no POSITION attribute");
      // Used but not required: the accessors are a complete uncompressed copy, which gets the normals; the
      // compressed stream keeps what it had, and a decoder that prefers it shows that.
      if (primitive.extensions.count("KHR_draco_mesh_compression"))
        document.warnings.push_back(" " + what +
                                    ": also Draco-compressed; the new normals go to its uncompressed accessors, "
                                    "not to the compressed stream that Draco decoders read");
      check_attributes(model, primitive, path, what);
      const auto key = std::tuple{position->second, primitive.indices, mode};
      if (const auto seen = first_reader.find(key); seen != first_reader.end()) {
        GltfPrimitive again = document.primitives[seen->second];
        again.mesh = static_cast<int>(m);
        again.primitive = static_cast<int>(p);
        again.material = primitive.material;
        document.primitives.push_back(again);
        all_have_normals = all_have_normals && primitive.attributes.count("NORMAL") > 0;
        continue;
      }
      first_reader.emplace(key, document.primitives.size());
      const auto first = static_cast<Index>(mesh.positions.size());
      const std::size_t count = append_positions(model, position->second, path, what, count_elements, mesh.positions);
      const std::vector<Index> order = vertex_order(model, primitive, count, path, what, count_elements);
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
      document.primitives.push_back({static_cast<int>(m), static_cast<int>(p), first, static_cast<Index>(count),
                                     first_face, static_cast<Index>(mesh.face_count() - first_face),
                                     primitive.material});
      all_have_texcoords =
          read_unit_attribute(model, primitive, "TEXCOORD_0", count, path, what, all_have_texcoords, own_texcoords);
      all_have_colours =
          read_unit_attribute(model, primitive, "COLOR_0", count, path, what, all_have_colours, own_colours);
      const auto normal = primitive.attributes.find("NORMAL");
      if (normal != primitive.attributes.end()) {
        const AccessorReader normals(model, normal->second, path, what + " NORMAL");
        if (normals.components() == 3 && normals.count() == count)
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
  if (all_have_texcoords && own_texcoords.size() == mesh.vertex_count()) document.texcoords = std::move(own_texcoords);
  if (all_have_colours && own_colours.size() == mesh.vertex_count()) document.colours = std::move(own_colours);
  read_materials(model, document);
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

// A copy of accessor `index` whose element i is the old element sources[i]; returns the new accessor. Every
// index and range the file gave is checked again here: the writer trusts nothing the reader did not read.
int copy_elements(tinygltf::Model& model, int index, const std::vector<Index>& sources) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size())
    throw GltfWriteError("glTF: accessor " + std::to_string(index) + " does not exist");
  const tinygltf::Accessor old = model.accessors[static_cast<std::size_t>(index)];
  if (old.sparse.isSparse || old.bufferView < 0)
    throw GltfWriteError("glTF: a sparse accessor (or one without data) cannot be split at creases");
  if (static_cast<std::size_t>(old.bufferView) >= model.bufferViews.size())
    throw GltfWriteError("glTF: accessor " + std::to_string(index) + ": buffer view does not exist");
  const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(old.bufferView)];
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size())
    throw GltfWriteError("glTF: accessor " + std::to_string(index) + ": buffer does not exist");
  const int component_size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(old.componentType));
  const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(old.type));
  if (component_size <= 0 || components <= 0)
    throw GltfWriteError("glTF: accessor " + std::to_string(index) + ": unknown type");
  const auto size = static_cast<std::size_t>(component_size * components);
  const std::size_t stride = view.byteStride ? view.byteStride : size;
  const std::vector<unsigned char>& data = model.buffers[static_cast<std::size_t>(view.buffer)].data;
  if (!detail::bytes_inside(view.byteOffset, view.byteLength, data.size()) ||
      !detail::elements_inside(old.byteOffset, old.count, stride, size, view.byteLength))
    throw GltfWriteError("glTF: accessor " + std::to_string(index) + " reaches beyond its buffer");
  const unsigned char* base = data.data() + view.byteOffset + old.byteOffset;
  std::vector<unsigned char> bytes(sources.size() * size);
  for (std::size_t i = 0; i < sources.size(); ++i) {
    if (sources[i] >= old.count)
      throw GltfWriteError("glTF: accessor " + std::to_string(index) + " is shorter than its primitive's vertex count");
    std::memcpy(bytes.data() + i * size, base + sources[i] * stride, size);
  }
  tinygltf::Accessor copy = old;
  copy.bufferView = append_view(model, bytes, TINYGLTF_TARGET_ARRAY_BUFFER);
  copy.byteOffset = 0;
  copy.count = sources.size();
  model.accessors.push_back(copy);
  return static_cast<int>(model.accessors.size() - 1);
}

// Float VEC3 normals as a new accessor (with the min and max glTF requires of attributes).
// Normals written already, by their bytes: primitives over one POSITION accessor (an exporter's one vertex
// array, split into a primitive per material) share one NORMAL accessor when their normals agree.
using WrittenNormals = std::map<std::string, int>;

// A new accessor of `count` tightly packed elements, its `size` bytes appended to buffer 0.
int add_accessor(tinygltf::Model& model, const void* data, std::size_t size, int target, int component_type, int type,
                 std::size_t count) {
  std::vector<unsigned char> bytes(size);
  if (size) std::memcpy(bytes.data(), data, size);  // memcpy of null is undefined
  tinygltf::Accessor accessor;
  accessor.bufferView = append_view(model, bytes, target);
  accessor.componentType = component_type;
  accessor.type = type;
  accessor.count = count;
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size() - 1);
}

std::vector<std::array<float, 3>> as_floats(const std::vector<Vec3d>& values) {
  std::vector<std::array<float, 3>> floats(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    floats[i] = {static_cast<float>(values[i].x), static_cast<float>(values[i].y), static_cast<float>(values[i].z)};
  return floats;
}

// Float VEC3 values as a new accessor with their bounds (glTF requires them of POSITION).
int vec3_accessor(tinygltf::Model& model, const std::vector<std::array<float, 3>>& values) {
  const int index = add_accessor(model, values.data(), values.size() * 12, TINYGLTF_TARGET_ARRAY_BUFFER,
                                 TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, values.size());
  tinygltf::Accessor& accessor = model.accessors.back();
  for (std::size_t k = 0; k < 3 && !values.empty(); ++k) {
    const auto [low, high] =
        std::minmax_element(values.begin(), values.end(), [k](const auto& a, const auto& b) { return a[k] < b[k]; });
    accessor.minValues.push_back((*low)[k]);
    accessor.maxValues.push_back((*high)[k]);
  }
  return index;
}

// Float VEC3 normals as a new accessor, or the one written before with the same values.
int normal_accessor(tinygltf::Model& model, const std::vector<Vec3d>& values, WrittenNormals& written) {
  const std::vector<std::array<float, 3>> floats = as_floats(values);
  std::string key(reinterpret_cast<const char*>(floats.data()), floats.size() * 12);
  if (const auto same = written.find(key); same != written.end()) return same->second;
  const int index = vec3_accessor(model, floats);
  written.emplace(std::move(key), index);
  return index;
}

// The custom attribute (an underscore: application-specific, glTF 2.0 section 3.7.2.1) of the estimated
// error of each vertex's normal, in degrees.
constexpr const char* normal_error_attribute = "_NORMAL_ERROR";

template <std::size_t N>
int float_accessor(tinygltf::Model& model, const std::vector<std::array<float, N>>& values, int type) {
  return add_accessor(model, values.data(), values.size() * N * 4, TINYGLTF_TARGET_ARRAY_BUFFER,
                      TINYGLTF_COMPONENT_TYPE_FLOAT, type, values.size());
}

// The primitive as an indexed triangle list of `indices` (32-bit, in a new accessor).
void set_indices(tinygltf::Model& model, tinygltf::Primitive& primitive, const std::vector<std::uint32_t>& indices,
                 int mode = TINYGLTF_MODE_TRIANGLES) {
  primitive.indices = add_accessor(model, indices.data(), indices.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER,
                                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, indices.size());
  primitive.mode = mode;
}

// glTF requires unit normals: a zero one (a vertex no face of its primitive uses, or one the policy leaves
// undefined) is written as the file's own normal at that vertex where it had a unit one, else as +z.
Vec3d gltf_normal(Vec3d n, const GltfDocument& document, Index vertex) {
  if (n != Vec3d{}) return n;
  if (vertex < document.normals.size()) {
    const Vec3d own = document.normals[vertex];
    if (std::isfinite(own.x) && std::isfinite(own.y) && std::isfinite(own.z) && std::abs(length(own) - 1) < 1e-3)
      return own;
  }
  return {0, 0, 1};
}

tinygltf::Primitive& primitive_of(tinygltf::Model& model, const GltfPrimitive& p) {
  return model.meshes[static_cast<std::size_t>(p.mesh)].primitives[static_cast<std::size_t>(p.primitive)];
}

// Which of the plain mesh's vertices and faces a primitive draws: primitives the reader found repeating
// another's (read once) have the same, and share what is written for them, not written again (a small file
// of a thousand primitives over one accessor would otherwise grow a thousandfold).
using DrawnRange = std::tuple<Index, Index, Index, Index>;
DrawnRange drawn_range(const GltfPrimitive& p) {
  return {p.first_vertex, p.vertex_count, p.first_face, p.face_count};
}

// What split primitives over the same vertices share, so that they still repeat each other afterwards: the
// same copies, normals and index list.
struct SplitShare {
  std::map<std::pair<int, DrawnRange>, int> copies;  // (accessor, range) -> its copy
  struct Made {
    std::vector<Index> sources;   // per output vertex: the primitive's vertex it copies
    int normal, indices, errors;  // accessors (errors: -1 for none)
  };
  std::map<DrawnRange, Made> made;
};

// Per-corner normals: each primitive keeps its vertices (in their order, with the normal of their first
// corner's fan) and gains a copy for each further fan, attributes and morph targets copied.
void split_primitive(tinygltf::Model& model, const GltfDocument& document, const GltfPrimitive& p,
                     const VertexSplit& split, const NormalsAttribute& normals, std::span<const float> normal_errors,
                     std::vector<Index>& local, SplitShare& share) {
  tinygltf::Primitive& primitive = primitive_of(model, p);
  const auto copy = [&](int& accessor, const std::vector<Index>& sources) {
    const auto [it, added] = share.copies.try_emplace({accessor, drawn_range(p)}, -1);
    if (added) it->second = copy_elements(model, accessor, sources);
    accessor = it->second;
  };
  if (const auto made = share.made.find(drawn_range(p)); made != share.made.end()) {
    for (auto& [name, accessor] : primitive.attributes)
      if (name != "NORMAL" && !(name == normal_error_attribute && !normal_errors.empty()))
        copy(accessor, made->second.sources);
    for (auto& target : primitive.targets)
      for (auto& [name, accessor] : target) copy(accessor, made->second.sources);
    primitive.attributes["NORMAL"] = made->second.normal;
    if (made->second.errors >= 0) primitive.attributes[normal_error_attribute] = made->second.errors;
    primitive.indices = made->second.indices;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    return;
  }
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

  for (auto& [name, accessor] : primitive.attributes)
    if (name != "NORMAL" && !(name == normal_error_attribute && !normal_errors.empty()))  // a file's own: copied
      copy(accessor, sources);
  for (auto& target : primitive.targets)
    for (auto& [name, accessor] : target) copy(accessor, sources);
  int errors = -1;
  if (!normal_errors.empty()) {
    std::vector<std::array<float, 1>> values(sources.size());
    for (std::size_t i = 0; i < sources.size(); ++i) values[i] = {normal_errors[p.first_vertex + sources[i]]};
    primitive.attributes[normal_error_attribute] = errors = float_accessor(model, values, TINYGLTF_TYPE_SCALAR);
  }
  std::vector<Vec3d> values(outputs.size());
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const Index n = split.normal[outputs[i]];
    const Vec3d value = n < normals.values.size() ? normals.values[n] : Vec3d{};  // a vertex no corner uses
    values[i] = gltf_normal(value, document, p.first_vertex + sources[i]);
  }
  WrittenNormals none;  // split primitives' vertices differ: nothing to share
  primitive.attributes["NORMAL"] = normal_accessor(model, values, none);
  set_indices(model, primitive, indices);
  share.made[drawn_range(p)] = {std::move(sources), primitive.attributes["NORMAL"], primitive.indices, errors};
}

// Per-vertex normals: each primitive's NORMAL a new accessor of its vertices' normals; its faces rewritten as a
// triangle list when they were reoriented.
void set_vertex_normals(tinygltf::Model& model, const GltfDocument& document, const NormalsAttribute& normals,
                        std::span<const float> normal_errors) {
  WrittenNormals written;
  std::map<DrawnRange, const tinygltf::Primitive*> made;
  for (const GltfPrimitive& p : document.primitives) {
    tinygltf::Primitive& primitive = primitive_of(model, p);
    const auto [same, first] = made.try_emplace(drawn_range(p), &primitive);
    if (!first) {
      primitive.attributes["NORMAL"] = same->second->attributes.at("NORMAL");
      if (!normal_errors.empty())
        primitive.attributes[normal_error_attribute] = same->second->attributes.at(normal_error_attribute);
      if (document.faces_rewritten) {
        primitive.indices = same->second->indices;
        primitive.mode = same->second->mode;
      }
      continue;
    }
    std::vector<Vec3d> values(p.vertex_count);
    for (Index v = 0; v < p.vertex_count; ++v)
      values[v] = gltf_normal(normals.values[p.first_vertex + v], document, p.first_vertex + v);
    primitive.attributes["NORMAL"] = normal_accessor(model, values, written);
    if (!normal_errors.empty()) {
      std::vector<std::array<float, 1>> errors(p.vertex_count);
      for (Index v = 0; v < p.vertex_count; ++v) errors[v] = {normal_errors[p.first_vertex + v]};
      primitive.attributes[normal_error_attribute] = float_accessor(model, errors, TINYGLTF_TYPE_SCALAR);
    }
    if (document.faces_rewritten) {
      const PolygonMesh& mesh = document.mesh;
      std::vector<std::uint32_t> indices;
      for (Index c = mesh.face_offsets[p.first_face]; c < mesh.face_offsets[p.first_face + p.face_count]; ++c)
        indices.push_back(mesh.face_indices[c] - p.first_vertex);
      set_indices(model, primitive, indices);
    }
  }
}

// Extensions known to refer to no accessor, buffer view or buffer (materials, lights, texture transforms and
// formats, quantisation): with any other in use, every accessor and view is kept as it is.
bool safe_to_compact(const tinygltf::Model& model) {
  for (const std::string& name : model.extensionsUsed) {
    const bool safe = name.starts_with("KHR_materials_") || name == "KHR_texture_transform" ||
                      name == "KHR_lights_punctual" || name == "KHR_mesh_quantization" ||
                      name == "KHR_texture_basisu" || name == "EXT_texture_webp";
    if (!safe) return false;
  }
  return true;
}

// New indices for the used elements (-1 for the others), and how many there are.
std::vector<int> renumbering(const std::vector<char>& used) {
  std::vector<int> index(used.size(), -1);
  int next = 0;
  for (std::size_t i = 0; i < used.size(); ++i)
    if (used[i]) index[i] = next++;
  return index;
}

template <class T>
void keep_used(std::vector<T>& elements, const std::vector<char>& used) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < elements.size(); ++i)
    if (used[i]) {
      if (kept != i) elements[kept] = std::move(elements[i]);  // never onto itself: a self-move empties it
      ++kept;
    }
  elements.resize(kept);
}

// Drops the accessors nothing refers to (a replaced NORMAL, every attribute a crease split copied) and the
// buffer views only they used, renumbering the references. Buffers' bytes follow in lay_out_buffers.
void remove_unreferenced(tinygltf::Model& model) {
  if (!safe_to_compact(model)) return;
  std::vector<char> accessor_used(model.accessors.size(), 0);
  const auto use = [&](int a) {
    if (a >= 0 && static_cast<std::size_t>(a) < accessor_used.size()) accessor_used[static_cast<std::size_t>(a)] = 1;
  };
  for (const tinygltf::Mesh& mesh : model.meshes)
    for (const tinygltf::Primitive& primitive : mesh.primitives) {
      use(primitive.indices);
      for (const auto& [name, a] : primitive.attributes) use(a);
      for (const auto& target : primitive.targets)
        for (const auto& [name, a] : target) use(a);
    }
  for (const tinygltf::Skin& skin : model.skins) use(skin.inverseBindMatrices);
  for (const tinygltf::Animation& animation : model.animations)
    for (const tinygltf::AnimationSampler& sampler : animation.samplers) {
      use(sampler.input);
      use(sampler.output);
    }
  std::vector<char> view_used(model.bufferViews.size(), 0);
  const auto use_view = [&](int v) {
    if (v >= 0 && static_cast<std::size_t>(v) < view_used.size()) view_used[static_cast<std::size_t>(v)] = 1;
  };
  for (std::size_t a = 0; a < model.accessors.size(); ++a)
    if (accessor_used[a]) {
      const tinygltf::Accessor& accessor = model.accessors[a];
      use_view(accessor.bufferView);
      if (accessor.sparse.isSparse) {  // otherwise its views are tinygltf's defaults, not references
        use_view(accessor.sparse.indices.bufferView);
        use_view(accessor.sparse.values.bufferView);
      }
    }
  for (const tinygltf::Image& image : model.images) use_view(image.bufferView);

  const std::vector<int> accessor_index = renumbering(accessor_used);
  const std::vector<int> view_index = renumbering(view_used);
  const auto accessor = [&](int& a) {
    if (a >= 0 && static_cast<std::size_t>(a) < accessor_index.size()) a = accessor_index[static_cast<std::size_t>(a)];
  };
  const auto view = [&](int& v) {
    if (v >= 0 && static_cast<std::size_t>(v) < view_index.size()) v = view_index[static_cast<std::size_t>(v)];
  };
  for (tinygltf::Mesh& mesh : model.meshes)
    for (tinygltf::Primitive& primitive : mesh.primitives) {
      accessor(primitive.indices);
      for (auto& [name, a] : primitive.attributes) accessor(a);
      for (auto& target : primitive.targets)
        for (auto& [name, a] : target) accessor(a);
    }
  for (tinygltf::Skin& skin : model.skins) accessor(skin.inverseBindMatrices);
  for (tinygltf::Animation& animation : model.animations)
    for (tinygltf::AnimationSampler& sampler : animation.samplers) {
      accessor(sampler.input);
      accessor(sampler.output);
    }
  keep_used(model.accessors, accessor_used);
  for (tinygltf::Accessor& a : model.accessors) {
    view(a.bufferView);
    if (a.sparse.isSparse) {
      view(a.sparse.indices.bufferView);
      view(a.sparse.values.bufferView);
    }
  }
  for (tinygltf::Image& image : model.images) view(image.bufferView);
  keep_used(model.bufferViews, view_used);
}

// Each buffer rebuilt from the bytes its views cover, in view order, each view at an offset with the same
// remainder mod 4 as before (so every accessor stays aligned to its components); bytes no view covers are
// dropped. For .glb, every buffer goes into buffer 0, the BIN chunk (an external or data-URI buffer included:
// a GLB carries its data inside). Without safe_to_compact, buffers are only merged for .glb.
void lay_out_buffers(tinygltf::Model& model, bool binary) {
  if (model.buffers.empty()) return;
  const bool compact = safe_to_compact(model);
  if (!compact && !binary) return;
  const std::size_t buffer_count = binary ? 1 : model.buffers.size();
  std::vector<std::vector<unsigned char>> data(buffer_count);
  std::vector<std::size_t> base(model.buffers.size(), 0);  // without compacting: where each old buffer starts
  if (!compact)
    for (std::size_t b = 0; b < model.buffers.size(); ++b) {
      std::vector<unsigned char>& target = data[0];
      target.resize((target.size() + 3) / 4 * 4);
      base[b] = target.size();
      target.insert(target.end(), model.buffers[b].data.begin(), model.buffers[b].data.end());
    }
  for (tinygltf::BufferView& view : model.bufferViews) {
    const auto b = static_cast<std::size_t>(view.buffer);
    if (view.buffer < 0 || b >= model.buffers.size()) continue;  // refused on reading
    const std::size_t target_buffer = binary ? 0 : b;
    if (compact) {
      const std::vector<unsigned char>& source = model.buffers[b].data;
      if (!detail::bytes_inside(view.byteOffset, view.byteLength, source.size()))
        throw GltfWriteError("glTF: buffer view reaches beyond its buffer");
      std::vector<unsigned char>& target = data[target_buffer];
      std::size_t offset = (target.size() + 3) / 4 * 4 + view.byteOffset % 4;
      target.resize(offset);
      target.insert(target.end(), source.begin() + static_cast<std::ptrdiff_t>(view.byteOffset),
                    source.begin() + static_cast<std::ptrdiff_t>(view.byteOffset + view.byteLength));
      view.byteOffset = offset;
    } else {
      view.byteOffset += base[b];
    }
    view.buffer = static_cast<int>(target_buffer);
  }
  if (binary) {
    tinygltf::Buffer merged;
    merged.name = model.buffers[0].name;
    model.buffers = {merged};
  }
  for (std::size_t b = 0; b < buffer_count; ++b) {
    model.buffers[b].data = std::move(data[b]);
    model.buffers[b].uri.clear();  // written into the file: the BIN chunk, or a data URI in a .gltf
    if (model.buffers[b].data.empty()) model.buffers[b].data.resize(4);  // glTF requires byteLength >= 1
  }
}

// A relative image URI names a file beside the input: made relative to the output's folder so that it still
// names that file (data: URIs and absolute ones are left as they are).
void rebase_image_uris(tinygltf::Model& model, const std::string& from, const std::string& to) {
  for (tinygltf::Image& image : model.images) {
    if (image.uri.empty() || image.uri.starts_with("data:") || image.uri.find("://") != std::string::npos) continue;
    const std::string file = url_decoded(image.uri);
    const std::string rebased = detail::rebased_reference(file, from, to);
    if (rebased != file) image.uri = url_encoded(rebased);
  }
}

}  // namespace

std::string gltf_features_lost(const GltfDocument& document) {
  const tinygltf::Model& model = document.model->model;
  std::vector<std::string> lacking;
  const auto has = [&](bool present, const char* what) {
    if (present) lacking.emplace_back(what);
  };
  has(std::any_of(model.nodes.begin(), model.nodes.end(),
                  [](const tinygltf::Node& n) {
                    return !n.translation.empty() || !n.rotation.empty() || !n.scale.empty() || !n.matrix.empty();
                  }),
      "node transforms (positions are written in each mesh's own space)");
  bool colours = false, more_texcoords = false, targets = false;
  std::size_t points_or_lines = 0;
  for (const tinygltf::Mesh& mesh : model.meshes)
    for (const tinygltf::Primitive& p : mesh.primitives) {
      colours = colours || p.attributes.count("COLOR_0");
      more_texcoords = more_texcoords || p.attributes.count("TEXCOORD_1");
      targets = targets || !p.targets.empty();
      const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
      points_or_lines += mode < TINYGLTF_MODE_TRIANGLES;
    }
  has(colours && document.colours.empty(), "vertex colours (not every primitive has finite ones)");
  has(more_texcoords, "texture coordinate sets after the first");
  has(document.texcoords.empty() && !document.primitives.empty() &&
          std::any_of(model.meshes.begin(), model.meshes.end(),
                      [](const tinygltf::Mesh& m) {
                        return std::any_of(m.primitives.begin(), m.primitives.end(), [](const tinygltf::Primitive& p) {
                          return p.attributes.count("TEXCOORD_0");
                        });
                      }),
      "texture coordinates (not every primitive has finite ones)");
  has(targets, "morph targets");
  has(points_or_lines > document.loose.size(), "points and lines not read (see the warnings)");
  has(!model.skins.empty(), "skins");
  has(!model.animations.empty(), "animations");
  has(!model.cameras.empty(), "cameras");
  has(std::any_of(model.materials.begin(), model.materials.end(),
                  [](const tinygltf::Material& m) {
                    return m.normalTexture.index >= 0 || m.occlusionTexture.index >= 0 ||
                           m.emissiveTexture.index >= 0 || m.pbrMetallicRoughness.metallicRoughnessTexture.index >= 0;
                  }),
      "textures other than base colour");
  std::string text;
  for (const std::string& what : lacking) text += (text.empty() ? "" : ", ") + what;
  return text;
}

void write_gltf(const GltfDocument& document, const NormalsAttribute& normals, const GltfWriteOptions& options,
                std::string& out) {
  if (!normals.per_corner() && normals.values.size() != document.mesh.vertex_count())
    throw std::invalid_argument("write_gltf: one normal per vertex expected");
  if (!options.normal_errors.empty() && options.normal_errors.size() != document.mesh.vertex_count())
    throw std::invalid_argument("write_gltf: one normal error per vertex expected");
  tinygltf::Model model = document.model->model;  // a copy: the document stays as read
  if (normals.per_corner()) {
    const VertexSplit split = split_vertices_by_corner_normals(document.mesh, normals.corner_values);
    std::vector<Index> local(split.source_vertex.size(), ~Index(0));
    SplitShare share;
    for (const GltfPrimitive& p : document.primitives)
      split_primitive(model, document, p, split, normals, options.normal_errors, local, share);
  } else {
    set_vertex_normals(model, document, normals, options.normal_errors);
  }
  remove_unreferenced(model);
  lay_out_buffers(model, options.binary);
  rebase_image_uris(model, document.directory, options.target_directory);
  out += serialize(std::move(model), options.binary);
}

namespace {

// `text` with every byte that is not part of a well-formed UTF-8 sequence replaced by U+FFFD.
std::string valid_utf8(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(i);
    const std::size_t length = lead < 0x80           ? 1
                               : (lead >> 5) == 0x6  ? 2
                               : (lead >> 4) == 0xE  ? 3
                               : (lead >> 3) == 0x1E ? 4
                                                     : 0;
    bool ok = length > 0 && i + length <= text.size() && !(length == 2 && lead < 0xC2);
    for (std::size_t k = 1; ok && k < length; ++k) ok = (byte(i + k) & 0xC0) == 0x80;
    if (ok && length == 3) {
      const unsigned second = byte(i + 1);
      ok = !(lead == 0xE0 && second < 0xA0) && !(lead == 0xED && second >= 0xA0);  // overlong, surrogates
    }
    if (ok && length == 4) {
      const unsigned second = byte(i + 1);
      ok = lead <= 0xF4 && !(lead == 0xF0 && second < 0x90) && !(lead == 0xF4 && second >= 0x90);
    }
    if (ok) {
      out.append(text, i, length);
      i += length;
    } else {
      out += "\xEF\xBF\xBD";
      ++i;
    }
  }
  return out;
}

// One primitive's vertices: a vertex per distinct (position, normal, texcoord, colour) of its corners.
struct NewPrimitive {
  std::vector<Vec3d> positions, normals;
  std::vector<std::array<float, 1>> errors;  // _NORMAL_ERROR, when asked for
  std::vector<std::array<float, 2>> texcoords;
  std::vector<std::array<float, 4>> colors;
  std::vector<std::uint32_t> indices;
  std::map<std::tuple<Index, Index, std::array<float, 2>, std::array<float, 4>>, std::uint32_t> seen;
};

void add_corner(NewPrimitive& p, const PolygonMesh& mesh, const NormalsAttribute& normals,
                const MeshAttributes& attributes, std::span<const float> normal_errors, Index c) {
  const Index v = mesh.face_indices[c];
  const bool has_normals = normals.per_corner() || !normals.values.empty();
  const Index n = normals.per_corner() ? normals.corner_values[c] : v;
  const std::array<float, 2> uv = attributes.texcoords.empty() ? std::array<float, 2>{} : attributes.texcoords[c];
  const std::array<float, 4> colour = attributes.colors.empty() ? std::array<float, 4>{} : attributes.colors[c];
  const auto [it, added] = p.seen.try_emplace({v, n, uv, colour}, static_cast<std::uint32_t>(p.positions.size()));
  if (added) {
    p.positions.push_back(mesh.positions[v]);
    if (has_normals) {
      const Vec3d value = normals.values[n];
      p.normals.push_back(value == Vec3d{} ? Vec3d{0, 0, 1} : value);  // glTF requires unit normals
    }
    if (!normal_errors.empty()) p.errors.push_back({normal_errors[v]});
    if (!attributes.texcoords.empty()) p.texcoords.push_back({uv[0], 1 - uv[1]});  // glTF's v runs downwards
    if (!attributes.colors.empty()) p.colors.push_back(colour);
  }
  p.indices.push_back(it->second);
}

// Entry i of a loose element's vertices: no normal (glTF's lines and points need none) and no texcoord.
void add_loose_vertex(NewPrimitive& p, const PolygonMesh& mesh, const LooseElements& elements, std::size_t i) {
  const Index v = elements.vertices[i];
  const std::array<float, 4> colour = elements.colors.empty() ? std::array<float, 4>{} : elements.colors[i];
  // A primitive of loose elements only: a vertex per (position, colour).
  const auto [it, added] =
      p.seen.try_emplace({v, Index{0}, std::array<float, 2>{}, colour}, static_cast<std::uint32_t>(p.positions.size()));
  if (added) {
    p.positions.push_back(mesh.positions[v]);
    if (!elements.colors.empty()) p.colors.push_back(colour);
  }
  p.indices.push_back(it->second);
}

// What a primitive of a new glTF draws; in this order within an object and material.
enum class ElementKind : std::uint8_t { triangles, segments, points };

// The primitive an element goes to: a glTF mesh per object, a primitive per material and kind of element in it.
using PrimitiveKey = std::tuple<std::uint32_t, std::uint32_t, ElementKind>;

std::uint32_t value_or_zero(const std::vector<std::uint32_t>& per_element, std::size_t e) {
  return per_element.empty() ? 0 : per_element[e];
}

// Calls visit(key, e) for each face e of a mesh of `faces`, then each segment and each point e of `attributes`.
template <class Visit>
void for_each_element(const MeshAttributes& attributes, std::size_t faces, Visit visit) {
  for (std::size_t f = 0; f < faces; ++f)
    visit(PrimitiveKey{value_or_zero(attributes.face_objects, f), value_or_zero(attributes.face_materials, f),
                       ElementKind::triangles},
          f);
  for (const auto& [elements, kind, size] : {std::tuple{&attributes.segments, ElementKind::segments, 2},
                                             std::tuple{&attributes.points, ElementKind::points, 1}})
    for (std::size_t e = 0; e * size < elements->vertices.size(); ++e)
      visit(PrimitiveKey{value_or_zero(elements->objects, e), value_or_zero(elements->materials, e), kind}, e);
}

// Every primitive of a new glTF with its vertices, in (object, material, kind) order.
std::map<PrimitiveKey, NewPrimitive> new_primitives(const PolygonMesh& mesh, const NormalsAttribute& normals,
                                                    const MeshAttributes& attributes,
                                                    std::span<const float> normal_errors) {
  std::map<PrimitiveKey, NewPrimitive> primitives;
  for_each_element(attributes, mesh.face_count(), [&](const PrimitiveKey& key, std::size_t e) {
    NewPrimitive& p = primitives[key];
    const ElementKind kind = std::get<ElementKind>(key);
    if (kind == ElementKind::triangles) {
      const Index first = mesh.face_offsets[e];
      for (Index k = first + 1; k + 1 < mesh.face_offsets[e + 1]; ++k)
        for (const Index c : {first, k, k + 1}) add_corner(p, mesh, normals, attributes, normal_errors, c);
      return;
    }
    const std::size_t size = kind == ElementKind::segments ? 2 : 1;
    for (std::size_t i = e * size; i < (e + 1) * size; ++i)
      add_loose_vertex(p, mesh, kind == ElementKind::segments ? attributes.segments : attributes.points, i);
  });
  return primitives;
}

int position_accessor(tinygltf::Model& model, const std::vector<Vec3d>& positions) {
  const std::vector<std::array<float, 3>> floats = as_floats(positions);
  for (std::size_t i = 0; i < floats.size(); ++i) {
    if (std::isfinite(floats[i][0]) && std::isfinite(floats[i][1]) && std::isfinite(floats[i][2])) continue;
    std::string where;
    for (const double x : {positions[i].x, positions[i].y, positions[i].z}) {
      where += where.empty() ? "(" : ", ";
      append_number(where, x);
    }
    throw GltfWriteError("glTF stores positions as floats: a vertex at " + where + ") is beyond their range");
  }
  if (!float_holds(bounding_box(positions)))
    throw GltfWriteError(
        "glTF stores positions as floats: this mesh is smaller than they can hold (about 1e-31 "
        "across): rescale it");
  return vec3_accessor(model, floats);
}

// `m` as a glTF material of `model`: its factors, and its base colour texture (an image by URI, one per path).
int add_material(tinygltf::Model& model, const Material& m, std::map<std::string, int>& textures) {
  tinygltf::Material material;
  material.name = valid_utf8(m.name);  // JSON text: an OBJ's bytes may not be
  material.pbrMetallicRoughness.baseColorFactor.assign(m.base_color.begin(), m.base_color.end());
  material.pbrMetallicRoughness.metallicFactor = m.metallic;
  material.pbrMetallicRoughness.roughnessFactor = m.roughness;
  material.emissiveFactor.assign(m.emissive.begin(), m.emissive.end());
  if (m.base_color[3] < 1) material.alphaMode = "BLEND";
  if (!m.base_color_texture.empty()) {
    const auto [it, added] = textures.try_emplace(m.base_color_texture, static_cast<int>(model.textures.size()));
    if (added) {
      tinygltf::Image image;
      image.uri = url_encoded(m.base_color_texture);
      image.mimeType = gltf_image_mime_type(m.base_color_texture);
      tinygltf::Texture texture;
      texture.source = static_cast<int>(model.images.size());
      model.images.push_back(image);
      model.textures.push_back(texture);
    }
    material.pbrMetallicRoughness.baseColorTexture.index = it->second;
  }
  model.materials.push_back(material);
  return static_cast<int>(model.materials.size()) - 1;
}

}  // namespace

std::size_t new_gltf_primitive_count(const MeshAttributes& attributes, std::size_t face_count) {
  std::set<PrimitiveKey> keys;
  std::optional<PrimitiveKey> last;
  for_each_element(attributes, face_count, [&](const PrimitiveKey& key, std::size_t) {
    if (key != last) keys.insert(key);  // elements come in runs: one look-up a run
    last = key;
  });
  return keys.size();
}

std::string gltf_image_mime_type(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension == ".png" ? "image/png" : extension == ".jpg" || extension == ".jpeg" ? "image/jpeg" : "";
}

void write_new_gltf(const PolygonMesh& mesh, const NormalsAttribute& normals, const MeshAttributes& attributes,
                    bool binary, std::string& out, std::span<const float> normal_errors) {
  if (!normal_errors.empty() && normal_errors.size() != mesh.vertex_count())
    throw std::invalid_argument("write_new_gltf: one normal error per vertex expected");
  std::map<PrimitiveKey, NewPrimitive> primitives = new_primitives(mesh, normals, attributes, normal_errors);
  if (primitives.size() > max_new_gltf_primitives)
    throw GltfWriteError("a new glTF holds at most " + std::to_string(max_new_gltf_primitives) +
                         " primitives (one per object, material and kind of element): this mesh needs " +
                         std::to_string(primitives.size()) + " for its materials (an OBJ output keeps them)");
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "normals";
  std::map<std::string, int> textures;     // by path
  std::map<std::uint32_t, int> materials;  // glTF material of each of `attributes.materials` used
  tinygltf::Scene scene;
  std::optional<std::uint32_t> current;  // the object whose mesh is last in model.meshes
  for (auto& [key, p] : primitives) {
    const auto [object, group, kind] = key;
    if (current != object) {
      current = object;
      tinygltf::Mesh gltf_mesh;
      if (object < attributes.object_names.size()) gltf_mesh.name = valid_utf8(attributes.object_names[object]);
      tinygltf::Node node;
      node.name = gltf_mesh.name;
      node.mesh = static_cast<int>(model.meshes.size());
      scene.nodes.push_back(static_cast<int>(model.nodes.size()));
      model.meshes.push_back(gltf_mesh);
      model.nodes.push_back(node);
    }
    tinygltf::Primitive primitive;
    primitive.attributes["POSITION"] = position_accessor(model, p.positions);
    WrittenNormals written;
    if (!p.normals.empty()) primitive.attributes["NORMAL"] = normal_accessor(model, p.normals, written);
    if (!p.errors.empty())
      primitive.attributes[normal_error_attribute] = float_accessor(model, p.errors, TINYGLTF_TYPE_SCALAR);
    if (!p.texcoords.empty())
      primitive.attributes["TEXCOORD_0"] = float_accessor(model, p.texcoords, TINYGLTF_TYPE_VEC2);
    if (!p.colors.empty()) primitive.attributes["COLOR_0"] = float_accessor(model, p.colors, TINYGLTF_TYPE_VEC4);
    set_indices(model, primitive, p.indices,
                kind == ElementKind::triangles  ? TINYGLTF_MODE_TRIANGLES
                : kind == ElementKind::segments ? TINYGLTF_MODE_LINE
                                                : TINYGLTF_MODE_POINTS);
    if (group < attributes.materials.size()) {
      const auto [it, added] = materials.try_emplace(group, static_cast<int>(model.materials.size()));
      if (added) add_material(model, attributes.materials[group], textures);
      primitive.material = it->second;
    }
    model.meshes.back().primitives.push_back(primitive);
  }
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  out += serialize(std::move(model), binary);
}

}  // namespace normals::io
