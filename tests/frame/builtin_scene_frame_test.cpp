// Golden-image test of the built-in scene, rendered exactly as mesotile-capture renders it.
// Tolerance (DESIGN 8, Filament's presubmit policy on llvmpipe): max channel difference 5/255 on
// all but 0.1% of the pixels. A failure writes build/tests/frame/actual/NAME.{actual,diff}.png;
// scripts/update-goldens.sh promotes the actual after a person has looked at it.
#include "../gl/gl_test.h"

#include <mesotile/image/compare.h>
#include <mesotile/render/builtin_scene.h>
#include <mesotile/render/capture.h>

using namespace mesotile;

using FrameTest = test::GLTest;

TEST_F(FrameTest, BuiltinSceneMatchesGolden) {
  render::BuiltinScene scene;
  const scene::Camera camera = render::builtin_default_camera(scene.bounds());
  const scene::DirectionalLight light;  // DESIGN 10 default: from 45,45
  const int w = 320, h = 180;
  auto frame = render::capture_offscreen({w, h, 1}, [&] { scene.draw(camera, light, w, h); });
  const fs::path golden = fs::path(MESOTILE_TEST_SOURCE_DIR) / "frame" / "golden" / "builtin_scene.png";
  const fs::path actual_dir = fs::path(MESOTILE_TEST_BINARY_DIR) / "frame" / "actual";
  const auto result = compare_with_golden(golden, render::png_values(frame.color), actual_dir, "builtin_scene");
  EXPECT_TRUE(result.passed) << result.summary() << "; see " << actual_dir.string();
}
