// Golden images of the tile debug view (render::DebugView::Tile, docs/RENDERING.md): the bricks
// material on the generated torus, front and top views of its scene file, in vdm ("tile") and in
// pom ("tile-pom", the same view in another mode), with two cones marked at mesh vertices, one
// facing the front camera and one further round (the torus's own tiling has none; these stand in
// for a tiling's cones, through SceneObject::cones as the scene loader fills it). Tolerance as
// for every golden (DESIGN 8): 5/255 per channel on all but 0.1% of the pixels;
// scripts/update-goldens.sh NAME promotes an actual after a person has looked at it.
#include "../gl/gl_test.h"

#include <mesotile/core/paths.h>
#include <mesotile/image/compare.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/scene_loader.h>

using namespace mesotile;

namespace {

// The vertex of `mesh` furthest along `direction`.
glm::vec3 extreme_vertex(const geometry::TriangleMesh& mesh, glm::vec3 direction) {
  glm::vec3 best = mesh.positions.front();
  for (const auto& p : mesh.positions)
    if (glm::dot(p, direction) > glm::dot(best, direction)) best = p;
  return best;
}

}  // namespace

using TileViewFrameTest = test::GLTest;

TEST_F(TileViewFrameTest, TorusTileViewMatchesItsGoldens) {
  auto loaded = render::load_scene(paths::asset_dir() / "scenes" / "bricks-torus.toml");
  ASSERT_EQ(loaded.renderer->object_count(), 1u);
  // The same object again, with cones, in a renderer of its own (objects are immutable once added).
  render::SceneObject object = loaded.renderer->object(0);
  // One cone facing the "front" camera (azimuth 30, elevation 20), one further round, both seen from the top too.
  object.cones = {extreme_vertex(object.mesh, scene::direction_from_angles(30.0f, 20.0f)),
                  extreme_vertex(object.mesh, scene::direction_from_angles(-30.0f, 40.0f))};
  render::SceneRenderer renderer;
  renderer.set_clear_color(loaded.description.clear_color);
  renderer.add(std::move(object));

  const int w = 320, h = 240;
  for (const char* mode : {"tile", "tile-pom"})
    for (const char* view : {"front", "top"}) {
      const scene::Camera camera = loaded.camera(view);
      const auto frame = render::capture_offscreen({w, h, 1}, [&] {
        renderer.render(camera, loaded.description.light, w, h, *render::parse_render_mode(mode));
      });
      const std::string name = std::string(mode) + "-bricks-torus-" + view;
      const auto result = compare_with_golden(fs::path(MESOTILE_TEST_SOURCE_DIR) / "frame" / "golden" / (name + ".png"),
                                              render::png_values(frame.color),
                                              fs::path(MESOTILE_TEST_BINARY_DIR) / "frame" / "actual", name);
      EXPECT_TRUE(result.passed) << name << ": " << result.summary();
    }
}
