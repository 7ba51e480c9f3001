// The `vdm-compressed` mode against `vdm` (raw) on a baked table: the compressed GPU path
// (gpu_vdm_table.h, vdm_lookup.glsl) reconstructs d = sum_k W_k E_k with the raw path's
// interpolation, and takes silhouettes from theta_max.
#include "gl_test.h"

#include <mesotile/geometry/procedural.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/surface_renderer.h>
#include <mesotile/vdm/bake.h>
#include <mesotile/vdm/compression.h>

#include <epoxy/gl.h>

#include <cmath>
#include <numbers>

using namespace mesotile;

namespace {

vdm::HeightField wavy(int n) {
  std::vector<float> v(std::size_t(n) * n);
  const double tau = 2 * std::numbers::pi;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      v[std::size_t(j) * n + i] = float(0.5 + 0.3 * std::sin(tau * i / n) * std::cos(tau * 2 * j / n) + 0.15 * std::sin(tau * 3 * (i + j) / n));
  return vdm::HeightField(n, n, std::move(v));
}

struct Compared {
  double iou = 0;         // of the two coverage masks
  double mean_error = 0;  // mean |rgb| difference of the hit tile coordinates and depth where both cover
};

}  // namespace

using VdmCompressedTest = test::GLTest;

TEST_F(VdmCompressedTest, CompressedRenderMatchesTheRawRender) {
  vdm::BakeParameters p;
  p.texels = 16;
  p.polar_angles = 8;
  p.azimuths = 8;
  p.curvatures = 5;
  p.depth = 0.08;
  const vdm::ViewDependentTable table = vdm::bake_table(wavy(64), p);
  const render::GpuViewDependentTable raw(table);

  render::SurfaceRenderer renderer;
  auto mesh = geometry::make_uv_sphere(1.0f, 96, 48);
  mesh.curvatures.assign(mesh.vertex_count(), glm::vec3(1.0f, 0.0f, 1.0f));
  mesh.tile_scales.assign(mesh.vertex_count(), 1.0f);
  render::GpuMesh sphere(mesh);
  render::SurfaceParams params;
  params.depth = float(p.depth);
  params.repeat = 4.0f;
  params.self_shadows = 0;
  scene::Camera camera;
  camera.eye = {0, 0.5f, 3.5f};
  camera.near_plane = 1.0f;
  camera.far_plane = 10.0f;
  const int w = 160, h = 160;
  auto render_with = [&](const render::GpuViewDependentTable& t, render::SurfaceMode mode) {
    render::SurfaceMaps maps;
    (mode == render::SurfaceMode::Vdm ? maps.vdm : maps.vdm_compressed) = &t;
    return render::capture_offscreen({w, h, 1, true}, [&] {
             glClearColor(0, 0, 0, 0);
             glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
             renderer.begin_frame(camera, {}, w, h);
             renderer.draw(sphere, glm::mat4(1.0f), maps, params, mode, render::DebugView::TileCoordinates);
           }).color;
  };
  const auto reference = render_with(raw, render::SurfaceMode::Vdm);
  auto compare = [&](const render::GpuViewDependentTable& t) {
    const auto image = render_with(t, render::SurfaceMode::VdmCompressed);
    std::size_t both = 0, either = 0;
    double error = 0;
    for (int i = 0; i < w * h; ++i) {
      const float* a = &reference.pixels[std::size_t(i) * 4];
      const float* b = &image.pixels[std::size_t(i) * 4];
      const bool ca = a[3] > 0.5f, cb = b[3] > 0.5f;
      either += ca || cb;
      if (!(ca && cb)) continue;
      ++both;
      // tile x, y differ by whole tiles across the sphere's UV seam: compare them modulo 1
      for (int ch = 0; ch < 2; ++ch) {
        const double d = std::abs(a[ch] - b[ch]);
        error += std::min(d, std::abs(d - std::round(d)));
      }
      error += std::abs(a[2] - b[2]) / p.depth;  // hit depth, as a fraction of depth
    }
    return Compared{double(both) / double(std::max<std::size_t>(either, 1)), error / double(std::max<std::size_t>(both, 1)) / 3};
  };

  // The largest rank 4 layers hold (14 components + 2 convex slices' theta_max): close to the raw
  // d; silhouettes from theta_max instead of interpolated coverage move the outline by a pixel.
  vdm::CompressionOptions full;
  full.rank = 14;
  const render::GpuViewDependentTable exact(table, vdm::compress_table(table, full));
  EXPECT_EQ(exact.fetches_per_lookup(), 12);
  const Compared e = compare(exact);
  EXPECT_GT(e.iou, 0.98);
  EXPECT_LT(e.mean_error, 0.01);

  // The production rank (what GpuMaterial uploads: 6 components + 2 theta_max = 2 layers, 6 fetches).
  vdm::CompressionOptions production;
  production.rank = 6;
  const render::GpuViewDependentTable small(table, vdm::compress_table(table, production));
  EXPECT_EQ(small.fetches_per_lookup(), 6);
  EXPECT_LE(small.fetches_per_lookup(), raw.fetches_per_lookup());
  const Compared s = compare(small);
  EXPECT_GT(s.iou, 0.97);
  EXPECT_LT(s.mean_error, 0.03);
  EXPECT_LT(small.gpu_bytes() * 3, raw.gpu_bytes());
  std::printf("rank %d: IoU %.4f, mean error %.4f; rank 6: IoU %.4f, mean error %.4f; GPU bytes raw %zu, rank 6 %zu\n",
              full.rank, e.iou, e.mean_error, s.iou, s.mean_error, raw.gpu_bytes(), small.gpu_bytes());
}
