// The `normal` and `pom` modes against analytic geometry. A constant height field H = 0.5 is the
// plane moved down by delta = depth * (1 - H) tile units (DESIGN 8): the hit point seen along a
// pixel's ray must be where that ray meets the lowered plane, i.e. offset by delta tan(theta).
#include "gl_test.h"

#include <mesotile/render/capture.h>
#include <mesotile/render/surface_renderer.h>

#include <epoxy/gl.h>

#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

using namespace mesotile;

using SurfaceModesTest = test::GLTest;

namespace {

// The camera both plane tests look through: obliquely down at the origin.
scene::Camera oblique_camera() {
  scene::Camera camera;
  camera.eye = {0.3f, 1.2f, 2.0f};
  camera.target = {0.0f, 0.0f, 0.0f};
  camera.near_plane = 0.1f;
  camera.far_plane = 20.0f;
  return camera;
}

}  // namespace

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
  const scene::Camera camera = oblique_camera();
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

// The bisection finish of pom (SurfaceParams::pom_refine_steps, mesotile-fidelity's "exact"): on
// a curved height profile the returned hit (tile coordinates and depth) lies on the height field
// the shader samples (bilinear, no mip maps), where the march's linear step alone misses it.
TEST_F(SurfaceModesTest, PomBisectionLandsOnTheHeightField) {
  render::SurfaceRenderer renderer;
  render::GpuMesh plane(test::test_plane(8.0f));
  const int texels = 64;
  Image profile(texels, 2, 1);
  auto height_at_texel = [&](int i) { return 0.5f + 0.45f * std::sin(4.0f * 3.14159265f * (float(i) + 0.5f) / float(texels)); };
  for (int y = 0; y < 2; ++y)
    for (int i = 0; i < texels; ++i) profile.at(i, y, 0) = height_at_texel(i);
  const auto height = render::Texture::from_image(profile, render::TextureFormat::R32F, false);
  // What the shader's bilinear, repeating lookup returns at tile x (the profile runs along x only).
  auto height_at = [&](float x) {
    const float u = x * float(texels) - 0.5f;
    const float i = std::floor(u), f = u - i;
    const int i0 = ((int(i) % texels) + texels) % texels, i1 = (i0 + 1) % texels;
    return height_at_texel(i0) * (1.0f - f) + height_at_texel(i1) * f;
  };
  render::SurfaceParams params;
  params.depth = 0.1f;
  params.repeat = 2.0f;
  params.pom_steps = 2;
  const scene::Camera camera = oblique_camera();
  const int w = 64, h = 48;
  double worst[2] = {0.0, 0.0};
  for (int refine : {0, 16}) {
    params.pom_refine_steps = refine;
    auto frame = render::capture_offscreen({w, h, 1, true}, [&] {
      glClearColor(-1, -1, -1, 0);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      renderer.begin_frame(camera, {}, w, h);
      renderer.draw(plane, glm::mat4(1.0f), {nullptr, nullptr, height.get()}, params, render::SurfaceMode::Pom,
                    render::DebugView::TileCoordinates);
    });
    int checked = 0;
    for (int py = 1; py < h; py += 2)
      for (int px = 1; px < w; px += 2) {
        if (frame.color.at(px, py, 3) == 0.0f) continue;
        const float x = frame.color.at(px, py, 0), z = frame.color.at(px, py, 2);
        worst[refine > 0] = std::max(worst[refine > 0], double(std::abs(z - params.depth * (1.0f - height_at(x)))));
        ++checked;
      }
    EXPECT_GT(checked, 200);
  }
  // 16 halvings of a layer (depth / 2) leave 1e-6 tile units; the tolerance is float precision
  // of tile coordinates near 8 times the profile's slope (about 1 tile unit of depth per tile).
  std::printf("pom hit off the height field: march %.2e, bisection %.2e tile units\n", worst[0], worst[1]);
  EXPECT_LT(worst[1], 2e-5) << "refined";
  EXPECT_GT(worst[0], 20.0 * worst[1]) << "the march's linear step alone is not on the field";
}
