// render::largest_tile_pixels: how wide a mesh's tiles come out on screen (scene_renderer.h), the
// number behind the warning that a model's relief is minified away.
#include <mesotile/render/scene_renderer.h>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>

using namespace mesotile;

namespace {

// A 1 m square in the z = 0 plane facing +z, one UV unit per metre (tile_scales 1).
geometry::TriangleMesh unit_square() {
  geometry::TriangleMesh mesh;
  mesh.positions = {{-0.5f, -0.5f, 0.0f}, {0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 0.0f}, {-0.5f, 0.5f, 0.0f}};
  mesh.indices = {0, 1, 2, 0, 2, 3};
  mesh.tile_scales.assign(4, 1.0f);
  return mesh;
}

scene::Camera looking_down_z(float distance) {
  scene::Camera camera;
  camera.eye = {0.0f, 0.0f, distance};
  camera.target = {0.0f, 0.0f, 0.0f};
  camera.near_plane = 0.01f;
  camera.far_plane = 1000.0f;
  return camera;
}

// A tile of w metres at view depth z spans w / z * H / (2 tan(fov / 2)) pixels of a frame H high.
float expected_pixels(float tile_metres, float depth, int height) {
  return tile_metres / depth * float(height) / (2.0f * std::tan(glm::radians(45.0f) * 0.5f));
}

}  // namespace

TEST(TilePixels, ATileSpansItsWidthOverThePixelsWidthAtItsDepth) {
  const auto mesh = unit_square();
  // repeat 4: a tile is 0.25 m; every vertex at depth 10 (the square faces the camera).
  const float pixels = render::largest_tile_pixels(mesh, glm::mat4(1.0f), 4.0, looking_down_z(10.0f), 800, 600);
  EXPECT_NEAR(pixels, expected_pixels(0.25f, 10.0f, 600), 1e-3f * pixels);  // 18.1 px
  // The frame's height sets the pixel's size, not its width.
  EXPECT_NEAR(render::largest_tile_pixels(mesh, glm::mat4(1.0f), 4.0, looking_down_z(10.0f), 400, 300), 0.5f * pixels, 1e-3f * pixels);
}

TEST(TilePixels, TheNearestVertexInViewDecidesAndTheModelMatrixScales) {
  auto mesh = unit_square();
  mesh.tile_scales[1] = 100.0f;  // a cone's vertex: the median tile decides, not the largest
  // Tilted so that one edge comes nearer (depth 10 - 0.5 sin 60).
  const glm::mat4 tilt = glm::rotate(glm::mat4(1.0f), glm::radians(60.0f), glm::vec3(1, 0, 0));
  const float nearest = 10.0f - 0.5f * std::sin(glm::radians(60.0f));
  EXPECT_NEAR(render::largest_tile_pixels(mesh, tilt, 1.0, looking_down_z(10.0f), 800, 600), expected_pixels(1.0f, nearest, 600), 1e-2f);
  // Scaled by 3 (every length three times, so each tile too), at three times the distance.
  const glm::mat4 three = glm::scale(glm::mat4(1.0f), glm::vec3(3.0f));
  EXPECT_NEAR(render::largest_tile_pixels(mesh, three, 1.0, looking_down_z(30.0f), 800, 600), expected_pixels(1.0f, 10.0f, 600), 1e-2f);
}

TEST(TilePixels, NothingInViewIsZero) {
  const auto mesh = unit_square();
  scene::Camera behind = looking_down_z(10.0f);
  behind.target = {0.0f, 0.0f, 20.0f};  // looking away
  EXPECT_EQ(render::largest_tile_pixels(mesh, glm::mat4(1.0f), 1.0, behind, 800, 600), 0.0f);
  scene::Camera aside = looking_down_z(10.0f);
  aside.target = {40.0f, 0.0f, 0.0f};  // the square far outside the 45 degree frame
  aside.eye = {40.0f, 0.0f, 10.0f};
  EXPECT_EQ(render::largest_tile_pixels(mesh, glm::mat4(1.0f), 1.0, aside, 800, 600), 0.0f);
  geometry::TriangleMesh no_scales = mesh;
  no_scales.tile_scales.clear();
  EXPECT_EQ(render::largest_tile_pixels(no_scales, glm::mat4(1.0f), 1.0, looking_down_z(10.0f), 800, 600), 0.0f);
}
