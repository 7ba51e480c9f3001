// VDM refinement (features.refine_steps, docs/VDM.md "Refinement"): from the table's hit, a few
// steps along the view ray and the light ray on the full-resolution height map. Tables here are
// deliberately wrong (scaled) or coarse, so that what the refinement gains is measurable.
#include "gl_test.h"

#include <mesotile/core/paths.h>
#include <mesotile/geometry/procedural.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/scene_loader.h>
#include <mesotile/render/surface_renderer.h>
#include <mesotile/vdm/bake.h>
#include <mesotile/vdm/compression.h>
#include <mesotile/vdm/view_dependent_table.h>

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

using namespace mesotile;

namespace {

// A 4x4-texel table whose distance depends on (theta, c) only: `distance(theta, c)` (tile units),
// every ray a hit.
vdm::ViewDependentTable uniform_table(double depth, int n_theta, int n_c, double c_max,
                                      const std::function<double(double, double)>& distance) {
  vdm::ViewDependentTable t;
  t.dims = {4, 4, n_theta, 8, n_c};
  t.depth = depth;
  t.max_polar_angle = 88.0 * M_PI / 180.0;
  t.curvature_max = c_max;
  t.theta = vdm::polar_angle_samples(n_theta, t.max_polar_angle);
  t.phi = vdm::azimuth_samples(8);
  t.curvature = n_c > 1 ? vdm::curvature_samples(n_c, c_max) : std::vector<double>{0.0};
  t.distance.resize(t.dims.samples());
  t.coverage.assign(t.dims.samples(), 1);
  t.theta_max.assign(t.dims.theta_max_samples(), float(M_PI / 2));
  for (int c = 0; c < n_c; ++c)
    for (int th = 0; th < n_theta; ++th)
      for (int p = 0; p < 8; ++p)
        for (int y = 0; y < 4; ++y)
          for (int x = 0; x < 4; ++x) t.distance[t.index(x, y, th, p, c)] = float(distance(t.theta[th], t.curvature[c]));
  return t;
}

// A height map texture (R32F, mipmapped, as GpuMaterial uploads it) of n x n texels.
render::Texture height_texture(int n, const std::function<float(double, double)>& height) {
  std::vector<float> values(std::size_t(n) * std::size_t(n));
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) values[std::size_t(y) * std::size_t(n) + std::size_t(x)] = height((x + 0.5) / n, (y + 0.5) / n);
  render::TextureDesc desc;
  desc.format = render::TextureFormat::R32F;
  desc.width = desc.height = n;
  desc.mipmaps = true;
  return render::Texture(desc, values.data(), 1);
}

struct Frame {
  int w = 0, h = 0;
  Image color;
};

Frame render_plane(render::SurfaceRenderer& renderer, const render::GpuMesh& mesh, const scene::Camera& camera,
                   const render::SurfaceMaps& maps, const render::SurfaceParams& params, render::SurfaceMode mode,
                   render::DebugView view, int w, int h, const scene::DirectionalLight& light = {}) {
  auto frame = render::capture_offscreen({w, h, 1, true}, [&] {
    glClearColor(-1, -1, -1, 0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    renderer.begin_frame(camera, light, w, h);
    renderer.draw(mesh, glm::mat4(1.0f), maps, params, mode, view);
  });
  return {w, h, std::move(frame.color)};
}

// Largest error of the hit tile position against the plane lowered by `delta` (tile units) over
// the covered pixels of a TileCoordinates frame of the 8 m test plane with 4 m tiles.
double plane_hit_error(const Frame& f, const scene::Camera& camera, double delta, float repeat, int* checked = nullptr) {
  const float drop = float(delta) / repeat;
  double worst = 0;
  int n = 0;
  for (int py = 1; py < f.h; py += 3)
    for (int px = 1; px < f.w; px += 3) {
      if (f.color.at(px, py, 3) == 0.0f) continue;
      const glm::vec3 dir = test::pixel_ray(camera, px, py, f.w, f.h);
      const glm::vec3 q = camera.eye + dir * ((-drop - camera.eye.y) / dir.y);
      const glm::vec2 expected = (glm::vec2(q.x, q.z) + 4.0f) * repeat;
      worst = std::max({worst, std::abs(double(f.color.at(px, py, 0)) - expected.x),
                        std::abs(double(f.color.at(px, py, 1)) - expected.y)});
      ++n;
    }
  if (checked) *checked = n;
  return worst;
}

// High-frequency statistics of an object's image, in 8-bit sRGB levels of luminance (Rec. 709
// weights), over the pixels whose 5x5 neighbourhood the object covers entirely (the outline's
// step left out): the mean of |Y - the mean of its 8 neighbours| and the fraction of pixels where
// that exceeds 40 levels (isolated bright or dark pixels: speckles).
struct HighFrequency {
  double mean = 0, speckles = 0;
  int pixels = 0;
};
HighFrequency high_frequency(const Image& linear) {
  const Image v = render::png_values(linear);
  auto y = [&](int x, int yy) { return 255.0 * (0.2126 * v.at(x, yy, 0) + 0.7152 * v.at(x, yy, 1) + 0.0722 * v.at(x, yy, 2)); };
  auto covered = [&](int x, int yy) {
    for (int j = -2; j <= 2; ++j)
      for (int i = -2; i <= 2; ++i)
        if (linear.at(x + i, yy + j, 3) <= 0.0f) return false;
    return true;
  };
  HighFrequency h;
  int speckles = 0;
  for (int yy = 2; yy < linear.height - 2; ++yy)
    for (int x = 2; x < linear.width - 2; ++x) {
      if (!covered(x, yy)) continue;
      double around = 0;
      for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i)
          if (i || j) around += y(x + i, yy + j);
      const double d = std::abs(y(x, yy) - around / 8.0);
      h.mean += d;
      speckles += d > 40.0;
      ++h.pixels;
    }
  if (h.pixels) {
    h.mean /= h.pixels;
    h.speckles = double(speckles) / h.pixels;
  }
  return h;
}

scene::Camera plane_camera() {
  scene::Camera camera;
  camera.eye = {0.3f, 1.2f, 2.0f};  // polar angles from about 30 to 80 degrees
  camera.near_plane = 0.1f;
  camera.far_plane = 20.0f;
  return camera;
}

// The unit sphere with its exact curvature tensor (k = 1/r in both directions) and 1 m tiles.
geometry::TriangleMesh unit_sphere() {
  auto mesh = geometry::make_uv_sphere(1.0f, 128, 64);
  mesh.curvatures.assign(mesh.vertex_count(), glm::vec3(1.0f, 0.0f, 1.0f));  // k = 1/r
  mesh.tile_scales.assign(mesh.vertex_count(), 1.0f);
  return mesh;
}

// A plane of constant depth delta under 4 m tiles (nothing fades) and a one-slice table that
// puts the hit at `scale` times the true distance delta / cos(theta): the frames (debug view of
// the hit's tile coordinates and depth) of the table alone and refined by `steps`.
struct ConstantDepthPlane {
  static constexpr double depth = 0.1, delta = 0.05;
  render::SurfaceRenderer renderer;
  render::GpuMesh plane{test::test_plane(8.0f)};
  render::Texture height = height_texture(4, [](double, double) { return float(1.0 - delta / depth); });
  scene::Camera camera = plane_camera();
  render::SurfaceParams params;
  ConstantDepthPlane() {
    params.depth = float(depth);
    params.repeat = 0.25f;
  }
  std::pair<Frame, Frame> alone_and_refined(double scale, int steps) {
    const render::GpuViewDependentTable table(
        uniform_table(depth, 32, 1, 0.0, [&](double theta, double) { return scale * delta / std::cos(theta); }));
    const render::SurfaceMaps maps{nullptr, nullptr, &height, &table};
    auto frame = [&](int n) {
      params.refine_steps = n;
      return render_plane(renderer, plane, camera, maps, params, render::SurfaceMode::Vdm, render::DebugView::TileCoordinates, 64, 48);
    };
    Frame alone = frame(0);
    return {std::move(alone), frame(steps)};
  }
};

}  // namespace

using VdmRefineTest = test::GLTest;

// Constant depth delta: the exact hit is the plane moved down by delta, offset delta tan(theta)
// (DESIGN 8). A table 20% too far or 15% too near misses it by that much; refined on the height
// map (constant: the gap is linear in t, so the secant step is exact) it lands on it. With 0 steps
// the output is the table's alone: the hit of the table's (wrong) depth.
TEST_F(VdmRefineTest, RefinementLandsOnTheConstantDepthPlaneThatAWrongTableMisses) {
  ConstantDepthPlane setup;
  const double delta = setup.delta;
  const auto& camera = setup.camera;
  const auto& params = setup.params;
  for (double scale : {1.2, 0.85}) {
    const auto [alone, refined] = setup.alone_and_refined(scale, 4);
    int checked = 0;
    // 0 steps: exactly the table's plane (at delta * scale), within the tolerance of
    // VdmRenderTest.ConstantDepthPlaneIsThePlaneMovedDownByDelta (32 polar samples, 16-bit storage).
    EXPECT_LT(plane_hit_error(alone, camera, scale * delta, params.repeat, &checked), 2e-3) << "scale " << scale;
    EXPECT_GT(checked, 200);
    const double table_error = plane_hit_error(alone, camera, delta, params.repeat);
    const double refined_error = plane_hit_error(refined, camera, delta, params.repeat);
    // The table misses by (scale - 1) delta tan(theta): at least 0.15 x 0.05 x tan(30 deg) = 4e-3.
    EXPECT_GT(table_error, 4e-3) << "scale " << scale;
    // Refined: float arithmetic of the secant step and the 32-bit height map (measured 1e-5 to 1e-4).
    EXPECT_LT(refined_error, 5e-4) << "scale " << scale;
    for (int py = 1; py < 48; py += 3)
      for (int px = 1; px < 64; px += 3)
        if (refined.color.at(px, py, 3) > 0.0f) {
          EXPECT_NEAR(refined.color.at(px, py, 2), delta, 2e-4) << px << "," << py;
        }
  }
}

// A table nearer than its bracket reaches (half the true distance, as a 64-texel table gives next
// to a channel narrower than its texels: the facade's grout): the ray is above the surface over the
// whole bracket [0.75 d - w0, 1.25 d + w0], so the hit lies beyond it and the refinement takes its
// far end, the deepest point the ray is known to reach, not the table's d. Here the far end is
// (0.625 delta + 0.15 depth) / cos(theta) = 0.925 of the true distance: the hit error falls from
// 0.5 delta tan(theta) to 0.075 delta tan(theta), and the hit stays above the true plane.
TEST_F(VdmRefineTest, ATableTooNearForItsBracketTakesTheBracketsFarEnd) {
  ConstantDepthPlane setup;
  const double delta = setup.delta;
  const auto& camera = setup.camera;
  const auto& params = setup.params;
  const auto [alone, refined] = setup.alone_and_refined(0.5, 2);
  int checked = 0;
  const double table_error = plane_hit_error(alone, camera, delta, params.repeat, &checked);
  EXPECT_GT(checked, 200);
  const double refined_error = plane_hit_error(refined, camera, delta, params.repeat);
  // 0.5 x 0.05 x tan(30 deg) = 0.014 at least for the table; refined 0.15 of the table's.
  EXPECT_GT(table_error, 0.014);
  EXPECT_LT(refined_error, 0.2 * table_error);
  for (int py = 1; py < 48; py += 3)
    for (int px = 1; px < 64; px += 3)
      if (refined.color.at(px, py, 3) > 0.0f) {
        // The hit's depth: the far end's 0.925 delta (within the 16-bit table's rounding), never past delta.
        EXPECT_NEAR(refined.color.at(px, py, 2), 0.925 * delta, 1e-3) << px << "," << py;
      }
}

// The curved case (DESIGN 3's circle): on a sphere of constant depth delta, the table 15% too far
// puts hits below delta; refined along the circle of curvature c they come back to depth delta.
TEST_F(VdmRefineTest, RefinedHitsOnAConstantDepthSphereLieAtDepthDelta) {
  render::SurfaceRenderer renderer;
  const render::GpuMesh sphere(unit_sphere());
  const double depth = 0.2, delta = 0.1;
  render::SurfaceParams params;
  params.depth = float(depth);
  params.repeat = 4.0f;  // c = k s = 0.25 tile units
  const render::Texture height = height_texture(4, [&](double, double) { return float(1.0 - delta / depth); });
  // The exact convex distance to depth delta (vdm_render_test.cpp), 15% too far; rays that miss
  // the inner circle (near the rim) are left out below by their polar angle.
  const render::GpuViewDependentTable table(uniform_table(depth, 32, 5, 1.0, [&](double theta, double c) {
    const double ct = std::cos(theta);
    if (std::abs(c) < 1e-12) return 1.15 * delta / ct;
    const double R = 1.0 / std::abs(c);
    const double disc = R * R * ct * ct - (2.0 * R * delta - delta * delta);
    return c > 0 && disc >= 0 ? 1.15 * (R * ct - std::sqrt(disc)) : 1.15 * delta / ct;
  }));
  const render::SurfaceMaps maps{nullptr, nullptr, &height, &table};
  scene::Camera camera;
  camera.eye = {0, 0, 4};
  camera.near_plane = 1.0f;
  camera.far_plane = 10.0f;
  const int w = 160, h = 160;
  const Frame theta = render_plane(renderer, sphere, camera, maps, params, render::SurfaceMode::Vdm, render::DebugView::Theta, w, h);
  double worst_table = 0, worst_refined = 0;
  int checked = 0;
  for (int steps : {0, 4}) {
    params.refine_steps = steps;
    const Frame f = render_plane(renderer, sphere, camera, maps, params, render::SurfaceMode::Vdm,
                                 render::DebugView::TileCoordinates, w, h);
    for (int py = 0; py < h; py += 2)
      for (int px = 0; px < w; px += 2) {
        // Polar angles up to 60 degrees: every such ray hits the inner sphere (asin(1 - delta c) = 76 deg).
        if (f.color.at(px, py, 3) == 0.0f || theta.color.at(px, py, 0) * 90.0f > 60.0f) continue;
        const double error = std::abs(double(f.color.at(px, py, 2)) - delta);
        (steps == 0 ? worst_table : worst_refined) = std::max(steps == 0 ? worst_table : worst_refined, error);
        checked += steps;
      }
  }
  std::printf("constant-depth sphere: worst hit depth error, table %.5f, refined %.6f (%d pixels)\n", worst_table, worst_refined, checked / 4);
  EXPECT_GT(checked, 4 * 1000);
  EXPECT_GT(worst_table, 0.01);  // 15% of d, times cos(theta)
  // Refined: the secant step on the circle's (slightly non-linear) gap over a step of the bracket
  // (measured 2e-5 to 3e-4 of a tile).
  EXPECT_LT(worst_refined, 1e-3);
}

// Self-shadow of a ridge (a wall of height depth along tile y, 0.25 tile wide) on its floor, light
// at 45 degrees across it: the floor is in shadow for depth tan(45) = depth tile units behind the
// ridge. A coarse table (8 texels, 4 polar angles) puts the shadow's edges off by up to a texel;
// refined on the height map, 5 times fewer floor pixels are wrong.
TEST_F(VdmRefineTest, RefinedSelfShadowOfARidgeMatchesItsAnalyticExtent) {
  render::SurfaceRenderer renderer;
  render::GpuMesh plane(test::test_plane(8.0f));
  const double depth = 0.1;
  auto ridge = [](double x, double) { return float(x >= 0.375 && x < 0.625 ? 1.0 : 0.0); };
  const int n = 128;
  std::vector<float> values(std::size_t(n) * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) values[std::size_t(y) * n + std::size_t(x)] = ridge((x + 0.5) / n, 0);
  const vdm::HeightField field(n, n, values);
  vdm::BakeParameters bake;
  bake.texels = 8;
  bake.polar_angles = 4;
  bake.azimuths = 16;
  bake.curvatures = 1;
  bake.depth = depth;
  const render::GpuViewDependentTable table(vdm::bake_table(field, bake));
  const render::Texture height = height_texture(n, ridge);
  const render::SurfaceMaps maps{nullptr, nullptr, &height, &table};
  render::SurfaceParams params;
  params.depth = float(depth);
  params.repeat = 0.25f;
  params.ambient = 0.1f;
  params.specular = 0.0f;
  params.self_shadows = 1;  // hard: lit or not
  scene::Camera camera;
  camera.eye = {0.0f, 6.0f, 0.001f};  // straight down: the view's hits sit below their fragments
  camera.near_plane = 0.5f;
  camera.far_plane = 20.0f;
  scene::DirectionalLight light;
  light.direction = glm::normalize(glm::vec3(1.0f, 1.0f, 0.0f));  // from tile +x, 45 degrees up
  const int w = 200, h = 200;
  const Frame where = render_plane(renderer, plane, camera, maps, params, render::SurfaceMode::Vdm,
                                   render::DebugView::TileCoordinates, w, h, light);
  auto wrong_fraction = [&](int steps) {
    params.refine_steps = steps;
    const Frame shaded = render_plane(renderer, plane, camera, maps, params, render::SurfaceMode::Vdm, render::DebugView::None, w, h, light);
    int floor = 0, wrong = 0;
    for (int py = 0; py < h; ++py)
      for (int px = 0; px < w; ++px) {
        if (where.color.at(px, py, 3) == 0.0f || where.color.at(px, py, 2) < 0.9f * depth) continue;  // floor only
        const double x = where.color.at(px, py, 0) - std::floor(where.color.at(px, py, 0));
        // In shadow: x in (0.375 - depth, 0.375); pixels within 0.01 tile (1.6 px) of an edge are left out.
        if (std::abs(x - 0.375) < 0.01 || std::abs(x - (0.375 - depth)) < 0.01) continue;
        const bool shadow_expected = x > 0.375 - depth && x < 0.375;
        const bool shadowed = shaded.color.at(px, py, 0) < 0.3f;  // lit: 0.1 + 0.71; shadow: 0.1
        ++floor;
        wrong += shadowed != shadow_expected;
      }
    EXPECT_GT(floor, 10000);
    return double(wrong) / std::max(floor, 1);
  };
  const double table_alone = wrong_fraction(0), refined = wrong_fraction(4);
  // Measured: table alone 0.112, refined 0.020 (what is left: floor just short of the far shadow
  // edge, where the table says lit and the ridge's corner lies before the bracket around its d_l).
  EXPECT_GT(table_alone, 0.05);
  EXPECT_LT(refined, 0.03);
  EXPECT_LT(refined, 0.25 * table_alone);
  std::printf("ridge self-shadow: wrong floor pixels, table alone %.4f, refined %.4f\n", table_alone, refined);
}

// The compressed table (vdm-compressed) and the raw one start the refinement from different
// distances; refined, both land on the same height field: their hits agree far better than the
// tables' own.
TEST_F(VdmRefineTest, CompressedAndRawAgreeOnceRefined) {
  render::SurfaceRenderer renderer;
  render::GpuMesh plane(test::test_plane(8.0f));
  const double depth = 0.1;
  const int n = 128;
  auto bumps = [](double x, double y) {
    return float(0.5 + 0.25 * std::sin(2 * M_PI * 2 * x) * std::cos(2 * M_PI * 3 * y) + 0.2 * std::sin(2 * M_PI * (x + y)));
  };
  std::vector<float> values(std::size_t(n) * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) values[std::size_t(y) * n + std::size_t(x)] = bumps((x + 0.5) / n, (y + 0.5) / n);
  vdm::BakeParameters bake;
  bake.texels = 32;
  bake.curvatures = 1;
  bake.depth = depth;
  const auto baked = vdm::bake_table(vdm::HeightField(n, n, values), bake);
  const render::GpuViewDependentTable raw(baked);
  vdm::CompressionOptions options;
  options.rank = 4;
  const render::GpuViewDependentTable compressed(baked, vdm::compress_table(baked, options));
  const render::Texture height = height_texture(n, bumps);
  render::SurfaceParams params;
  params.depth = float(depth);
  params.repeat = 0.25f;
  const auto camera = plane_camera();
  auto mean_difference = [&](int steps) {
    params.refine_steps = steps;
    const Frame a = render_plane(renderer, plane, camera, {nullptr, nullptr, &height, &raw}, params, render::SurfaceMode::Vdm,
                                 render::DebugView::TileCoordinates, 96, 72);
    const Frame b = render_plane(renderer, plane, camera, {nullptr, nullptr, &height, nullptr, &compressed}, params,
                                 render::SurfaceMode::VdmCompressed, render::DebugView::TileCoordinates, 96, 72);
    double sum = 0;
    int count = 0;
    for (int py = 0; py < 72; ++py)
      for (int px = 0; px < 96; ++px)
        if (a.color.at(px, py, 3) > 0.0f && b.color.at(px, py, 3) > 0.0f) {
          sum += std::abs(a.color.at(px, py, 0) - b.color.at(px, py, 0)) + std::abs(a.color.at(px, py, 1) - b.color.at(px, py, 1));
          ++count;
        }
    EXPECT_GT(count, 3000);
    return sum / std::max(count, 1);
  };
  const double tables = mean_difference(0), refined = mean_difference(4);
  std::printf("raw vs compressed, mean hit difference (tile units): tables %.5f, refined %.5f\n", tables, refined);
  EXPECT_LT(refined, 0.5 * tables);
  EXPECT_LT(refined, 2e-3);
}

// Minified refinement must not speckle (docs/VDM.md "Refinement"): pebbles on the sphere at
// 200x150 (the frame goldens' size; a pixel covers about 6 height texels, so the refined hit lies
// on the height map prefiltered to the pixel) with the shadow map on. The shadow map's casters
// refine at the light's footprint (finer here), so a receiver on the camera's blurred height field
// sat below the caster's pebble tops: isolated dark pixels. Measured before the receiver was
// lifted to the caster's surface (vdm.frag): mean 19.9-22.4 levels and 12-15% of the pixels past
// 40 levels refined, against the table alone's 13.8-15.0 and 4.4-6.2%; after: 11.1-12.6 and
// 2.5-3.7%. The refined image must stay within a bound of the table alone's.
TEST_F(VdmRefineTest, MinifiedRefinedPebblesAreAsSmoothAsTheTableAlone) {
  auto loaded = render::load_scene(paths::asset_dir() / "scenes" / "pebbles-uv_sphere.toml");
  ASSERT_EQ(loaded.materials.size(), 1u);
  render::GpuMaterial& material = *loaded.materials.begin()->second;
  const render::SurfaceParams shipped = material.params();
  ASSERT_GT(shipped.refine_steps, 0);
  const int w = 200, h = 150;
  for (const char* view : {"front", "top", "grazing"}) {
    const scene::Camera camera = loaded.camera(view);
    auto frame = [&](int steps) {
      material.params().refine_steps = steps;
      loaded.renderer->invalidate_shadows();
      return render::capture_offscreen({w, h, 1}, [&] {
        loaded.renderer->render(camera, loaded.description.light, w, h, *render::parse_render_mode("vdm"));
      }).color;
    };
    const HighFrequency alone = high_frequency(frame(0)), refined = high_frequency(frame(shipped.refine_steps));
    material.params() = shipped;
    std::printf("%s: high frequency (levels) table alone %.2f, %.4f speckled; refined %.2f, %.4f speckled (%d pixels)\n", view,
                alone.mean, alone.speckles, refined.mean, refined.speckles, refined.pixels);
    EXPECT_GT(refined.pixels, 3000) << view;
    EXPECT_LT(refined.mean, 1.1 * alone.mean) << view;
    EXPECT_LT(refined.speckles, std::max(1.5 * alone.speckles, 0.002)) << view;
  }
}

// Silhouette refinement (docs/VDM.md "Refinement"): a sphere of constant depth delta has its
// outline at radius r - delta s (DESIGN 8). A table that never misses (every coverage 1, as a
// table clamps a curvature beyond its curvature_max flatter than it is) puts it at r; with
// refinement the curved ray on the height map decides where a miss is possible, and the outline
// comes back to r - delta s.
TEST_F(VdmRefineTest, RefinedSilhouetteOfAConstantDepthSphereIsTheInnerSphere) {
  render::SurfaceRenderer renderer;
  const render::GpuMesh sphere(unit_sphere());
  const double depth = 0.2, delta = 0.15;
  render::SurfaceParams params;
  params.depth = float(depth);
  params.repeat = 2.0f;  // s = 0.5 m per tile, c = k s = 0.5 tile units
  const float inner = float(1.0 - delta * 0.5);
  const render::Texture height = height_texture(4, [&](double, double) { return float(1.0 - delta / depth); });
  const render::GpuViewDependentTable table(uniform_table(depth, 16, 5, 0.1, [&](double theta, double) { return delta / std::cos(theta); }));
  const render::SurfaceMaps maps{nullptr, nullptr, &height, &table};
  scene::Camera camera;
  camera.eye = {0, 0, 4};
  camera.near_plane = 1.0f;
  camera.far_plane = 10.0f;
  const int w = 200, h = 200;
  auto hits = [&](const glm::vec3& dir, float radius) {  // the ray from the eye meets the sphere of this radius
    const float b = glm::dot(camera.eye, dir), q = glm::dot(camera.eye, camera.eye) - radius * radius;
    return b * b - q >= 0.0f;
  };
  int ring = 0;
  auto wrong = [&](int steps) {
    params.refine_steps = steps;
    const Frame f = render_plane(renderer, sphere, camera, maps, params, render::SurfaceMode::Vdm, render::DebugView::TileCoordinates, w, h);
    int n = 0;
    ring = 0;
    for (int py = 0; py < h; ++py)
      for (int px = 0; px < w; ++px) {
        const glm::vec3 dir = test::pixel_ray(camera, px, py, w, h);
        const bool expected = hits(dir, inner), covered = f.color.at(px, py, 3) > 0.0f;
        ring += hits(dir, 1.0f) && !expected;
        n += covered != expected;
      }
    return n;
  };
  const int table_alone = wrong(0), refined = wrong(4);
  std::printf("constant-depth sphere outline: wrong pixels, table alone %d, refined %d (ring between r - delta s and r: %d)\n",
              table_alone, refined, ring);
  EXPECT_GT(ring, 300);
  EXPECT_GT(table_alone, ring / 2);  // the table alone covers the ring
  // Refined: the outline pixels whose centre lies within the 8 samples' spacing of the tangent ray.
  EXPECT_LT(refined, ring / 8);
}
