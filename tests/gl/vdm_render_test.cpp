// The `vdm` mode with analytic tables built by hand (the renderer alone, independent of the
// baker): DESIGN 8's analytic cases.
#include "gl_test.h"

#include <mesotile/geometry/procedural.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/surface_renderer.h>
#include <mesotile/vdm/view_dependent_table.h>

#include <epoxy/gl.h>

#include <cmath>

using namespace mesotile;

namespace {

// d for a constant depth delta below the reference surface (DESIGN 3), curvature c in tile units:
// flat d = delta / cos(theta); convex: the ray reaches depth delta where it meets the circle of
// radius R - delta, or misses (filled with the exit distance 2 R cos(theta)); concave: the circle
// of radius R + delta.
std::pair<double, bool> constant_depth_distance(double delta, double theta, double c) {
  const double ct = std::cos(theta);
  if (std::abs(c) < 1e-12) return {delta / ct, true};
  const double R = 1.0 / std::abs(c);
  if (c > 0) {
    const double disc = R * R * ct * ct - (2.0 * R * delta - delta * delta);
    if (disc < 0) return {2.0 * R * ct, false};
    return {R * ct - std::sqrt(disc), true};
  }
  // (R + w)^2 + u^2 = (R + delta)^2 with u = t sin, w = t cos.
  return {-R * ct + std::sqrt(R * R * ct * ct + 2.0 * R * delta + delta * delta), true};
}

vdm::ViewDependentTable constant_depth_table(double depth, double delta, int n_theta, int n_phi, int n_c, double c_max) {
  vdm::ViewDependentTable t;
  t.dims = {4, 4, n_theta, n_phi, n_c};
  t.depth = depth;
  t.max_polar_angle = 88.0 * M_PI / 180.0;
  t.curvature_max = c_max;
  t.theta = vdm::polar_angle_samples(n_theta, t.max_polar_angle);
  t.phi = vdm::azimuth_samples(n_phi);
  t.curvature = n_c > 1 ? vdm::curvature_samples(n_c, c_max) : std::vector<double>{0.0};
  t.distance.resize(t.dims.samples());
  t.coverage.resize(t.dims.samples());
  t.theta_max.assign(t.dims.theta_max_samples(), float(M_PI / 2));
  for (int c = 0; c < n_c; ++c)
    for (int th = 0; th < n_theta; ++th)
      for (int p = 0; p < n_phi; ++p)
        for (int y = 0; y < 4; ++y)
          for (int x = 0; x < 4; ++x) {
            auto [d, hit] = constant_depth_distance(delta, t.theta[th], t.curvature[c]);
            t.distance[t.index(x, y, th, p, c)] = float(d);
            t.coverage[t.index(x, y, th, p, c)] = hit ? 1 : 0;
          }
  return t;
}


}  // namespace

using VdmRenderTest = test::GLTest;

TEST_F(VdmRenderTest, BlocksMatchTheirCppMirrors) {
  render::SurfaceRenderer renderer;
  const GLuint program = renderer.program(render::SurfaceMode::Vdm).id();
  for (auto [name, size] : {std::pair{"ViewDependentTable", sizeof(render::VdmUniforms)},
                            std::pair{"Surface", sizeof(render::SurfaceUniforms)},
                            std::pair{"Frame", sizeof(render::FrameUniforms)}}) {
    const GLuint index = glGetUniformBlockIndex(program, name);
    ASSERT_NE(index, GL_INVALID_INDEX) << name;
    GLint gl_size = 0;
    glGetActiveUniformBlockiv(program, index, GL_UNIFORM_BLOCK_DATA_SIZE, &gl_size);
    EXPECT_EQ(gl_size, GLint(size)) << name;
  }
}

// A plane with constant depth: the hit is where the pixel's ray meets the plane lowered by
// delta, i.e. offset by delta tan(theta) (DESIGN 8).
TEST_F(VdmRenderTest, ConstantDepthPlaneIsThePlaneMovedDownByDelta) {
  render::SurfaceRenderer renderer;
  render::GpuMesh plane(test::test_plane(8.0f));
  const double depth = 0.1, delta = 0.05;
  const render::GpuViewDependentTable table(constant_depth_table(depth, delta, 32, 8, 1, 0.0));
  render::SurfaceParams params;
  params.depth = float(depth);
  params.repeat = 0.25f;  // 4 m tiles: every visible tile spans more than 4 pixels, so nothing fades
  scene::Camera camera;
  camera.eye = {0.3f, 1.2f, 2.0f};
  camera.near_plane = 0.1f;
  camera.far_plane = 20.0f;
  const int w = 64, h = 48;
  auto frame = render::capture_offscreen({w, h, 1, true}, [&] {
    glClearColor(-1, -1, -1, 0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    renderer.begin_frame(camera, {}, w, h);
    renderer.draw(plane, glm::mat4(1.0f), {nullptr, nullptr, nullptr, &table}, params, render::SurfaceMode::Vdm,
                  render::DebugView::TileCoordinates);
  });
  const float drop = float(delta) / params.repeat;  // metres (1 m per UV unit)
  int checked = 0;
  for (int py = 1; py < h; py += 3)
    for (int px = 1; px < w; px += 3) {
      if (frame.color.at(px, py, 3) == 0.0f) continue;
      const glm::vec3 dir = test::pixel_ray(camera, px, py, w, h);
      const glm::vec3 q = camera.eye + dir * ((-drop - camera.eye.y) / dir.y);
      const glm::vec2 expected = (glm::vec2(q.x, q.z) + 4.0f) * params.repeat;
      // Tolerance: linear interpolation of delta / cos(theta) between 32 polar samples (at most
      // ~7e-4 tile along the ray at 70 degrees) and its 16-bit float storage (~1e-4).
      EXPECT_NEAR(frame.color.at(px, py, 0), expected.x, 2e-3f) << "pixel " << px << "," << py;
      EXPECT_NEAR(frame.color.at(px, py, 1), expected.y, 2e-3f) << "pixel " << px << "," << py;
      // Hit depth d cos(theta): the same interpolation error times cos(theta) (at most ~3e-4).
      EXPECT_NEAR(frame.color.at(px, py, 2), delta, 5e-4f);
      ++checked;
    }
  EXPECT_GT(checked, 200);
}

// A sphere of radius r with constant depth delta (world units delta * s) shows its silhouette at
// radius r - delta s (DESIGN 8): the convex slices miss exactly outside the inner sphere.
TEST_F(VdmRenderTest, ConstantDepthSphereSilhouetteIsAtRadiusMinusDelta) {
  render::SurfaceRenderer renderer;
  auto mesh = geometry::make_uv_sphere(1.0f, 128, 64);
  mesh.curvatures.assign(mesh.vertex_count(), glm::vec3(1.0f, 0.0f, 1.0f));  // k1 = k2 = 1/r
  mesh.tile_scales.assign(mesh.vertex_count(), 1.0f);                          // s = 1 / repeat
  render::GpuMesh sphere(mesh);
  const double depth = 0.4, delta = 0.4;
  render::SurfaceParams params;
  params.depth = float(depth);
  params.repeat = 4.0f;  // s = 0.25 m: delta is 0.1 m, c = k s = 0.25 tile units
  // c_max = 1 puts a curvature sample at exactly 0.25 (samples at +-c_max (j / 2)^2).
  const render::GpuViewDependentTable table(constant_depth_table(depth, delta, 32, 8, 5, 1.0));
  scene::Camera camera;
  camera.eye = {0, 0, 4};
  camera.near_plane = 1.0f;
  camera.far_plane = 10.0f;
  const int w = 200, h = 200;
  auto count_covered = [&](render::SurfaceMode mode) {
    auto frame = render::capture_offscreen({w, h, 1, true}, [&] {
      glClearColor(0, 0, 0, 0);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      renderer.begin_frame(camera, {}, w, h);
      renderer.draw(sphere, glm::mat4(1.0f), {nullptr, nullptr, nullptr, &table}, params, mode,
                    render::DebugView::TileCoordinates);
    });
    int covered = 0;
    for (int i = 0; i < w * h; ++i) covered += frame.color.pixels[std::size_t(i) * 4 + 3] > 0.5f;
    return covered;
  };
  // Projected radius in pixels of a sphere of radius rho seen from distance D: tan(asin(rho / D))
  // over tan(fov / 2), times half the image height.
  auto radius_px = [&](double rho) {
    return std::tan(std::asin(rho / 4.0)) / std::tan(M_PI / 8.0) * (h / 2.0);
  };
  const double measured_vdm = std::sqrt(count_covered(render::SurfaceMode::Vdm) / M_PI);
  const double measured_mesh = std::sqrt(count_covered(render::SurfaceMode::Normal) / M_PI);
  EXPECT_NEAR(measured_mesh, radius_px(1.0), 0.5);  // the mesh itself (checks the measurement)
  // The silhouette lies within one pixel of the inner sphere's outline (theta sampling near
  // grazing and coverage interpolation), 6.7 pixels inside the mesh's.
  EXPECT_NEAR(measured_vdm, radius_px(1.0 - 0.1), 1.0);
}
