// Compression judged by what it changes in the image (issue 14): per fidelity case, the
// vdm-compressed render of a compressed table against the raw (vdm) render of the same material,
// both drawn by SurfaceRenderer with the material's maps and parameters (no shadow pass): mean
// colour change in 8-bit sRGB levels inside the union of the masks, and the mask IoU of the two
// renders (1 - IoU is the change). Bytes: vdm::gpu_table_bytes, everything the GPU holds.
//
// The bounds of the issue: at most 0.5 level mean change and IoU >= 0.998. Each case also prints
// the curve (bytes against image change) over the compression settings worth measuring.
#include "gl_test.h"

#include <mesotile/core/paths.h>
#include <mesotile/geometry/surface.h>
#include <mesotile/image/fidelity.h>
#include <mesotile/material/material.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/fidelity.h>
#include <mesotile/render/gpu_material.h>
#include <mesotile/render/gpu_mesh.h>
#include <mesotile/render/scene_loader.h>
#include <mesotile/render/surface_renderer.h>
#include <mesotile/scene/gltf.h>
#include <mesotile/vdm/atlas_file.h>
#include <mesotile/vdm/bake.h>
#include <mesotile/vdm/compression.h>

#include <common/atlas_layout.h>
#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace mesotile;

namespace {

struct Setting {
  const char* name;
  int rank;
  int weight_bits;
};

struct Scene {
  std::unique_ptr<render::GpuMaterial> material;
  vdm::AtlasFile atlas;
  std::vector<std::unique_ptr<render::GpuMesh>> meshes;
  scene::Camera camera;
  scene::DirectionalLight light;
  render::SurfaceParams params;  // the material's
};

// The case's mesh, tiled as the fidelity run tiles it, its material and its view.
Scene load_case(const render::FidelityCase& c) {
  Scene s;
  scene::GltfOptions gltf_options;
  gltf_options.surface.warn = false;
  scene::Scene loaded = scene::load_gltf(c.gltf, gltf_options);
  material::Material material = material::load_material(c.material);
  if (c.tile_size) material.tiling.options.tile_size = *c.tile_size;
  s.material = render::GpuMaterial::load(material, paths::atlas_dir());
  s.params = s.material->params();
  s.atlas = vdm::read_atlas_file(paths::atlas_dir() / (material.name + ".vdm"));
  geometry::Bounds bounds;
  for (auto& instance : loaded.meshes) {
    std::vector<glm::vec3> cones;
    render::apply_tiling(instance.mesh, material, c.tiling, instance.tiling_hint, instance.surface, c.gltf.string(),
                         paths::atlas_dir(), cones);
    for (const auto& p : instance.mesh.positions) bounds.extend(p);
    s.meshes.push_back(std::make_unique<render::GpuMesh>(instance.mesh));
  }
  s.camera = scene::orbit_camera(bounds, c.azimuth, c.elevation, c.distance * bounds.radius());
  s.light.direction = scene::direction_from_angles(c.light_azimuth, c.light_elevation);
  return s;
}

struct Shot {
  Image color, mask;
};

Shot shoot(render::SurfaceRenderer& renderer, const Scene& s, const render::GpuViewDependentTable& table, bool compressed, int w, int h) {
  render::SurfaceMaps maps = s.material->maps();
  (compressed ? maps.vdm_compressed : maps.vdm) = &table;
  const auto frame = render::capture_offscreen({w, h, 4}, [&] {
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    renderer.begin_frame(s.camera, s.light, w, h);
    for (const auto& mesh : s.meshes)
      renderer.draw(*mesh, glm::mat4(1.0f), maps, s.params,
                    compressed ? render::SurfaceMode::VdmCompressed : render::SurfaceMode::Vdm);
  });
  Shot shot{render::png_values(frame.color), Image(w, h, 1)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) shot.mask.at(x, y, 0) = frame.color.at(x, y, 3) > 0.5f ? 1.0f : 0.0f;
  for (float& v : shot.color.pixels) v = std::round(std::clamp(v, 0.0f, 1.0f) * 255.0f) / 255.0f;  // as the PNG holds it
  return shot;
}

struct Change {
  double mean_levels = 0;  // mean |colour| change, 8-bit levels, inside the union of masks
  double iou = 1;          // of the two masks
  std::uint64_t bytes = 0;
};

// Renders the raw table and each setting's compressed table; prints the curve and returns the
// changes in the order of `settings` (settings whose layers exceed the lookup's are skipped).
std::vector<std::pair<Setting, Change>> measure(const render::FidelityCase& c, const Scene& s, const vdm::ViewDependentTable& table,
                                                const std::vector<Setting>& settings, std::uint64_t& raw_bytes) {
  render::SurfaceRenderer renderer;
  const int w = c.width, h = c.height;
  std::vector<std::pair<Setting, Change>> results;
  Shot reference;
  {
    const render::GpuViewDependentTable raw(table);
    reference = shoot(renderer, s, raw, false, w, h);
    raw_bytes = vdm::gpu_table_bytes(table.dims);
    EXPECT_EQ(raw.gpu_bytes(), raw_bytes);
  }
  std::printf("%s (%dx%d texels, %d azimuths, %d curvatures): raw %llu bytes\n", c.name.c_str(), table.dims.nx, table.dims.ny,
              table.dims.n_phi, table.dims.n_c, (unsigned long long)raw_bytes);
  for (const Setting& setting : settings) {
    if (setting.rank > int(table.dims.columns())) continue;
    vdm::CompressionOptions o;
    o.rank = setting.rank;
    o.weight_bits = setting.weight_bits;
    const vdm::CompressedTable ct = vdm::compress_table(table, o);
    if (vdm::gpu_table_layout(table.dims, ct).layers > MT_VDM_MAX_W_LAYERS) continue;
    const render::GpuViewDependentTable gpu(table, ct);
    Change change;
    change.bytes = vdm::gpu_table_bytes(table.dims, ct);
    EXPECT_EQ(gpu.gpu_bytes(), change.bytes) << setting.name;
    const Shot shot = shoot(renderer, s, gpu, true, w, h);
    const FidelityMetrics m = measure_fidelity(shot.color, reference.color, shot.mask, reference.mask);
    change.mean_levels = m.mean_color_error * 255.0;
    change.iou = m.mask_iou;
    std::printf("  %-16s %3d fetches %10llu bytes %6.2fx  mean change %.3f levels  1 - IoU %.4f\n", setting.name,
                gpu.fetches_per_lookup(), (unsigned long long)change.bytes, double(raw_bytes) / double(change.bytes),
                change.mean_levels, 1.0 - change.iou);
    results.push_back({setting, change});
  }
  return results;
}

bool within_bounds(const Change& change) { return change.mean_levels <= 0.5 && change.iou >= 0.998; }

// The orbit views (front, grazing). The close-ups (FidelityCase::tile_pixels) place their camera
// with fidelity.cpp's close_up_camera, which render/fidelity.h does not export: not measured here.
std::vector<render::FidelityCase> orbit_cases() {
  std::vector<render::FidelityCase> out;
  for (const auto& c : render::default_fidelity_cases())
    if (c.tile_pixels <= 0.0f) out.push_back(c);
  return out;
}

// The shipped tables (64 x 64 x 8 x 16 x 5) of every default fidelity case.
class CompressionImageTest : public test::GLTest, public ::testing::WithParamInterface<render::FidelityCase> {};

TEST_P(CompressionImageTest, SmallestSettingWithinTheBoundsIsAtLeastFourTimesSmaller) {
  const render::FidelityCase c = GetParam();
  const Scene s = load_case(c);
  const vdm::ViewDependentTable& table = s.atlas.table;
  // gpu_compression_options: the largest 8-bit rank beside the constant and 2 theta_max channels.
  EXPECT_EQ(vdm::gpu_compression_options(table.dims, 2).rank, 5);   // 2 layers, 6 fetches
  EXPECT_EQ(vdm::gpu_compression_options(table.dims, 4).rank, 13);  // 4 layers, 12 fetches
  std::uint64_t raw_bytes = 0;
  const auto results = measure(c, s, table,
                               {{"rank 5, 8-bit", 5, 8}, {"rank 6, half", 6, 16}, {"rank 9, 8-bit", 9, 8}, {"rank 13, 8-bit", 13, 8}},
                               raw_bytes);
  ASSERT_EQ(results.size(), 4u);
  EXPECT_LT(results[0].second.bytes, results[1].second.bytes);  // 8-bit: half the W bytes at the same fetches
  const Change* best = nullptr;
  for (const auto& [setting, change] : results)
    if (within_bounds(change) && (!best || change.bytes < best->bytes)) best = &change;
  ASSERT_NE(best, nullptr) << "no setting within 0.5 levels and 0.002 IoU";
  EXPECT_GE(double(raw_bytes) / double(best->bytes), 4.0);
}

// The paper's table size (128 x 128 x 8 x 32 x 16), baked here from the case's height field with
// the material's other parameters. One case runs by default; DISABLED_ runs every case (the curve of
// docs/PERFORMANCE.md: --gtest_also_run_disabled_tests, minutes per case on 2 cores).
std::vector<Setting> paper_settings() {
  return {{"rank 3, 8-bit", 3, 8},   {"rank 7, 8-bit", 7, 8},   {"rank 16, 8-bit", 16, 8},
          {"rank 24, half", 24, 16}, {"rank 24, 8-bit", 24, 8}, {"rank 31, 8-bit", 31, 8}};
}
void check_paper_size(const render::FidelityCase& c) {
  const Scene s = load_case(c);
  vdm::BakeParameters p = material::load_material(c.material).bake.parameters;
  p.texels = 128, p.azimuths = 32, p.polar_angles = 8, p.curvatures = 16;
  const vdm::ViewDependentTable table = vdm::bake_table(s.material->height_field(), p);
  std::uint64_t raw_bytes = 0;
  const auto results = measure(c, s, table, paper_settings(), raw_bytes);
  const Change* best = nullptr;
  for (const auto& [setting, change] : results)
    if (within_bounds(change) && (!best || change.bytes < best->bytes)) best = &change;
  ASSERT_NE(best, nullptr) << "no setting within 0.5 levels and 0.002 IoU";
  EXPECT_GE(double(raw_bytes) / double(best->bytes), 8.0);
}

using PaperSizeCompressionTest = test::GLTest;
TEST_F(PaperSizeCompressionTest, EightTimesSmallerWithinTheBoundsOnTheBricksSphere) {
  check_paper_size(orbit_cases().front());
}

class PaperSizeCompressionCases : public test::GLTest, public ::testing::WithParamInterface<render::FidelityCase> {};
TEST_P(PaperSizeCompressionCases, DISABLED_EightTimesSmallerWithinTheBounds) { check_paper_size(GetParam()); }

std::string case_name(const ::testing::TestParamInfo<render::FidelityCase>& info) {
  std::string n = info.param.name;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

INSTANTIATE_TEST_SUITE_P(ShippedCases, CompressionImageTest, ::testing::ValuesIn(orbit_cases()), case_name);
INSTANTIATE_TEST_SUITE_P(ShippedCases, PaperSizeCompressionCases, ::testing::ValuesIn(orbit_cases()), case_name);

}  // namespace
