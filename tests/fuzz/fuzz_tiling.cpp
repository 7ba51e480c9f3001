// Tile coordinates (tiling::parametrize, DESIGN 6) on arbitrary meshes built from the input. The
// tiling takes a mesh, not a file, so the input is decoded into one (nothing is written to disk):
//
//   byte 0: options: bits 0-1 symmetry (1, 2, 4, 4), bits 2-3 alignment (smooth, curvature, up,
//           smooth), bit 4 cone smoothing 0 or 1.5 tiles, bits 5-7 the mesh's origin (below)
//   byte 1: the coordinate scale, 2^(byte - 128) metres (1e-38 to 1e38: tiny and huge meshes)
//   byte 2: tile size, 2^((byte - 128) / 8) times the scale (so most inputs have a few tiles)
//   origin 0-3: a triangle soup: byte 3 the vertex count n (1-256), then n x 3 signed bytes
//           (positions in units of the scale), then indices, one byte each, mod n, three per
//           triangle (at most 1024 triangles): degenerate, duplicated, non-manifold, open.
//   origin 4-5: a coarse torus (genus 1, 16 x 8), origin 6-7: a coarse UV sphere (12 x 6), each
//           then edited by the rest of the input, four bytes an edit: op, a, b, c:
//           op % 4 = 0 moves vertex a by (b, c, op) / 256, 1 welds vertex a onto vertex b (a
//           degenerate fan), 2 adds triangle (a, b, c) (non-manifold edges), 3 drops triangle a.
//
// parametrize must return or throw mesotile::Error (mesh-invalid); anything else is a finding.
// Its result is checked for what it promises: three finite coordinates per triangle corner.
#include "fuzz_support.h"

#include <mesotile/geometry/procedural.h>
#include <mesotile/tiling/tiling.h>

#include <cmath>
#include <cstdlib>

namespace {

using mesotile::geometry::TriangleMesh;

constexpr std::size_t kMaxTriangles = 1024;

TriangleMesh soup(const std::uint8_t* d, std::size_t n, float scale) {
  TriangleMesh mesh;
  if (n == 0) return mesh;
  const std::size_t vertices = std::size_t(d[0]) + 1;
  std::size_t i = 1;
  for (std::size_t v = 0; v < vertices && i + 3 <= n; ++v, i += 3)
    mesh.positions.push_back(glm::vec3(float(std::int8_t(d[i])), float(std::int8_t(d[i + 1])), float(std::int8_t(d[i + 2]))) * scale);
  if (mesh.positions.empty()) return mesh;
  for (; i + 3 <= n && mesh.indices.size() < 3 * kMaxTriangles; i += 3)
    for (int k = 0; k < 3; ++k) mesh.indices.push_back(std::uint32_t(d[i + std::size_t(k)] % mesh.positions.size()));
  return mesh;
}

TriangleMesh edited(TriangleMesh mesh, const std::uint8_t* d, std::size_t n, float scale) {
  for (auto& p : mesh.positions) p *= scale;
  const std::size_t nv = mesh.positions.size();
  for (std::size_t i = 0; i + 4 <= n; i += 4) {
    const std::uint8_t op = d[i], a = d[i + 1], b = d[i + 2], c = d[i + 3];
    const std::size_t nt = mesh.indices.size() / 3;
    switch (op % 4) {
      case 0:
        mesh.positions[a % nv] += glm::vec3(float(std::int8_t(b)), float(std::int8_t(c)), float(std::int8_t(op))) * (scale / 256.0f);
        break;
      case 1: mesh.positions[a % nv] = mesh.positions[b % nv]; break;
      case 2:
        if (nt < kMaxTriangles) mesh.indices.insert(mesh.indices.end(), {std::uint32_t(a % nv), std::uint32_t(b % nv), std::uint32_t(c % nv)});
        break;
      default:
        if (nt > 0) mesh.indices.erase(mesh.indices.begin() + std::ptrdiff_t(3 * (a % nt)), mesh.indices.begin() + std::ptrdiff_t(3 * (a % nt) + 3));
        break;
    }
  }
  return mesh;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mesotile::fuzz::quiet();
  if (size < 3) return 0;
  mesotile::tiling::TilingOptions options;
  constexpr int kSymmetry[] = {1, 2, 4, 4};
  constexpr mesotile::tiling::Alignment kAlign[] = {mesotile::tiling::Alignment::Smooth, mesotile::tiling::Alignment::Curvature,
                                                    mesotile::tiling::Alignment::Up, mesotile::tiling::Alignment::Smooth};
  options.symmetry = kSymmetry[data[0] & 3];
  options.align = kAlign[(data[0] >> 2) & 3];
  options.cone_smoothing = (data[0] & 16) ? 1.5 : 0.0;
  const int origin = data[0] >> 5;
  const float scale = std::ldexp(1.0f, int(data[1]) - 128);
  options.tile_size = double(scale) * std::exp2((int(data[2]) - 128) / 8.0);
  const std::uint8_t* rest = data + 3;
  const std::size_t n = size - 3;
  TriangleMesh mesh;
  if (origin < 4) mesh = soup(rest, n, scale);
  else if (origin < 6) mesh = edited(mesotile::geometry::make_torus(1.0f, 0.4f, 16, 8, 1, 1), rest, n, scale);
  else mesh = edited(mesotile::geometry::make_uv_sphere(1.0f, 12, 6), rest, n, scale);
  try {
    const auto result = mesotile::tiling::parametrize(mesh, options, "fuzz input");
    if (result.corner_tiles.size() != mesh.indices.size()) std::abort();
    for (const auto& t : result.corner_tiles)
      if (!std::isfinite(t.x) || !std::isfinite(t.y)) std::abort();
  } catch (const mesotile::Error&) {
  }
  return 0;
}
