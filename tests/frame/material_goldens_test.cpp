// Golden images of every shipped material on the generated sphere and torus at the three views
// of their scene files (front, top, grazing), in the vdm mode, as mesotile-capture renders them.
// Tolerance (DESIGN 8): 5/255 per channel on all but 0.1% of the pixels. A failure writes
// build/tests/frame/actual/NAME.{actual,diff}.png; scripts/update-goldens.sh NAME promotes an
// actual after a person has looked at it.
#include "../gl/gl_test.h"

#include <mesotile/core/paths.h>
#include <mesotile/image/compare.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/scene_loader.h>

using namespace mesotile;

namespace {
struct GoldenCase {
  std::string material, mesh;
};
class MaterialGoldenTest : public test::GLTest, public ::testing::WithParamInterface<GoldenCase> {};
}  // namespace

TEST_P(MaterialGoldenTest, EveryViewMatchesItsGolden) {
  const auto& p = GetParam();
  auto loaded = render::load_scene(paths::asset_dir() / "scenes" / (p.material + "-" + p.mesh + ".toml"));
  const int w = 200, h = 150;
  for (const char* view : {"front", "top", "grazing"}) {
    const scene::Camera camera = loaded.camera(view);
    const auto frame = render::capture_offscreen({w, h, 1}, [&] {
      loaded.renderer->render(camera, loaded.description.light, w, h, *render::parse_render_mode("vdm"));
    });
    const std::string name = p.material + "-" + p.mesh + "-" + view;
    const auto result = compare_with_golden(fs::path(MESOTILE_TEST_SOURCE_DIR) / "frame" / "golden" / (name + ".png"),
                                            render::png_values(frame.color),
                                            fs::path(MESOTILE_TEST_BINARY_DIR) / "frame" / "actual", name);
    EXPECT_TRUE(result.passed) << name << ": " << result.summary();
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedMaterials, MaterialGoldenTest,
                         ::testing::Values(GoldenCase{"bricks", "uv_sphere"}, GoldenCase{"bricks", "torus"},
                                           GoldenCase{"weave", "uv_sphere"}, GoldenCase{"weave", "torus"},
                                           GoldenCase{"rivets", "uv_sphere"}, GoldenCase{"rivets", "torus"},
                                           GoldenCase{"pebbles", "uv_sphere"}, GoldenCase{"pebbles", "torus"}),
                         [](const auto& info) { return info.param.material + "_" + info.param.mesh; });
