// glTF loading on tinygltf (the Debian .so carries the implementation: never define
// TINYGLTF_IMPLEMENTATION here). tinygltf parses JSON and reads buffers and images; every accessor
// is validated and decoded here, so that a bad file is an Error naming its element, never a crash.
#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/geometry/subdivision.h>
#include <mesotile/geometry/tangents.h>
#include <mesotile/scene/gltf.h>

#include <tiny_gltf.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

namespace mesotile::scene {

namespace {

namespace fs = std::filesystem;

template <typename... Args>
std::string cat(const Args&... args) {
  std::ostringstream out;
  (out << ... << args);
  return out.str();
}

// Limits on what a file can make the loader allocate (docs/ERRORS.md, "Limits"). Sizes read from
// a file are checked against them, and against the bytes actually there, before any allocation.
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t(2) << 30;  // a .gltf, .glb, .bin or image file
constexpr int kMaxImageSide = 16384;                                // GL_MAX_TEXTURE_SIZE on llvmpipe
constexpr std::uint64_t kMaxImagePixels = std::uint64_t(8192) * 8192;
constexpr int kMaxNodeDepth = 1024;                                 // recursion of the node hierarchy

// A JSON number as a float: out-of-range values become +-infinity instead of undefined behaviour.
float to_float(double v) {
  if (v > double(std::numeric_limits<float>::max())) return std::numeric_limits<float>::infinity();
  if (v < -double(std::numeric_limits<float>::max())) return -std::numeric_limits<float>::infinity();
  return float(v);
}
// A JSON number as an index: -1 when it is not a small non-negative integer.
int to_index(double v) { return v >= 0.0 && v < 2147483647.0 ? int(v) : -1; }

struct Context {
  const tinygltf::Model& model;
  std::string file;

  [[noreturn]] void invalid(const std::string& element, const std::string& message, const std::string& expected = {}) const {
    throw Error(ErrorId::GltfInvalid, file, cat(element, ": ", message), expected);
  }
};

int components_of(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

int component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;  // INT and DOUBLE are not allowed in glTF 2.0 accessors
  }
}

// One component as a double; normalized integers map to [0, 1] / [-1, 1] as the spec says.
double read_component(const std::uint8_t* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(double(v) / 127.0, -1.0) : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? double(*p) / 255.0 : double(*p);
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(double(v) / 32767.0, -1.0) : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? double(v) / 65535.0 : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return double(v);
    }
    default: return 0.0;
  }
}

// The bytes of a buffer view range, checked against the view and the buffer.
const std::uint8_t* view_data(const Context& ctx, int view_index, std::size_t offset, std::size_t stride,
                              std::size_t count, std::size_t element_size, const std::string& element) {
  const auto& model = ctx.model;
  if (view_index < 0 || std::size_t(view_index) >= model.bufferViews.size())
    ctx.invalid(element, cat("bufferView ", view_index, " does not exist (the file has ", model.bufferViews.size(), ")"));
  const tinygltf::BufferView& view = model.bufferViews[std::size_t(view_index)];
  if (view.buffer < 0 || std::size_t(view.buffer) >= model.buffers.size())
    ctx.invalid(element, cat("bufferViews[", view_index, "].buffer ", view.buffer, " does not exist"));
  const tinygltf::Buffer& buffer = model.buffers[std::size_t(view.buffer)];
  // Written so that no sum or product can wrap around: sizes come from the file.
  if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset)
    ctx.invalid(element, cat("bufferViews[", view_index, "] spans bytes ", view.byteOffset, "..+", view.byteLength,
                             " but buffers[", view.buffer, "] has ", buffer.data.size(), " bytes"));
  const std::size_t limit = view.byteLength;
  const bool fits = count == 0 || (offset <= limit && element_size <= limit - offset &&
                                   (count - 1) <= (limit - offset - element_size) / std::max<std::size_t>(stride, 1));
  if (!fits) {
    const double needed = double(offset) + double(stride) * double(count - 1) + double(element_size);
    ctx.invalid(element, cat("reads ", needed, " bytes of bufferViews[", view_index, "], which has ", view.byteLength),
                "accessor byteOffset + stride * (count - 1) + element size <= bufferView byteLength");
  }
  return buffer.data.data() + view.byteOffset + offset;
}

// Decodes accessor `index` into count x n doubles (n = components of its type), sparse included.
std::vector<double> read_accessor(const Context& ctx, int index, const std::string& element, int& n_out,
                                  const std::set<int>& allowed_types, bool allow_non_normalized_int = true) {
  const auto& model = ctx.model;
  if (index < 0 || std::size_t(index) >= model.accessors.size())
    ctx.invalid(element, cat("accessor ", index, " does not exist (the file has ", model.accessors.size(), ")"));
  const std::string name = cat(element, " (accessors[", index, "])");
  const tinygltf::Accessor& a = model.accessors[std::size_t(index)];
  const int n = components_of(a.type);
  const int size = component_size(a.componentType);
  if (n == 0 || size == 0) ctx.invalid(name, cat("component type ", a.componentType, " / type ", a.type, " is not a glTF 2.0 accessor type"));
  if (!allowed_types.count(a.type)) ctx.invalid(name, cat("has ", n, " components per element, which this attribute does not allow"));
  (void)allow_non_normalized_int;
  n_out = n;
  // Every check that bounds the allocation comes first: a view's elements must lie in its
  // buffer's bytes, and an accessor without a view (zeros, maybe sparse) may not hold more
  // elements than the file has buffer bytes (at least 1 Mi), so that a count of 10^12 is refused.
  const std::uint8_t* data = nullptr;
  const std::size_t element_size = std::size_t(n * size);
  std::size_t stride = element_size;
  if (a.bufferView >= 0) {
    if (std::size_t(a.bufferView) < model.bufferViews.size() && model.bufferViews[std::size_t(a.bufferView)].byteStride)
      stride = model.bufferViews[std::size_t(a.bufferView)].byteStride;
    data = view_data(ctx, a.bufferView, a.byteOffset, stride, a.count, element_size, name);
  } else {
    std::size_t buffer_bytes = 0;
    for (const auto& b : model.buffers) buffer_bytes += b.data.size();
    if (a.count > std::max<std::size_t>(buffer_bytes, std::size_t(1) << 20))
      ctx.invalid(name, cat("has no bufferView and ", a.count, " elements, more than the file's ", buffer_bytes, " buffer bytes"),
                  "an accessor count the file's buffers can back");
  }
  if (a.sparse.isSparse && (a.sparse.count < 0 || std::size_t(a.sparse.count) > a.count))
    ctx.invalid(name + ".sparse", cat("count ", a.sparse.count, " is not in [0, accessor count ", a.count, "]"));
  std::vector<double> out(a.count * std::size_t(n), 0.0);
  if (data) {
    for (std::size_t i = 0; i < a.count; ++i)
      for (int c = 0; c < n; ++c)
        out[i * std::size_t(n) + std::size_t(c)] = read_component(data + i * stride + std::size_t(c * size), a.componentType, a.normalized);
  }
  if (a.sparse.isSparse) {
    const auto count = std::size_t(a.sparse.count);
    const int index_type = a.sparse.indices.componentType;
    const int index_size = component_size(index_type);
    if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      ctx.invalid(name + ".sparse.indices", cat("component type ", index_type, " is not an index type"),
                  "UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    const std::uint8_t* indices = view_data(ctx, a.sparse.indices.bufferView, std::size_t(a.sparse.indices.byteOffset),
                                            std::size_t(index_size), count, std::size_t(index_size), name + ".sparse.indices");
    const std::uint8_t* values = view_data(ctx, a.sparse.values.bufferView, std::size_t(a.sparse.values.byteOffset),
                                           std::size_t(n * size), count, std::size_t(n * size), name + ".sparse.values");
    for (std::size_t i = 0; i < count; ++i) {
      const auto target = std::size_t(read_component(indices + i * std::size_t(index_size), a.sparse.indices.componentType, false));
      if (target >= a.count) ctx.invalid(name + ".sparse.indices", cat("index ", target, " is past the accessor count ", a.count));
      for (int c = 0; c < n; ++c)
        out[target * std::size_t(n) + std::size_t(c)] = read_component(values + (i * std::size_t(n) + std::size_t(c)) * std::size_t(size), a.componentType, a.normalized);
    }
  }
  return out;
}

glm::mat4 node_matrix(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) {
    glm::mat4 m;
    for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = to_float(node.matrix[std::size_t(i)]);  // column-major, as glTF
    return m;
  }
  glm::mat4 m(1.0f);
  if (node.translation.size() == 3)
    m = glm::translate(m, glm::vec3(to_float(node.translation[0]), to_float(node.translation[1]), to_float(node.translation[2])));
  if (node.rotation.size() == 4)
    m = m * glm::mat4_cast(glm::quat(to_float(node.rotation[3]), to_float(node.rotation[0]), to_float(node.rotation[1]), to_float(node.rotation[2])));
  if (node.scale.size() == 3) m = glm::scale(m, glm::vec3(to_float(node.scale[0]), to_float(node.scale[1]), to_float(node.scale[2])));
  return m;
}

TextureRef texture_ref(const Context& ctx, int texture, int tex_coord, const tinygltf::ExtensionMap& extensions,
                       const std::string& element) {
  TextureRef ref;
  if (texture < 0) return ref;
  if (std::size_t(texture) >= ctx.model.textures.size()) ctx.invalid(element, cat("texture ", texture, " does not exist"));
  ref.image = ctx.model.textures[std::size_t(texture)].source;
  if (ref.image >= int(ctx.model.images.size())) ctx.invalid(element, cat("textures[", texture, "].source ", ref.image, " does not exist"));
  ref.tex_coord = tex_coord;
  const auto it = extensions.find("KHR_texture_transform");
  if (it != extensions.end() && it->second.IsObject()) {
    const tinygltf::Value& t = it->second;
    ref.has_transform = true;
    if (t.Has("offset") && t.Get("offset").ArrayLen() == 2)
      ref.transform.offset = {to_float(t.Get("offset").Get(0).GetNumberAsDouble()), to_float(t.Get("offset").Get(1).GetNumberAsDouble())};
    if (t.Has("scale") && t.Get("scale").ArrayLen() == 2)
      ref.transform.scale = {to_float(t.Get("scale").Get(0).GetNumberAsDouble()), to_float(t.Get("scale").Get(1).GetNumberAsDouble())};
    if (t.Has("rotation")) ref.transform.rotation = to_float(t.Get("rotation").GetNumberAsDouble());
    if (t.Has("texCoord")) ref.tex_coord = to_index(t.Get("texCoord").GetNumberAsDouble());
  }
  return ref;
}

Material read_material(const Context& ctx, const tinygltf::Material& m, std::size_t index) {
  const std::string element = cat("materials[", index, "]");
  Material out;
  out.name = m.name.empty() ? element : m.name;
  const auto& pbr = m.pbrMetallicRoughness;
  if (pbr.baseColorFactor.size() == 4)
    out.base_color = {to_float(pbr.baseColorFactor[0]), to_float(pbr.baseColorFactor[1]), to_float(pbr.baseColorFactor[2]), to_float(pbr.baseColorFactor[3])};
  out.metallic = to_float(pbr.metallicFactor);
  out.roughness = to_float(pbr.roughnessFactor);
  out.base_color_texture = texture_ref(ctx, pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                       pbr.baseColorTexture.extensions, element + ".pbrMetallicRoughness.baseColorTexture");
  out.normal_texture = texture_ref(ctx, m.normalTexture.index, m.normalTexture.texCoord, m.normalTexture.extensions,
                                   element + ".normalTexture");
  out.normal_scale = to_float(m.normalTexture.scale);
  out.metallic_roughness_texture =
      texture_ref(ctx, pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                  pbr.metallicRoughnessTexture.extensions, element + ".pbrMetallicRoughness.metallicRoughnessTexture");
  out.occlusion_texture = texture_ref(ctx, m.occlusionTexture.index, m.occlusionTexture.texCoord, m.occlusionTexture.extensions,
                                      element + ".occlusionTexture");
  out.occlusion_strength = to_float(m.occlusionTexture.strength);
  out.double_sided = m.doubleSided;
  if (m.extras.IsObject() && m.extras.Has("mesotile_material") && m.extras.Get("mesotile_material").IsString())
    out.mesotile_material = m.extras.Get("mesotile_material").Get<std::string>();
  return out;
}

// extras.mesotile_tiling of a mesh or of the asset: none when absent; a value that is not one of
// the modes is an error, not ignored: the file meant to say something about its UVs, and a
// misspelt hint silently falling back to auto would retile a mesh its author laid out by hand.
std::optional<tiling::TilingMode> tiling_hint(const Context& ctx, const tinygltf::Value& extras, const std::string& element) {
  if (!extras.IsObject() || !extras.Has("mesotile_tiling")) return std::nullopt;
  const tinygltf::Value& v = extras.Get("mesotile_tiling");
  const char* expected = "\"auto\" or \"uv\" (the tiling mode the mesh's UVs were made for)";
  if (!v.IsString()) ctx.invalid(element + ".extras.mesotile_tiling", "is not a string", expected);
  const auto mode = tiling::parse_tiling_mode(v.Get<std::string>());
  if (!mode) ctx.invalid(element + ".extras.mesotile_tiling", cat("\"", v.Get<std::string>(), "\" is not a tiling mode"), expected);
  return mode;
}

// Triangle list of a primitive from its mode; empty (with a warning) for points and lines.
std::vector<std::uint32_t> triangle_list(const Context& ctx, const tinygltf::Primitive& prim, std::size_t vertex_count,
                                         const std::string& element) {
  std::vector<std::uint32_t> idx;
  if (prim.indices >= 0) {
    int n = 0;
    const tinygltf::Accessor& a = ctx.model.accessors.size() > std::size_t(prim.indices) ? ctx.model.accessors[std::size_t(prim.indices)] : tinygltf::Accessor();
    if (prim.indices < int(ctx.model.accessors.size()) &&
        a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      ctx.invalid(element + ".indices", cat("component type ", a.componentType, " is not an index type"), "UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    const auto values = read_accessor(ctx, prim.indices, element + ".indices", n, {TINYGLTF_TYPE_SCALAR});
    idx.reserve(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (values[i] >= double(vertex_count))
        ctx.invalid(element + ".indices", cat("index ", i, " is ", std::uint64_t(values[i]), ", past the vertex count ", vertex_count));
      idx.push_back(std::uint32_t(values[i]));
    }
  } else {
    idx.resize(vertex_count);
    for (std::size_t i = 0; i < vertex_count; ++i) idx[i] = std::uint32_t(i);
  }
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  std::vector<std::uint32_t> tris;
  switch (mode) {
    case TINYGLTF_MODE_TRIANGLES:
      if (idx.size() % 3 != 0) ctx.invalid(element, cat(idx.size(), " indices are not a multiple of 3"));
      return idx;
    case TINYGLTF_MODE_TRIANGLE_STRIP:  // spec: {v_i, v_(i+1+i%2), v_(i+2-i%2)}
      for (std::size_t i = 0; i + 2 < idx.size(); ++i)
        tris.insert(tris.end(), {idx[i], idx[i + 1 + i % 2], idx[i + 2 - i % 2]});
      return tris;
    case TINYGLTF_MODE_TRIANGLE_FAN:  // spec: {v_(i+1), v_(i+2), v_0}
      for (std::size_t i = 0; i + 2 < idx.size(); ++i) tris.insert(tris.end(), {idx[i + 1], idx[i + 2], idx[0]});
      return tris;
    case TINYGLTF_MODE_POINTS:
    case TINYGLTF_MODE_LINE:
    case TINYGLTF_MODE_LINE_LOOP:
    case TINYGLTF_MODE_LINE_STRIP:
      log::warn(ctx.file, ": ", element, ": points and lines are not surfaces; skipped");
      return {};
    default: ctx.invalid(element + ".mode", cat("unknown primitive mode ", mode));
  }
}

// tinygltf's file reads, bounded: only regular files (a uri naming a FIFO or a device would block
// or never end) of at most kMaxFileBytes, checked before reading.
bool read_whole_file_bounded(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::is_regular_file(status)) {
    if (err) *err += cat(path, ": not a regular file");
    return false;
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec || size > kMaxFileBytes) {
    if (err) *err += cat(path, ": ", size, " bytes, more than the loader's limit of ", kMaxFileBytes);
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->resize(std::size_t(size));
  if (size && !in.read(reinterpret_cast<char*>(out->data()), std::streamsize(size))) {
    if (err) *err += cat(path, ": read error");
    return false;
  }
  return true;
}

// Width and height from a PNG (IHDR) or JPEG (SOFn) header; false for anything else.
bool image_header_size(const unsigned char* p, int n, std::uint64_t& w, std::uint64_t& h) {
  if (n >= 24 && std::memcmp(p, "\x89PNG\r\n\x1a\n", 8) == 0 && std::memcmp(p + 12, "IHDR", 4) == 0) {
    w = (std::uint64_t(p[16]) << 24) | (std::uint64_t(p[17]) << 16) | (std::uint64_t(p[18]) << 8) | p[19];
    h = (std::uint64_t(p[20]) << 24) | (std::uint64_t(p[21]) << 16) | (std::uint64_t(p[22]) << 8) | p[23];
    return true;
  }
  if (n >= 4 && p[0] == 0xff && p[1] == 0xd8) {
    int i = 2;
    while (i + 9 < n) {
      if (p[i] != 0xff) return false;
      const int marker = p[i + 1];
      if (marker == 0xff) { ++i; continue; }
      const int length = (p[i + 2] << 8) | p[i + 3];
      const bool sof = marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
      if (sof) {
        h = (std::uint64_t(p[i + 5]) << 8) | p[i + 6];
        w = (std::uint64_t(p[i + 7]) << 8) | p[i + 8];
        return true;
      }
      if (length < 2) return false;
      i += 2 + length;
    }
  }
  return false;
}

// Images are decoded by tinygltf (stb_image), after their header's size is checked: stb
// allocates width x height x channels before it reads the pixels, so a 300-byte PNG claiming
// 60000 x 60000 would otherwise allocate gigabytes. glTF 2.0 images are PNG or JPEG.
bool load_image_bounded(tinygltf::Image* image, const int index, std::string* err, std::string* warn, int req_width,
                        int req_height, const unsigned char* bytes, int size, void* user_data) {
  std::uint64_t w = 0, h = 0;
  if (!image_header_size(bytes, size, w, h)) {
    if (err) *err += cat("images[", index, "]: not a PNG or JPEG image (glTF 2.0 allows only these)\n");
    return false;
  }
  if (w == 0 || h == 0 || w > std::uint64_t(kMaxImageSide) || h > std::uint64_t(kMaxImageSide) || w * h > kMaxImagePixels) {
    if (err)
      *err += cat("images[", index, "]: ", w, " x ", h, " pixels, outside the loader's limits (sides 1..", kMaxImageSide, ", at most ",
                  kMaxImagePixels, " pixels)\n");
    return false;
  }
  return tinygltf::LoadImageData(image, index, err, warn, req_width, req_height, bytes, size, user_data);
}

const std::set<std::string> supported_required_extensions = {"KHR_texture_transform", "KHR_lights_punctual",
                                                             "KHR_mesh_quantization", "KHR_materials_emissive_strength"};

}  // namespace

glm::mat3 TextureTransform::matrix() const {
  const float c = std::cos(rotation), s = std::sin(rotation);
  // Column-major: T * R * S, with R = [[c, s], [-s, c]] as KHR_texture_transform writes it.
  const glm::mat3 t(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
  const glm::mat3 r(c, -s, 0, s, c, 0, 0, 0, 1);
  const glm::mat3 sc(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
  return t * r * sc;
}

geometry::Bounds Scene::bounds() const {
  geometry::Bounds b;
  for (const auto& m : meshes) b.extend(m.mesh.bounds());
  return b;
}

Scene load_gltf(const fs::path& path, const GltfOptions& options) {
  const std::string file = path.string();
  if (!fs::exists(path)) throw Error(ErrorId::FileNotFound, file, "glTF file not found");
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({&tinygltf::FileExists, &tinygltf::ExpandFilePath, &read_whole_file_bounded, &tinygltf::WriteWholeFile, nullptr});
  if (!options.load_images)
    loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) { return true; },
                          nullptr);
  else
    loader.SetImageLoader(&load_image_bounded, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  const bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, file)
                                : loader.LoadASCIIFromFile(&model, &err, &warn, file);
  if (!warn.empty()) log::debug(file, ": tinygltf: ", warn);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw Error(ErrorId::GltfParse, file, err.empty() ? std::string("tinygltf could not read the file") : err,
                "a valid glTF 2.0 file with all its buffers");
  }
  for (const auto& required : model.extensionsRequired)
    if (!supported_required_extensions.count(required))
      throw Error(ErrorId::GltfUnsupported, file, cat("extensionsRequired: ", required, " is not supported"),
                  "only KHR_texture_transform, KHR_lights_punctual, KHR_mesh_quantization");
  Context ctx{model, file};

  Scene scene;
  scene.source = path;
  const std::optional<tiling::TilingMode> asset_tiling = tiling_hint(ctx, model.asset.extras, "asset");
  for (std::size_t i = 0; i < model.materials.size(); ++i) scene.materials.push_back(read_material(ctx, model.materials[i], i));
  for (const auto& image : model.images) {
    Image out;
    out.name = image.name;
    out.uri = image.uri;
    out.width = image.width;
    out.height = image.height;
    out.components = image.component;
    out.bits = image.bits;
    out.pixels.assign(image.image.begin(), image.image.end());
    scene.images.push_back(std::move(out));
  }

  // Meshes per node instance, depth first from the scene's roots.
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int s = model.defaultScene >= 0 && model.defaultScene < int(model.scenes.size()) ? model.defaultScene : 0;
    roots = model.scenes[std::size_t(s)].nodes;
  } else {
    std::vector<bool> child(model.nodes.size(), false);
    for (const auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && std::size_t(c) < child.size()) child[std::size_t(c)] = true;
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
      if (!child[i]) roots.push_back(int(i));
  }
  std::vector<bool> visiting(model.nodes.size(), false);
  int depth = 0;
  std::function<void(int, const glm::mat4&)> visit = [&](int node_index, const glm::mat4& parent) {
    const std::string node_element = cat("nodes[", node_index, "]");
    if (node_index < 0 || std::size_t(node_index) >= model.nodes.size()) ctx.invalid(node_element, "node does not exist");
    if (visiting[std::size_t(node_index)]) ctx.invalid(node_element, "node hierarchy has a cycle");
    if (depth >= kMaxNodeDepth) ctx.invalid(node_element, cat("node hierarchy is deeper than ", kMaxNodeDepth, " levels"));
    visiting[std::size_t(node_index)] = true;
    const tinygltf::Node& node = model.nodes[std::size_t(node_index)];
    const glm::mat4 world = parent * node_matrix(node);
    if (node.mesh >= 0) {
      if (std::size_t(node.mesh) >= model.meshes.size()) ctx.invalid(node_element + ".mesh", cat("mesh ", node.mesh, " does not exist"));
      const tinygltf::Mesh& mesh = model.meshes[std::size_t(node.mesh)];
      // The mesh's own hint over the asset's (a file merged from several sources keeps each mesh's).
      std::optional<tiling::TilingMode> mesh_tiling = tiling_hint(ctx, mesh.extras, cat("meshes[", node.mesh, "]"));
      if (!mesh_tiling) mesh_tiling = asset_tiling;
      for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
        const tinygltf::Primitive& prim = mesh.primitives[p];
        const std::string element = cat("meshes[", node.mesh, "].primitives[", p, "]");
        const auto pos_it = prim.attributes.find("POSITION");
        if (pos_it == prim.attributes.end()) ctx.invalid(element + ".attributes", "no POSITION attribute");
        MeshInstance inst;
        inst.element = element;
        inst.mesh_index = node.mesh;
        inst.primitive_index = int(p);
        inst.node_index = node_index;
        inst.material = prim.material;
        if (prim.material >= int(scene.materials.size())) ctx.invalid(element + ".material", cat("material ", prim.material, " does not exist"));
        inst.name = mesh.name.empty() ? cat("meshes[", node.mesh, "]") : mesh.name;
        if (p > 0) inst.name = cat(inst.name, "#", p);
        inst.skinned = node.skin >= 0;
        inst.tiling_hint = mesh_tiling;
        inst.world = inst.skinned ? glm::mat4(1.0f) : world;
        geometry::TriangleMesh& tm = inst.mesh;
        tm.name = inst.name;
        int n = 0;
        const std::string attr = element + ".attributes.";
        const auto pos = read_accessor(ctx, pos_it->second, attr + "POSITION", n, {TINYGLTF_TYPE_VEC3});
        const std::size_t count = pos.size() / 3;
        tm.positions.resize(count);
        for (std::size_t i = 0; i < count; ++i) {
          tm.positions[i] = glm::vec3(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
          if (!std::isfinite(tm.positions[i].x) || !std::isfinite(tm.positions[i].y) || !std::isfinite(tm.positions[i].z))
            ctx.invalid(attr + "POSITION", cat("position ", i, " is not finite"), "finite vertex positions");
        }
        auto attribute = [&](const char* name, int type, std::size_t components) -> std::vector<double> {
          const auto it = prim.attributes.find(name);
          if (it == prim.attributes.end()) return {};
          const auto values = read_accessor(ctx, it->second, attr + name, n, {type});
          if (values.size() / components != count)
            ctx.invalid(attr + name, cat("has ", values.size() / components, " elements but POSITION has ", count));
          return values;
        };
        const auto normals = attribute("NORMAL", TINYGLTF_TYPE_VEC3, 3);
        const auto tangents = attribute("TANGENT", TINYGLTF_TYPE_VEC4, 4);
        const auto uvs = attribute("TEXCOORD_0", TINYGLTF_TYPE_VEC2, 2);
        for (std::size_t i = 0; i < normals.size() / 3; ++i) {
          const glm::vec3 v(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
          tm.normals.push_back(glm::length(v) > 0.0f ? glm::normalize(v) : glm::vec3(0, 1, 0));
        }
        for (std::size_t i = 0; i < tangents.size() / 4; ++i)
          tm.tangents.push_back(glm::vec4(tangents[4 * i], tangents[4 * i + 1], tangents[4 * i + 2], tangents[4 * i + 3] < 0 ? -1.0 : 1.0));
        for (std::size_t i = 0; i < uvs.size() / 2; ++i) tm.uvs.push_back(glm::vec2(uvs[2 * i], uvs[2 * i + 1]));
        tm.indices = triangle_list(ctx, prim, count, element);
        if (tm.indices.empty()) continue;  // points / lines
        inst.file_tangents = !tm.tangents.empty();
        if (tm.normals.empty()) {
          geometry::make_flat_normals(tm);
          inst.flat_normals_generated = true;
        }
        if (options.subdivision_level > 0) {
          tm = geometry::subdivide(tm, options.subdivision_level);
          inst.file_tangents = false;
        }
        if (options.world_space) {
          tm.transform(inst.world);
          for (const glm::vec3& p : tm.positions)
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
              ctx.invalid(node_element, "the node transform makes vertex positions non-finite", "finite node matrices / TRS");
        }
        if (options.prepare_surfaces) {
          geometry::SurfaceOptions surface = options.surface;
          inst.surface = geometry::prepare_surface(tm, cat(file, ": ", element, " (", inst.name, ")"), surface);
        }
        scene.meshes.push_back(std::move(inst));
      }
    }
    if (node.camera >= 0) {
      if (std::size_t(node.camera) >= model.cameras.size()) ctx.invalid(node_element + ".camera", cat("camera ", node.camera, " does not exist"));
      const tinygltf::Camera& c = model.cameras[std::size_t(node.camera)];
      SceneCamera cam;
      cam.name = c.name.empty() ? cat("cameras[", node.camera, "]") : c.name;
      cam.perspective = c.type != "orthographic";
      cam.camera.eye = glm::vec3(world * glm::vec4(0, 0, 0, 1));
      cam.camera.target = cam.camera.eye + glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)));
      cam.camera.up = glm::normalize(glm::vec3(world * glm::vec4(0, 1, 0, 0)));
      if (cam.perspective) {
        cam.camera.fov_y_degrees = to_float(glm::degrees(c.perspective.yfov));
        cam.camera.near_plane = to_float(c.perspective.znear);
        if (c.perspective.zfar > 0) cam.camera.far_plane = to_float(c.perspective.zfar);
        cam.aspect_ratio = to_float(c.perspective.aspectRatio);
      } else {
        cam.camera.near_plane = to_float(c.orthographic.znear);
        cam.camera.far_plane = to_float(c.orthographic.zfar);
        cam.magnification = {to_float(c.orthographic.xmag), to_float(c.orthographic.ymag)};
      }
      scene.cameras.push_back(cam);
    }
    const auto light_it = node.extensions.find("KHR_lights_punctual");
    if (light_it != node.extensions.end() && light_it->second.IsObject() && light_it->second.Has("light")) {
      const int li = to_index(light_it->second.Get("light").GetNumberAsDouble());
      if (li < 0 || std::size_t(li) >= model.lights.size())
        ctx.invalid(node_element + ".extensions.KHR_lights_punctual", cat("light ", li, " does not exist"));
      const tinygltf::Light& l = model.lights[std::size_t(li)];
      Light light;
      light.name = l.name.empty() ? cat("lights[", li, "]") : l.name;
      light.type = l.type == "point" ? Light::Type::Point : l.type == "spot" ? Light::Type::Spot : Light::Type::Directional;
      if (l.color.size() == 3) light.color = {to_float(l.color[0]), to_float(l.color[1]), to_float(l.color[2])};
      light.intensity = to_float(l.intensity);
      light.range = to_float(l.range);
      light.position = glm::vec3(world * glm::vec4(0, 0, 0, 1));
      // The light shines along the node's -Z; the direction toward it is +Z.
      light.direction = glm::normalize(glm::vec3(world * glm::vec4(0, 0, 1, 0)));
      light.inner_cone = to_float(l.spot.innerConeAngle);
      light.outer_cone = to_float(l.spot.outerConeAngle);
      scene.lights.push_back(light);
    }
    ++depth;
    for (int child : node.children) visit(child, world);
    --depth;
    visiting[std::size_t(node_index)] = false;
  };
  for (int root : roots) visit(root, glm::mat4(1.0f));
  return scene;
}

}  // namespace mesotile::scene
