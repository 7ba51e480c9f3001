// A minimal binary glTF writer for the project's own meshes (mesotile-assets): one mesh, one
// node, one scene; the JSON is written by hand (it is small and fixed), the binary chunk holds
// the attributes and uint32 indices, each 4-byte aligned. Written atomically.
#include <mesotile/core/error.h>
#include <mesotile/core/file.h>
#include <mesotile/scene/gltf.h>

#include <cstring>
#include <iomanip>
#include <limits>
#include <sstream>

namespace mesotile::scene {

namespace {

void append(std::vector<std::uint8_t>& out, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  out.insert(out.end(), p, p + bytes);
  while (out.size() % 4 != 0) out.push_back(0);
}

void append_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  std::uint8_t b[4];
  std::memcpy(b, &v, 4);
  out.insert(out.end(), b, b + 4);
}

std::string json_string(const std::string& s) {
  std::ostringstream out;
  out << '"';
  for (char c : s) {
    if (c == '"' || c == '\\') out << '\\' << c;
    else if (static_cast<unsigned char>(c) < 0x20) out << "\\u" << std::hex << std::setw(4) << std::setfill('0') << int(c) << std::dec;
    else out << c;
  }
  out << '"';
  return out.str();
}

}  // namespace

void write_glb(const std::filesystem::path& path, const geometry::TriangleMesh& mesh, const std::string& generator) {
  GlbWriteOptions options;
  options.generator = generator;
  write_glb(path, mesh, options);
}

void write_glb(const std::filesystem::path& path, const geometry::TriangleMesh& mesh, const GlbWriteOptions& options) {
  const std::size_t n = mesh.vertex_count();
  MESOTILE_ASSERT(mesh.normals.empty() || mesh.normals.size() == n, "normals per vertex");
  std::vector<std::uint8_t> bin;
  std::ostringstream views, accessors, attributes;
  views.imbue(std::locale::classic());
  accessors.imbue(std::locale::classic());
  accessors << std::setprecision(9);
  int count = 0;
  auto add = [&](const void* data, std::size_t bytes, std::size_t elements, const char* type, int component_type,
                 const std::string& extra, int target) {
    const std::size_t offset = bin.size();
    append(bin, data, bytes);
    if (count > 0) {
      views << ',';
      accessors << ',';
    }
    views << "{\"buffer\":0,\"byteOffset\":" << offset << ",\"byteLength\":" << bytes << ",\"target\":" << target << '}';
    accessors << "{\"bufferView\":" << count << ",\"componentType\":" << component_type << ",\"count\":" << elements
              << ",\"type\":\"" << type << '"' << extra << '}';
    return count++;
  };
  const geometry::Bounds b = mesh.bounds();
  std::ostringstream minmax;
  minmax << std::setprecision(9) << ",\"min\":[" << b.min.x << ',' << b.min.y << ',' << b.min.z << "],\"max\":[" << b.max.x << ','
         << b.max.y << ',' << b.max.z << ']';
  attributes << "\"POSITION\":" << add(mesh.positions.data(), n * 12, n, "VEC3", 5126, minmax.str(), 34962);
  if (!mesh.normals.empty()) attributes << ",\"NORMAL\":" << add(mesh.normals.data(), n * 12, n, "VEC3", 5126, "", 34962);
  if (mesh.tangents.size() == n && n > 0)
    attributes << ",\"TANGENT\":" << add(mesh.tangents.data(), n * 16, n, "VEC4", 5126, "", 34962);
  if (mesh.uvs.size() == n && n > 0) attributes << ",\"TEXCOORD_0\":" << add(mesh.uvs.data(), n * 8, n, "VEC2", 5126, "", 34962);
  const int indices = add(mesh.indices.data(), mesh.indices.size() * 4, mesh.indices.size(), "SCALAR", 5125, "", 34963);

  std::ostringstream json;
  json << "{\"asset\":{\"version\":\"2.0\",\"generator\":" << json_string(options.generator) << "},"
       << "\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0,\"name\":" << json_string(mesh.name) << "}],"
       << "\"meshes\":[{\"name\":" << json_string(mesh.name) << ",\"primitives\":[{\"attributes\":{" << attributes.str()
       << "},\"indices\":" << indices << ",\"mode\":4}]";
  // The tiling hint rides on the mesh (not the asset), so that it stays with the mesh when a tool
  // merges this file into a bigger scene.
  if (options.tiling_hint) json << ",\"extras\":{\"mesotile_tiling\":" << json_string(tiling::tiling_mode_name(*options.tiling_hint)) << '}';
  json << "}],"
       << "\"buffers\":[{\"byteLength\":" << bin.size() << "}],\"bufferViews\":[" << views.str() << "],\"accessors\":["
       << accessors.str() << "]}";
  std::string text = json.str();
  while (text.size() % 4 != 0) text.push_back(' ');

  std::vector<std::uint8_t> out;
  append_u32(out, 0x46546C67u);  // "glTF"
  append_u32(out, 2);
  append_u32(out, std::uint32_t(12 + 8 + text.size() + 8 + bin.size()));
  append_u32(out, std::uint32_t(text.size()));
  append_u32(out, 0x4E4F534Au);  // "JSON"
  out.insert(out.end(), text.begin(), text.end());
  append_u32(out, std::uint32_t(bin.size()));
  append_u32(out, 0x004E4942u);  // "BIN\0"
  out.insert(out.end(), bin.begin(), bin.end());
  write_file_atomic(path, out);
}

}  // namespace mesotile::scene
