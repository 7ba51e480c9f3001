// The model's own look with the tiled relief (docs/MATERIALS.md "The model's own look"): Spot
// from ../shared/assets (skipped, saying why, when absent) with materials/model-look/bricks.toml,
// which takes Spot's own diffuse texture through Spot's own UVs and the bricks' relief through
// engine-made tile coordinates. Three captures of one view, all with the same tile coordinates:
//   look      the shipped material (Spot's paint, the bricks' relief)
//   paint     Spot's paint on a flat height field (no relief): where the paint's patches are
//   bricks    the bricks' own albedo with the same relief: what the tiling material alone draws
//   (and the bricks' albedo on the flat height, to take the relief's light and shade apart)
// and a golden of `look` (5/255 on all but 0.1% of the pixels, as every golden).
#include "../gl/gl_test.h"

#include <mesotile/core/paths.h>
#include <mesotile/image/compare.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/scene_loader.h>

#include <algorithm>
#include <cmath>
#include <fstream>

using namespace mesotile;

namespace {

Image capture(const fs::path& model, const fs::path& material) {
  auto loaded = render::load_scene(model, material);
  EXPECT_EQ(loaded.tilings.at(0).mode, tiling::TilingMode::Auto);
  scene::DirectionalLight light;
  light.direction = scene::direction_from_angles(45.0f, 45.0f);
  const int w = 320, h = 240;
  const auto camera = scene::orbit_camera(loaded.renderer->bounds(), 40.0f, 20.0f, 2.0f * loaded.renderer->bounds().radius());
  return render::capture_offscreen({w, h, 1}, [&] { loaded.renderer->render(camera, light, w, h, *render::parse_render_mode("vdm")); })
      .color;
}

double luminance(const Image& im, int x, int y) {
  return 0.2126 * im.at(x, y, 0) + 0.7152 * im.at(x, y, 1) + 0.0722 * im.at(x, y, 2);
}

// A variant of the shipped material, written beside the scratch output: `textures` replaces its
// [textures] and, when `flat`, a constant height replaces the bricks' (no relief at all).
fs::path variant(const fs::path& dir, const std::string& name, const std::string& textures, bool flat) {
  const fs::path bricks = paths::material_dir() / ".." / "assets" / "textures";
  if (flat) write_png8(dir / "flat.png", Image(4, 4, 1, 1.0f));
  const fs::path file = dir / (name + ".toml");
  std::ofstream(file) << "name = \"" << name << "\"\n[mesostructure]\nheight_map = \""
                      << (flat ? (dir / "flat.png") : (bricks / "bricks_height.png")).lexically_normal().string()
                      << "\"\ndepth = 0.06\n[textures]\n" << textures
                      << "[tiling]\nmode = \"auto\"\ntile_size = 0.15\nsymmetry = 2\nalign = \"up\"\n"
                         "[shading]\nmodel = \"metallic-roughness\"\n";
  return file;
}

}  // namespace

using ModelLookFrameTest = test::GLTest;

TEST_F(ModelLookFrameTest, SpotKeepsItsOwnPaintUnderTheTiledRelief) {
  const auto shared = paths::shared_asset_dir();
  if (!shared) GTEST_SKIP() << "../shared/assets is absent (fresh clone): Spot is a third-party model";
  const fs::path spot = *shared / "models/spot/spot_triangulated.gltf";
  const fs::path dir = fs::path(MESOTILE_TEST_BINARY_DIR) / "scratch" / "model_look";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path bricks_albedo = (paths::material_dir() / ".." / "assets" / "textures" / "bricks_albedo.png").lexically_normal();

  const Image look = capture(spot, paths::material_dir() / "model-look" / "bricks.toml");
  const Image paint = capture(spot, variant(dir, "spot-paint", "albedo = \"model\"\norm_map = \"model\"\n", true));
  const Image bricks = capture(spot, variant(dir, "spot-bricks", "albedo = \"" + bricks_albedo.string() + "\"\n", false));
  const Image bricks_flat = capture(spot, variant(dir, "spot-bricks-flat", "albedo = \"" + bricks_albedo.string() + "\"\n", true));

  // Where the paint has its dark patches (the reference without relief): a pixel is a patch when
  // much darker than the cream around it, cream when near the bright end.
  std::vector<double> paint_lum;
  for (int y = 0; y < look.height; ++y)
    for (int x = 0; x < look.width; ++x)
      if (paint.at(x, y, 3) > 0.99f) paint_lum.push_back(luminance(paint, x, y));
  ASSERT_GT(paint_lum.size(), 10000u) << "Spot must fill the view";
  std::sort(paint_lum.begin(), paint_lum.end());
  const double bright = paint_lum[paint_lum.size() * 9 / 10];

  double sum[2][3] = {};  // [patch, cream][look, bricks, count]
  int coverage_look_vs_bricks = 0, coverage_look_vs_paint = 0, covered = 0;
  for (int y = 0; y < look.height; ++y)
    for (int x = 0; x < look.width; ++x) {
      const bool a = look.at(x, y, 3) > 0.5f, b = bricks.at(x, y, 3) > 0.5f, p = paint.at(x, y, 3) > 0.5f;
      coverage_look_vs_bricks += a != b;
      coverage_look_vs_paint += a != p;
      covered += a;
      if (!(a && b && p) || paint.at(x, y, 3) < 0.99f) continue;
      const double l = luminance(paint, x, y);
      const int k = l < 0.35 * bright ? 0 : l > 0.8 * bright ? 1 : -1;
      if (k < 0) continue;
      sum[k][0] += luminance(look, x, y);
      sum[k][1] += luminance(bricks, x, y);
      sum[k][2] += 1;
    }
  ASSERT_GT(sum[0][2], 500) << "the view must show Spot's dark patches";
  ASSERT_GT(sum[1][2], 5000);
  const double look_ratio = (sum[0][0] / sum[0][2]) / (sum[1][0] / sum[1][2]);
  const double bricks_ratio = (sum[0][1] / sum[0][2]) / (sum[1][1] / sum[1][2]);
  std::printf("patch / cream luminance: look %.3f, bricks alone %.3f (%d patch, %d cream pixels)\n", look_ratio, bricks_ratio,
              int(sum[0][2]), int(sum[1][2]));
  std::printf("coverage differing: look vs bricks %d, look vs flat paint %d of %d pixels\n", coverage_look_vs_bricks,
              coverage_look_vs_paint, covered);
  // The paint's patches are dark in the look (Spot's texture through Spot's UVs), far darker
  // than the tiling material alone draws them, whose bricks know nothing of them: there only the
  // light dims the patch pixels (more of them face away from it in this view: measured 0.645).
  EXPECT_LT(look_ratio, 0.4 * bricks_ratio);
  EXPECT_GT(bricks_ratio, 0.5);
  EXPECT_LT(bricks_ratio, 1.4);
  // Silhouettes are the relief's: the same coverage as the bricks material (same height field,
  // same tile coordinates; 0.1% for the alpha-to-coverage rounding), unlike the flat paint's.
  EXPECT_LE(coverage_look_vs_bricks, covered / 1000);
  EXPECT_GT(coverage_look_vs_paint, 100) << "the relief must change the silhouette";

  // Relief shading: within the cream, the look's light and shade (what the relief adds to its
  // flat version, look / paint) follow the bricks material's (bricks / its flat version): the same
  // self-shadows and bumps. Correlation over the pixels all four captures cover.
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  int n = 0;
  for (int y = 0; y < look.height; ++y)
    for (int x = 0; x < look.width; ++x) {
      if (look.at(x, y, 3) < 0.99f || bricks.at(x, y, 3) < 0.99f || paint.at(x, y, 3) < 0.99f || bricks_flat.at(x, y, 3) < 0.99f)
        continue;
      const double p = luminance(paint, x, y);
      if (p < 0.8 * bright) continue;
      const double a = luminance(look, x, y) / std::max(p, 1e-3);
      const double b = luminance(bricks, x, y) / std::max(luminance(bricks_flat, x, y), 1e-3);
      sx += a;
      sy += b;
      sxx += a * a;
      syy += b * b;
      sxy += a * b;
      ++n;
    }
  const double cov = sxy / n - sx / n * sy / n;
  const double correlation = cov / std::sqrt((sxx / n - sx / n * sx / n) * (syy / n - sy / n * sy / n));
  std::printf("relief shading: correlation of look / paint with bricks / flat bricks %.3f over %d pixels\n", correlation, n);
  EXPECT_GT(correlation, 0.8);

  const auto result = compare_with_golden(fs::path(MESOTILE_TEST_SOURCE_DIR) / "frame" / "golden" / "model-look-spot-vdm-40.png",
                                          render::png_values(look), fs::path(MESOTILE_TEST_BINARY_DIR) / "frame" / "actual",
                                          "model-look-spot-vdm-40");
  EXPECT_TRUE(result.passed) << result.summary();
}
