// Writes the generated seeds of the fuzz corpora: `mesotile-fuzz-seeds tests/fuzz/corpus`.
// Small on purpose (libFuzzer mutates small inputs fastest): glb meshes of a few dozen
// triangles (with and without UVs, open, closed), baked atlases of 4 x 4 texels (raw and with
// SVD), height maps of a few pixels in the formats the engine reads, and tiling meshes.
#include <mesotile/geometry/procedural.h>
#include <mesotile/image/image.h>
#include <mesotile/scene/gltf.h>
#include <mesotile/vdm/atlas_file.h>
#include <mesotile/vdm/bake.h>
#include <mesotile/vdm/compression.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <vector>

using namespace mesotile;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: mesotile-fuzz-seeds CORPUS_DIR\n");
    return 2;
  }
  const fs::path out = argv[1];

  // glTF: a plane (open, one chart), a coarse sphere (closed), the same without UVs.
  scene::write_glb(out / "gltf/plane.glb", geometry::make_ground_plane(2.0f));
  scene::write_glb(out / "gltf/sphere.glb", geometry::make_uv_sphere(1.0f, 6, 4));
  geometry::TriangleMesh no_uv = geometry::make_uv_sphere(1.0f, 5, 3);
  no_uv.uvs.clear();
  no_uv.tangents.clear();
  scene::write_glb(out / "gltf/sphere_no_uv.glb", no_uv);
  scene::write_glb(out / "gltf/torus.glb", geometry::make_torus(1.0f, 0.3f, 6, 4, 2, 1));

  // Atlases: 8 x 8 height field, 4 x 4 texels, 2 polar angles, 4 azimuths, 1 and 3 curvatures.
  std::vector<float> h(64);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) h[std::size_t(j * 8 + i)] = float(0.5 + 0.5 * std::sin(i * 0.785) * std::cos(j * 0.785));
  const vdm::HeightField field(8, 8, h);
  vdm::BakeParameters p;
  p.texels = 4;
  p.polar_angles = 2;
  p.azimuths = 4;
  p.curvatures = 1;
  p.compression_rank = 0;
  const auto raw = vdm::bake_table(field, p);
  vdm::write_atlas_file(out / "atlas/raw.vdm", "raw", vdm::bake_cache_key(field, p), raw, nullptr);
  p.curvatures = 3;
  p.compression_rank = 2;
  const auto curved = vdm::bake_table(field, p);
  const auto compressed = vdm::compress_table(curved, 2);
  vdm::write_atlas_file(out / "atlas/svd.vdm", "svd", vdm::bake_cache_key(field, p), curved, &compressed);

  // Height maps: 8-bit grey, RGBA, float EXR (with a NaN), 1 x 1.
  Image grey(8, 8, 1);
  for (std::size_t i = 0; i < grey.pixels.size(); ++i) grey.pixels[i] = h[i];
  write_png8(out / "height_map/grey.png", grey);
  Image rgba(4, 4, 4, 0.5f);
  write_png8(out / "height_map/rgba.png", rgba);
  write_exr(out / "height_map/float.exr", grey);
  Image nan = grey;
  nan.pixels[5] = std::numeric_limits<float>::quiet_NaN();
  write_exr(out / "height_map/nan.exr", nan);
  write_png8(out / "height_map/one_pixel.png", Image(1, 1, 1, 0.25f));

  // Tiling (fuzz_tiling.cpp's format: options, scale, tile size, then a soup or edits): the
  // coarse torus and sphere as they are, at the unit scale, 1e-30 and 1e30; edited with moves,
  // welds, extra and dropped triangles; soups: a tetrahedron, a fin (three triangles on one
  // edge), an all-degenerate soup.
  auto seed = [&](const char* name, std::vector<std::uint8_t> bytes) {
    fs::create_directories(out / "tiling");
    std::ofstream(out / "tiling" / name, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  };
  constexpr std::uint8_t kTorus = 4 << 5, kSphere = 6 << 5, kSymmetry4 = 2, kUnit = 128, kQuarterTile = 112;
  seed("torus", {kTorus | kSymmetry4, kUnit, kQuarterTile});
  seed("torus_tiny", {kTorus | kSymmetry4, kUnit - 100, kQuarterTile});
  seed("torus_huge", {kTorus | kSymmetry4, kUnit + 100, kQuarterTile});
  seed("torus_up_n2", {kTorus | 1 | (2 << 2), kUnit, kQuarterTile});
  seed("sphere_curvature_smoothed", {kSphere | kSymmetry4 | (1 << 2) | 16, kUnit, kQuarterTile});
  seed("sphere_edited", {kSphere | kSymmetry4, kUnit, kQuarterTile, 0, 5, 40, 200, 1, 7, 8, 0, 2, 0, 1, 2, 3, 10, 0, 0});
  seed("torus_welded", {kTorus | kSymmetry4, kUnit, kQuarterTile, 1, 3, 4, 0, 1, 20, 21, 0, 3, 50, 0, 0});
  seed("soup_tetrahedron", {kSymmetry4, kUnit - 6, kQuarterTile, 3, 0, 0, 0, 100, 0, 0, 0, 100, 0, 0, 0, 100, 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3});
  seed("soup_fin", {kSymmetry4, kUnit - 6, kQuarterTile, 4, 0, 0, 0, 100, 0, 0, 0, 100, 0, 0, 0, 100, 0, 156, 0, 0, 1, 2, 0, 1, 3, 0, 1, 4});
  seed("soup_degenerate", {kSymmetry4, kUnit, kQuarterTile, 2, 0, 0, 0, 1, 1, 1, 2, 2, 2, 0, 1, 2, 0, 0, 1, 1, 1, 1});
  // Large inputs, so that libFuzzer's length limit (which starts at the longest seed) lets it make
  // big meshes: a soup of 256 vertices and 1000 triangles, and 200 edits of the torus, from a
  // fixed linear congruential sequence.
  std::uint32_t state = 12345;
  auto next = [&] { return std::uint8_t((state = state * 1664525u + 1013904223u) >> 24); };
  std::vector<std::uint8_t> soup = {kSymmetry4, kUnit - 6, kQuarterTile, 255};
  for (int i = 0; i < 256 * 3 + 1000 * 3; ++i) soup.push_back(next());
  seed("soup_large", soup);
  std::vector<std::uint8_t> edits = {kTorus | kSymmetry4, kUnit, kQuarterTile};
  for (int i = 0; i < 200 * 4; ++i) edits.push_back(next());
  seed("torus_200_edits", edits);
  std::printf("seeds written to %s\n", out.c_str());
  return 0;
}
