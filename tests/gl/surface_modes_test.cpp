// The `normal` and `pom` modes against analytic geometry. A constant height field H = 0.5 is the
// plane moved down by delta = depth * (1 - H) tile units (DESIGN 8): the hit point seen along a
// pixel's ray must be where that ray meets the lowered plane, i.e. offset by delta tan(theta).
#include "gl_test.h"

#include <mesotile/render/capture.h>
#include <mesotile/render/surface_renderer.h>

#include <epoxy/gl.h>

#include <glm/gtc/matrix_transform.hpp>

using namespace mesotile;

using SurfaceModesTest = test::GLTest;

TEST_F(SurfaceModesTest, SurfaceBlockMatchesItsCppMirror) {
  render::SurfaceRenderer renderer;
  for (auto mode : {render::SurfaceMode::Normal, render::SurfaceMode::Pom}) {
    const GLuint program = renderer.program(mode).id();
    const GLuint index = glGetUniformBlockIndex(program, "Surface");
    ASSERT_NE(index, GL_INVALID_INDEX);
    GLint size = 0;
    glGetActiveUniformBlockiv(program, index, GL_UNIFORM_BLOCK_DATA_SIZE, &size);
    EXPECT_EQ(size, GLint(sizeof(render::SurfaceUniforms))) << render::surface_mode_name(mode);
  }
  EXPECT_EQ(render::parse_surface_mode("pom"), render::SurfaceMode::Pom);
  EXPECT_FALSE(render::parse_surface_mode("vdmx").has_value());
}

TEST_F(SurfaceModesTest, ConstantHeightIsThePlaneMovedDownByDelta) {
  render::SurfaceRenderer renderer;
  render::GpuMesh plane(test::test_plane(8.0f));
  Image half(4, 4, 1, 0.5f);
  const auto height = render::Texture::from_image(half, render::TextureFormat::R32F, false);
  render::SurfaceParams params;
  params.depth = 0.1f;
  params.repeat = 2.0f;  // tile length s = 1 m / 2 = 0.5 m
  params.pom_steps = 16;
  const float delta = params.depth * 0.5f;                 // tile units
  const float drop = delta * (1.0f / params.repeat);        // metres
  scene::Camera camera;
  camera.eye = {0.3f, 1.2f, 2.0f};
  camera.target = {0.0f, 0.0f, 0.0f};
  camera.near_plane = 0.1f;
  camera.far_plane = 20.0f;
  const int w = 64, h = 48;

  for (auto mode : {render::SurfaceMode::Pom, render::SurfaceMode::Normal}) {
    auto frame = render::capture_offscreen({w, h, 1, true}, [&] {
      glClearColor(-1, -1, -1, 0);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      renderer.begin_frame(camera, {}, w, h);
      renderer.draw(plane, glm::mat4(1.0f), {nullptr, nullptr, height.get()}, params, mode, render::DebugView::TileCoordinates);
    });
    // POM sees the lowered plane; normal mapping sees the plane itself.
    const float plane_y = mode == render::SurfaceMode::Pom ? -drop : 0.0f;
    int checked = 0;
    double worst = 0.0;
    for (int py = 1; py < h; py += 3)
      for (int px = 1; px < w; px += 3) {
        if (frame.color.at(px, py, 3) == 0.0f) continue;  // not covered
        const glm::vec3 dir = test::pixel_ray(camera, px, py, w, h);
        const glm::vec3 q = camera.eye + dir * ((plane_y - camera.eye.y) / dir.y);
        const glm::vec2 expected = (glm::vec2(q.x, q.z) + 4.0f) * params.repeat;
        const glm::vec2 got(frame.color.at(px, py, 0), frame.color.at(px, py, 1));
        worst = std::max(worst, double(glm::length(got - expected)));
        // Rasterisation samples pixel centres exactly; the tolerance is float precision of
        // tile coordinates around 8 (1e-6 relative) plus derivative-free arithmetic: 2e-4 tiles.
        EXPECT_NEAR(got.x, expected.x, 2e-4f) << surface_mode_name(mode) << " pixel " << px << "," << py;
        EXPECT_NEAR(got.y, expected.y, 2e-4f) << surface_mode_name(mode) << " pixel " << px << "," << py;
        if (mode == render::SurfaceMode::Pom) {
          EXPECT_NEAR(frame.color.at(px, py, 2), delta, 1e-5f);
        }
        ++checked;
      }
    EXPECT_GT(checked, 200) << surface_mode_name(mode);
    if (mode == render::SurfaceMode::Pom) {
      EXPECT_LT(worst, 2e-4);
    }
  }
}
