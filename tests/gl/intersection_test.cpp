// Displaced surfaces intersect other geometry where real displaced geometry would (DESIGN 5.7:
// gl_FragDepth of the hit point). A bricks sphere is pushed into a plain box; the part of the
// sphere that shows is where the scene's depth is nearer than the box's alone. That region's
// outline is the intersection curve: vdm's must match the reference's better than normal
// mapping's (which intersects with the undisplaced sphere), and closely.
#include "gl_test.h"

#include <mesotile/core/paths.h>
#include <mesotile/image/fidelity.h>
#include <mesotile/material/material.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/scene_loader.h>
#include <mesotile/scene/gltf.h>

#include <glm/gtc/matrix_transform.hpp>

using namespace mesotile;

using IntersectionTest = test::GLTest;

TEST_F(IntersectionTest, VdmSphereMeetsABoxWhereTheReferenceDoes) {
  const auto material = render::GpuMaterial::load(material::load_material(paths::material_dir() / "bricks.toml"), paths::atlas_dir());
  auto box = scene::load_gltf(paths::asset_dir() / "meshes" / "rounded_box.glb").meshes.front().mesh;
  auto sphere = scene::load_gltf(paths::asset_dir() / "meshes" / "uv_sphere.glb").meshes.front().mesh;
  box.transform(glm::scale(glm::mat4(1.0f), {2.0f, 0.4f, 2.0f}));
  const geometry::Bounds box_bounds = box.bounds();
  // The sphere's centre a fifth of its radius above the box top: a cap is buried in the box.
  const float radius = sphere.bounds().radius() / std::sqrt(3.0f);
  sphere.transform(glm::translate(glm::mat4(1.0f), {0.0f, box_bounds.max.y + 0.2f * radius, 0.0f}));

  render::SceneRenderer both, box_only;
  both.add({"box", box, nullptr, glm::mat4(1.0f)});
  both.add({"sphere", sphere, material.get(), glm::mat4(1.0f)});
  box_only.add({"box", box, nullptr, glm::mat4(1.0f)});
  const int w = 320, h = 240;
  scene::Camera camera = scene::orbit_camera(sphere.bounds(), 20.0f, 12.0f, 3.2f * radius);
  camera.near_plane = 0.05f * radius;
  camera.far_plane = 40.0f * radius;
  const scene::DirectionalLight light;
  const Image box_depth = render::capture_offscreen({w, h, 1}, [&] {
    box_only.render(camera, light, w, h, *render::parse_render_mode("normal"));
  }).depth;
  auto sphere_mask = [&](const char* mode) {
    const Image depth = render::capture_offscreen({w, h, 1}, [&] { both.render(camera, light, w, h, *render::parse_render_mode(mode)); }).depth;
    Image mask(w, h, 1);
    for (int i = 0; i < w * h; ++i) mask.pixels[std::size_t(i)] = depth.pixels[std::size_t(i)] < box_depth.pixels[std::size_t(i)] - 1e-6f ? 1.0f : 0.0f;
    return mask;
  };
  const Image reference = sphere_mask("reference"), vdm = sphere_mask("vdm"), normal = sphere_mask("normal");
  const Image blank(w, h, 3);
  const auto vdm_fit = measure_fidelity(blank, blank, vdm, reference);
  const auto normal_fit = measure_fidelity(blank, blank, normal, reference);
  std::printf("visible sphere vs reference: vdm IoU %.4f, p99 %.2f px; normal IoU %.4f, p99 %.2f px\n", vdm_fit.mask_iou,
              vdm_fit.silhouette_distance_p99, normal_fit.mask_iou, normal_fit.silhouette_distance_p99);
  ASSERT_GT(reference.pixels.size(), 0u);
  EXPECT_GT(vdm_fit.mask_iou, normal_fit.mask_iou);
  EXPECT_LT(vdm_fit.silhouette_distance_p99, normal_fit.silhouette_distance_p99);
  // Measured 0.990 against normal mapping's 0.961 (p99 2.2 px against 3.6 px); margin 0.005.
  EXPECT_GE(vdm_fit.mask_iou, 0.985);
}
