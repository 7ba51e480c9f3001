// Golden images of engine-made tile coordinates (docs/TILING.md): the rivets material (symmetry
// 2) on the generated rounded box forced to tiling = "auto" (8 cones, about 250 turning seams), and
// bricks on Spot from ../shared/assets (skipped, saying why, when absent), each in vdm and in the
// tile view from two sides. They guard the tiling and the renderer together: a change in the
// cones, the cut, the rounding or the vertex stream shows here. Tolerance as for every golden
// (DESIGN 8): 5/255 per channel on all but 0.1% of the pixels; scripts/update-goldens.sh NAME
// promotes an actual after a person has looked at it.
#include "../gl/gl_test.h"

#include <mesotile/core/paths.h>
#include <mesotile/image/compare.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/scene_loader.h>

using namespace mesotile;

namespace {

void check_goldens(render::LoadedScene& loaded, const std::string& stem) {
  ASSERT_FALSE(loaded.tilings.empty());
  for (const auto& t : loaded.tilings) ASSERT_EQ(t.mode, tiling::TilingMode::Auto) << t.object;
  scene::DirectionalLight light;
  light.direction = scene::direction_from_angles(45.0f, 45.0f);
  const int w = 320, h = 240;
  for (const char* mode : {"vdm", "tile"})
    for (const float azimuth : {40.0f, 220.0f}) {
      const auto camera = scene::orbit_camera(loaded.renderer->bounds(), azimuth, 25.0f, 2.4f * loaded.renderer->bounds().radius());
      const auto frame = render::capture_offscreen({w, h, 1}, [&] {
        loaded.renderer->render(camera, light, w, h, *render::parse_render_mode(mode));
      });
      const std::string name = "auto-" + stem + "-" + mode + "-" + std::to_string(int(azimuth));
      const auto result = compare_with_golden(fs::path(MESOTILE_TEST_SOURCE_DIR) / "frame" / "golden" / (name + ".png"),
                                              render::png_values(frame.color),
                                              fs::path(MESOTILE_TEST_BINARY_DIR) / "frame" / "actual", name);
      EXPECT_TRUE(result.passed) << name << ": " << result.summary();
    }
}

}  // namespace

using AutoTilingFrameTest = test::GLTest;

TEST_F(AutoTilingFrameTest, RoundedBoxWithEngineMadeCoordinatesMatchesItsGoldens) {
  auto loaded = render::load_scene(paths::asset_dir() / "meshes" / "rounded_box.glb", paths::material_dir() / "rivets.toml", {},
                                   tiling::TilingMode::Auto, 0.25);
  check_goldens(loaded, "rivets-rounded_box");
}

TEST_F(AutoTilingFrameTest, SpotWithEngineMadeCoordinatesMatchesItsGoldens) {
  const auto dir = paths::shared_asset_dir();
  if (!dir) GTEST_SKIP() << "../shared/assets is absent (fresh clone): Spot is a third-party model";
  auto loaded = render::load_scene(*dir / "models/spot/spot_triangulated.gltf", paths::material_dir() / "bricks.toml");
  check_goldens(loaded, "bricks-spot");
}
