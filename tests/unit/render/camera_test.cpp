#include <mesotile/scene/camera.h>

#include <gtest/gtest.h>

using namespace mesotile;

// DESIGN 10: azimuth turns from +Z toward +X about +Y; elevation lifts toward +Y.
TEST(Camera, AnglesFollowTheCaptureConvention) {
  auto near = [](glm::vec3 a, glm::vec3 b) { return glm::length(a - b) < 1e-6f; };
  EXPECT_TRUE(near(scene::direction_from_angles(0, 0), {0, 0, 1}));
  EXPECT_TRUE(near(scene::direction_from_angles(90, 0), {1, 0, 0}));
  EXPECT_TRUE(near(scene::direction_from_angles(0, 90), {0, 1, 0}));
  EXPECT_TRUE(near(scene::direction_from_angles(45, 45), glm::vec3(0.5f, std::sqrt(0.5f), 0.5f)));
}

TEST(Camera, OrbitLooksAtTheBoundsCentreAndFitsNearAndFar) {
  geometry::Bounds b;
  b.extend({-1, 0, -1});
  b.extend({1, 2, 1});
  const auto camera = scene::orbit_camera(b, 90, 0, 10);
  EXPECT_NEAR(glm::length(camera.eye - glm::vec3(10, 1, 0)), 0.0f, 1e-5f);
  EXPECT_EQ(camera.target, glm::vec3(0, 1, 0));
  EXPECT_EQ(camera.fov_y_degrees, 45.0f);
  EXPECT_LT(camera.near_plane, 10.0f - b.radius());
  EXPECT_GT(camera.far_plane, 10.0f + b.radius());
  // The centre projects to the middle of the image.
  const glm::vec4 clip = camera.projection(1.0f) * camera.view() * glm::vec4(camera.target, 1.0f);
  EXPECT_NEAR(clip.x / clip.w, 0.0f, 1e-6f);
  EXPECT_NEAR(clip.y / clip.w, 0.0f, 1e-6f);
}
