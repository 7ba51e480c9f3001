// Renders the built-in sphere and checks pixels against what the scene implies: the lit colour
// follows from Blinn-Phong with the analytic sphere normal at that pixel, the background is the
// clear colour, and the depth is the distance to the sphere along the view.
#include "gl_test.h"

#include <mesotile/render/builtin_scene.h>
#include <mesotile/render/capture.h>

#include <glm/gtc/matrix_transform.hpp>

using namespace mesotile;

namespace {

// Blinn-Phong exactly as shaders/common/lighting.glsl.
glm::vec3 blinn_phong(glm::vec3 albedo, glm::vec3 n, glm::vec3 l, glm::vec3 v, float ambient, float specular, float shininess) {
  const float n_dot_l = std::max(glm::dot(n, l), 0.0f);
  const float spec = n_dot_l > 0 ? std::pow(std::max(glm::dot(n, glm::normalize(l + v)), 0.0f), shininess) : 0.0f;
  return albedo * ambient + albedo * n_dot_l + glm::vec3(specular * spec);
}

}  // namespace

using BuiltinSceneTest = test::GLTest;

TEST_F(BuiltinSceneTest, PixelsFollowFromTheLightAndTheSphereNormal) {
  render::BuiltinSceneOptions options;
  options.ground = false;
  options.sphere_center = glm::vec3(0.0f);
  render::BuiltinScene scene(options);
  scene::Camera camera;
  camera.eye = {0, 0, 4};
  camera.near_plane = 1.0f;
  camera.far_plane = 10.0f;
  scene::DirectionalLight light;
  light.direction = scene::direction_from_angles(30, 20);
  const int w = 96, h = 96;
  auto frame = render::capture_offscreen({w, h, 1}, [&] { scene.draw(camera, light, w, h); });

  int checked = 0;
  for (int py = 2; py < h; py += 4)
    for (int px = 2; px < w; px += 4) {
      const glm::vec3 dir = test::pixel_ray(camera, px, py, w, h);
      // Ray-sphere intersection with the unit sphere at the origin.
      const float b = glm::dot(camera.eye, dir), c = glm::dot(camera.eye, camera.eye) - 1.0f;
      const float disc = b * b - c;
      const glm::vec3 got(frame.color.at(px, py, 0), frame.color.at(px, py, 1), frame.color.at(px, py, 2));
      if (disc < 0.0f) {
        // Far from the sphere (beyond a pixel of the tessellated outline): background.
        if (std::sqrt(-disc) > 0.05f) {
          EXPECT_NEAR(got.r, options.clear_color.r, 1e-3f);
          EXPECT_NEAR(got.b, options.clear_color.b, 1e-3f);
        }
        continue;
      }
      const float t = -b - std::sqrt(disc);
      const glm::vec3 p = camera.eye + t * dir;
      if (std::sqrt(disc) < 0.1f) continue;  // the silhouette, where tessellation moves the edge
      const glm::vec3 expected = blinn_phong(options.sphere_albedo, glm::normalize(p), light.direction, -dir,
                                             options.ambient, options.specular, options.shininess);
      // 96x48 tessellation: interpolated normals are within ~0.5 degree of the analytic ones; the
      // specular lobe (shininess 48) turns that into at most ~0.02 of colour.
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], expected[k], 0.02f) << "pixel " << px << "," << py;
      // Depth along the view axis (the camera looks down -Z): the sphere's z distance. The flat
      // triangles lie inside the sphere by at most 1 - cos(2.65 deg) = 1.07e-3 (the centre of a
      // 3.75 x 3.75 degree quad is 2.65 degrees from its corners); seen at incidence a the surface
      // moves along the ray by that over cos(a): check where cos(a) >= 0.5, so within 2.2e-3.
      if (glm::dot(glm::normalize(p), -dir) >= 0.5f) {
        const float view_depth = render::linear_view_depth(frame.depth, camera).at(px, py, 0);
        EXPECT_NEAR(view_depth, camera.eye.z - p.z, 2.2e-3f) << "pixel " << px << "," << py;
      }
      ++checked;
    }
  EXPECT_GT(checked, 120);
}
