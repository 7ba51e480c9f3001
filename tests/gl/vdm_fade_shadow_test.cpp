// VDM's minification fade keeps the shadow map's shadows (docs/VDM.md "Refinement", vdm.frag
// step 6): where a tile spans under 3 pixels vdm is fully faded to normal mapping, and the pixels
// that still run the lookup there (convex rays near the outline, which may miss) must shade as
// normal mapping does, in the shadow another object casts included. Before the fix they took
// light = mix(lit * visibility, 1, fade) = 1 at fade 1: a bright streak along outlines inside a
// cast shadow (the shared torus knot at azimuth 240, where one strand passes in front of another).
#include "gl_test.h"

#include <mesotile/core/paths.h>
#include <mesotile/material/material.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/scene_loader.h>
#include <mesotile/scene/gltf.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace mesotile;

using VdmFadeShadowTest = test::GLTest;

// A bricks sphere with tiles under 2 pixels (fully faded everywhere) in the shadow of a plain slab
// above it, lit from above: vdm's image must equal normal mapping's on every pixel both show the
// sphere (vdm at fade 1 shades the fragment's own point with the same visibility; only its
// silhouette discards differ), and the outline must be as dark as the interior.
TEST_F(VdmFadeShadowTest, FullyFadedOutlinesKeepTheCastShadow) {
  const auto material = render::GpuMaterial::load(material::load_material(paths::material_dir() / "bricks.toml"), paths::atlas_dir());
  material->params().repeat = 256.0f;  // about 1.5 px per tile along the equator, less elsewhere: fade 1
  auto sphere = scene::load_gltf(paths::asset_dir() / "meshes" / "uv_sphere.glb").meshes.front().mesh;
  auto slab = scene::load_gltf(paths::asset_dir() / "meshes" / "rounded_box.glb").meshes.front().mesh;
  const geometry::Bounds sb = sphere.bounds();
  const glm::vec3 centre = 0.5f * (sb.min + sb.max);
  const float radius = 0.5f * (sb.max.y - sb.min.y);
  // The slab 2 radii above the centre, 8 radii wide, a tenth of a radius thick.
  const geometry::Bounds bb = slab.bounds();
  const glm::vec3 box_size = bb.max - bb.min;
  slab.transform(glm::translate(glm::mat4(1.0f), centre + glm::vec3(0.0f, 2.0f * radius, 0.0f)) *
                 glm::scale(glm::mat4(1.0f), glm::vec3(8.0f, 0.1f, 8.0f) * radius / box_size) *
                 glm::translate(glm::mat4(1.0f), -0.5f * (bb.min + bb.max)));

  render::SceneRenderer scene, slab_only;
  scene.add({"slab", slab, nullptr, glm::mat4(1.0f)});
  scene.add({"sphere", sphere, material.get(), glm::mat4(1.0f)});
  slab_only.add({"slab", slab, nullptr, glm::mat4(1.0f)});
  const int w = 320, h = 240;
  scene::Camera camera = scene::orbit_camera(sphere.bounds(), 30.0f, 0.0f, 3.6f * radius);
  camera.near_plane = 0.05f * radius;
  camera.far_plane = 40.0f * radius;
  scene::DirectionalLight light;
  light.direction = scene::direction_from_angles(20.0f, 75.0f);
  // The sphere's pixels: nearer than the slab (or the background) alone.
  const Image slab_depth = render::capture_offscreen({w, h, 1}, [&] {
    slab_only.render(camera, light, w, h, *render::parse_render_mode("normal"));
  }).depth;
  struct Shot {
    Image color, depth;
  };
  auto shot = [&](const char* mode) {
    auto f = render::capture_offscreen({w, h, 1}, [&] { scene.render(camera, light, w, h, *render::parse_render_mode(mode)); });
    return Shot{render::png_values(f.color), std::move(f.depth)};
  };
  const Shot vdm = shot("vdm"), normal = shot("normal");
  auto on_sphere = [&](const Shot& s, int i) { return s.depth.pixels[std::size_t(i)] < slab_depth.pixels[std::size_t(i)] - 1e-6f; };
  auto luminance = [&](const Image& v, int x, int y) {
    return 255.0 * (0.2126 * v.at(x, y, 0) + 0.7152 * v.at(x, y, 1) + 0.0722 * v.at(x, y, 2));
  };
  int both = 0, differ = 0;
  double worst = 0.0, brightest_normal = 0.0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int i = y * w + x;
      if (!on_sphere(vdm, i) || !on_sphere(normal, i)) continue;
      ++both;
      const double d = std::abs(luminance(vdm.color, x, y) - luminance(normal.color, x, y));
      worst = std::max(worst, d);
      differ += d > 2.0;
      brightest_normal = std::max(brightest_normal, luminance(normal.color, x, y));
    }
  std::printf("fully faded sphere in a cast shadow: %d pixels on both, vdm vs normal mapping: %d differ by more than 2 levels, "
              "worst %.1f levels (normal mapping's brightest %.1f)\n",
              both, differ, worst, brightest_normal);
  ASSERT_GT(both, 5000);
  // In shadow: ambient only (bricks: ambient 0.1 of albedo), so normal mapping stays dark; a lit
  // pixel would be several times brighter.
  EXPECT_LT(brightest_normal, 80.0);
  // Measured (21992 pixels on both): with the fix 0 pixels, worst 0.0 levels; before it 89 pixels
  // of the outline ring lit, up to 85.4 levels brighter.
  EXPECT_EQ(differ, 0);
  EXPECT_LT(worst, 2.0);
}
