// Helpers of the reliability tests: scratch folders, small glTF files written from arrays (data
// URIs), small height maps.
#pragma once

#include <mesotile/core/error.h>
#include <mesotile/core/file.h>
#include <mesotile/image/image.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace mesotile::test {

inline fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(MESOTILE_TEST_BINARY_DIR) / "scratch" / "reliability" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline fs::path write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// A tileable height map of n x n pixels.
inline fs::path write_height_map(const fs::path& path, int n = 16) {
  Image h(n, n, 1);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) h.at(i, j, 0) = float(0.5 + 0.4 * std::sin(6.2831853 * i / n) * std::cos(6.2831853 * j / n));
  write_png8(path, h);
  return path;
}

inline std::string base64(const std::vector<std::uint8_t>& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b = std::uint32_t(bytes[i]) << 16 | (i + 1 < bytes.size() ? std::uint32_t(bytes[i + 1]) << 8 : 0u) |
                            (i + 2 < bytes.size() ? std::uint32_t(bytes[i + 2]) : 0u);
    out += table[b >> 18 & 63];
    out += table[b >> 12 & 63];
    out += i + 1 < bytes.size() ? table[b >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? table[b & 63] : '=';
  }
  return out;
}

// A one-primitive glTF: positions (xyz), optional uvs (uv) and uint32 indices, in one buffer
// embedded as a data URI. `extra_json` is spliced into the top-level object.
struct GltfMesh {
  std::vector<float> positions, uvs;
  std::vector<std::uint32_t> indices;
  std::string extra_json;
};

inline std::string gltf_json(const GltfMesh& m) {
  std::vector<std::uint8_t> buffer;
  auto append = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    buffer.insert(buffer.end(), b, b + n);
  };
  const std::size_t vertices = m.positions.size() / 3;
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (std::size_t i = 0; i < vertices; ++i)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], m.positions[3 * i + std::size_t(c)]);
      hi[c] = std::max(hi[c], m.positions[3 * i + std::size_t(c)]);
    }
  append(m.positions.data(), m.positions.size() * 4);
  const std::size_t uv_offset = buffer.size();
  append(m.uvs.data(), m.uvs.size() * 4);
  const std::size_t index_offset = buffer.size();
  append(m.indices.data(), m.indices.size() * 4);
  std::ostringstream j;
  j << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
    << R"("meshes":[{"primitives":[{"attributes":{"POSITION":0)" << (m.uvs.empty() ? "" : R"(,"TEXCOORD_0":1)") << "}"
    << (m.indices.empty() ? "" : (m.uvs.empty() ? R"(,"indices":1)" : R"(,"indices":2)")) << "}]}],"
    << R"("buffers":[{"byteLength":)" << buffer.size() << R"(,"uri":"data:application/octet-stream;base64,)" << base64(buffer) << R"("}],)"
    << R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":)" << m.positions.size() * 4 << "}";
  if (!m.uvs.empty()) j << R"(,{"buffer":0,"byteOffset":)" << uv_offset << R"(,"byteLength":)" << m.uvs.size() * 4 << "}";
  if (!m.indices.empty()) j << R"(,{"buffer":0,"byteOffset":)" << index_offset << R"(,"byteLength":)" << m.indices.size() * 4 << "}";
  j << R"(],"accessors":[{"bufferView":0,"componentType":5126,"type":"VEC3","count":)" << vertices << R"(,"min":[)" << lo[0] << ","
    << lo[1] << "," << lo[2] << R"(],"max":[)" << hi[0] << "," << hi[1] << "," << hi[2] << "]}";
  int view = 1;
  if (!m.uvs.empty()) j << R"(,{"bufferView":)" << view++ << R"(,"componentType":5126,"type":"VEC2","count":)" << m.uvs.size() / 2 << "}";
  if (!m.indices.empty()) j << R"(,{"bufferView":)" << view++ << R"(,"componentType":5125,"type":"SCALAR","count":)" << m.indices.size() << "}";
  j << "]" << m.extra_json << "}";
  return j.str();
}

// A binary glTF from a JSON chunk and a BIN chunk, both padded to 4 bytes as the spec asks.
inline std::vector<std::uint8_t> glb(std::string json, std::vector<std::uint8_t> bin) {
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin.push_back(0);
  std::vector<std::uint8_t> out;
  auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
  };
  const std::uint32_t total = 12 + 8 + std::uint32_t(json.size()) + (bin.empty() ? 0 : 8 + std::uint32_t(bin.size()));
  u32(0x46546C67);  // "glTF"
  u32(2);
  u32(total);
  u32(std::uint32_t(json.size()));
  u32(0x4E4F534A);  // "JSON"
  out.insert(out.end(), json.begin(), json.end());
  if (!bin.empty()) {
    u32(std::uint32_t(bin.size()));
    u32(0x004E4942);  // "BIN\0"
    out.insert(out.end(), bin.begin(), bin.end());
  }
  return out;
}

inline fs::path write_bytes(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return path;
}

inline std::vector<std::uint8_t> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// CRC-32 of PNG chunks (ISO 3309, as libpng checks it).
inline std::uint32_t png_crc(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xffffffffu;
}

// A valid PNG header (signature, IHDR with its CRC, IEND) claiming w x h grey pixels, no data.
inline std::vector<std::uint8_t> png_header(std::uint32_t w, std::uint32_t h) {
  std::vector<std::uint8_t> p = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  for (std::uint32_t v : {w, h})
    for (int i = 3; i >= 0; --i) p.push_back(std::uint8_t(v >> (8 * i)));
  for (int b : {8, 0, 0, 0, 0}) p.push_back(std::uint8_t(b));  // 8-bit grey, no interlace
  const std::uint32_t crc = png_crc(p.data() + 12, p.size() - 12);  // over "IHDR" and its data
  for (int i = 3; i >= 0; --i) p.push_back(std::uint8_t(crc >> (8 * i)));
  const std::uint8_t idat[4] = {'I', 'D', 'A', 'T'};  // empty: readers get the size from the header first
  const std::uint32_t idat_crc = png_crc(idat, 4);
  for (int b : {0, 0, 0, 0}) p.push_back(std::uint8_t(b));
  p.insert(p.end(), idat, idat + 4);
  for (int i = 3; i >= 0; --i) p.push_back(std::uint8_t(idat_crc >> (8 * i)));
  for (int b : {0, 0, 0, 0, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82}) p.push_back(std::uint8_t(b));  // IEND
  return p;
}

// Runs `f` and returns the id of the Error it throws; fails the test when it throws nothing.
template <typename F>
ErrorId error_of(F&& f, std::string* what = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (what) *what = e.what();
    return e.id();
  }
  ADD_FAILURE() << "no mesotile::Error thrown";
  return ErrorId::InvalidValue;
}

}  // namespace mesotile::test
