// The tessellated reference (render/reference_mesh.h, shaders/surface/reference.tesc/.tese):
// - watertight: on a closed mesh with engine-made coordinates (charts meeting at seams, where the
//   two sides' tile coordinates differ) no background shows through the displaced surface;
// - converged: the finer reference (one more base level, half the target edges) changes the
//   mask by under 0.001 IoU and the image by under 0.5 levels (issue 13's acceptance) on the
//   case tested here (docs/FIDELITY.md: on every case since the pieces are half a pixel).
#include "gl_test.h"

#include <mesotile/core/paths.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/fidelity.h>
#include <mesotile/render/gpu_reference_mesh.h>
#include <mesotile/render/scene_loader.h>
#include <mesotile/tiling/tiling.h>

#include <deque>

using namespace mesotile;

namespace {

using ReferenceTest = test::GLTest;

// Uncovered pixels that the background cannot reach from the image border (4-connected): holes.
int enclosed_holes(const Image& rgba) {
  const int w = rgba.width, h = rgba.height;
  std::vector<std::uint8_t> reached(std::size_t(w) * h, 0);
  std::deque<std::pair<int, int>> queue;
  auto push = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= w || y >= h || reached[std::size_t(y) * w + x] || rgba.at(x, y, 3) > 0.5f) return;
    reached[std::size_t(y) * w + x] = 1;
    queue.emplace_back(x, y);
  };
  for (int x = 0; x < w; ++x) push(x, 0), push(x, h - 1);
  for (int y = 0; y < h; ++y) push(0, y), push(w - 1, y);
  while (!queue.empty()) {
    const auto [x, y] = queue.front();
    queue.pop_front();
    push(x + 1, y), push(x - 1, y), push(x, y + 1), push(x, y - 1);
  }
  int holes = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) holes += rgba.at(x, y, 3) <= 0.5f && !reached[std::size_t(y) * w + x];
  return holes;
}

}  // namespace

TEST_F(ReferenceTest, SeamsOfEngineMadeCoordinatesNeverCrack) {
  // Rivets on the rounded box with engine-made coordinates: about 250 turning seam edges.
  auto loaded = render::load_scene(paths::asset_dir() / "meshes" / "rounded_box.glb", paths::material_dir() / "rivets.toml", {},
                                   tiling::TilingMode::Auto);
  const auto& object = loaded.renderer->object(0);
  render::ReferenceParams params;
  params.depth = object.material->params().depth;
  params.repeat = object.material->params().repeat;
  const auto refined = render::build_reference(object.mesh, object.material->height_field(), params);
  EXPECT_GT(refined.seam_vertices, 50u) << "the case must have chart seams";
  scene::DirectionalLight light;
  int views = 0;
  for (const float azimuth : {35.0f, 125.0f, 215.0f, 305.0f}) {
    const auto camera = scene::orbit_camera(loaded.renderer->bounds(), azimuth, 30.0f, 1.8f * loaded.renderer->bounds().radius());
    const auto frame = render::capture_offscreen({320, 240, 1}, [&] {
      loaded.renderer->render(camera, light, 320, 240, *render::parse_render_mode("reference"));
    });
    int covered = 0;
    for (int i = 0; i < 320 * 240; ++i) covered += frame.color.pixels[std::size_t(i) * 4 + 3] > 0.5f;
    ASSERT_GT(covered, 320 * 240 / 4) << "the box must fill the view";
    EXPECT_EQ(enclosed_holes(frame.color), 0) << "background through the reference at azimuth " << azimuth;
    ++views;
  }
  EXPECT_EQ(views, 4);
}

TEST_F(ReferenceTest, TriangleTessellationPointCounts) {
  // OpenGL 4.5 core 11.2.2.1 with equal spacing and every level n: n = 1 is the patch's corners;
  // n = 2 adds a point on each edge and the centre; n = 3 nine points round the edges and an
  // inner triangle of three.
  EXPECT_EQ(render::tessellated_vertex_bound(1), 3);
  EXPECT_EQ(render::tessellated_vertex_bound(2), 7);
  EXPECT_EQ(render::tessellated_vertex_bound(3), 12);
  EXPECT_EQ(render::tessellated_vertex_bound(4), 19);  // 12 round the edges, 6 on the inner ring, the centre
  EXPECT_EQ(render::tessellated_vertex_bound(64), 3169);
  EXPECT_EQ(render::patches_per_draw(64), 20);  // 20 * 3169 = 63380 <= 65535 < 21 * 3169
  EXPECT_EQ(render::patches_per_draw(1), 21845);
  EXPECT_TRUE(render::uses_mesa_draw_module("llvmpipe (LLVM 15.0.6, 256 bits)"));
  EXPECT_FALSE(render::uses_mesa_draw_module("NVIDIA GeForce RTX 4090/PCIe/SSE2"));
}

TEST_F(ReferenceTest, CloseUpsKeepEveryPatch) {
  // Mesa's draw module drops a chunk of 1365 patches whose tessellation makes over 65535 points,
  // so a close view with fine pieces lost whole groups of patches: background (or, in the shadow
  // pass, light) through the surface. The weave on the torus seen from just outside its tube:
  // where normal mapping covers the frame the reference must too, but for
  // the few pixels its inward displacement takes off the outline, not the 20 % of the frame the
  // dropped chunks left (measured 2026-12-21 before GpuReferenceMesh drew in batches).
  auto loaded = render::load_scene(paths::asset_dir() / "scenes" / "weave-torus.toml");
  scene::DirectionalLight light;
  // 0.62 bounding radii from the centre: 1.2 m on the unit torus, whatever the scene's scale.
  const auto camera = scene::orbit_camera(loaded.renderer->bounds(), 30.0f, 20.0f, 0.62f * loaded.renderer->bounds().radius());
  auto coverage = [&](const char* mode) {
    const auto frame = render::capture_offscreen({320, 240, 1}, [&] {
      loaded.renderer->render(camera, light, 320, 240, *render::parse_render_mode(mode));
    });
    int covered = 0;
    for (int i = 0; i < 320 * 240; ++i) covered += frame.color.pixels[std::size_t(i) * 4 + 3] > 0.5f;
    return covered;
  };
  const int normal = coverage("normal"), reference = coverage("reference");
  std::printf("covered by normal mapping %d, by the reference %d of %d pixels\n", normal, reference, 320 * 240);
  ASSERT_GT(normal, 320 * 240 * 3 / 4) << "the torus must fill the view";
  EXPECT_GT(reference, normal * 99 / 100) << "patches missing from the reference";
}

TEST_F(ReferenceTest, OneMoreLevelBarelyChangesTheImage) {
  // The acceptance of issue 13 on one shipped case at the fidelity size (mesotile-fidelity
  // --convergence measures every case, docs/FIDELITY.md).
  for (auto c : render::default_fidelity_cases()) {
    if (c.name != "rivets-capsule-front") continue;
    const auto r = render::run_fidelity_case(c, paths::atlas_dir(), true);
    ASSERT_TRUE(r.convergence);
    std::printf("%s: finer reference changes colour by %.3f levels, 1 - IoU %.5f\n", c.name.c_str(),
                r.convergence->mean_color_error * 255.0, 1.0 - r.convergence->mask_iou);
    // Issue 13's bound. Measured 0.38 here with half-pixel pieces (0.44 with 1-pixel pieces, 0.52
    // shaded per triangle at the centroid with the facets' footprint).
    EXPECT_LT(r.convergence->mean_color_error * 255.0, 0.5);
    EXPECT_GT(r.convergence->mask_iou, 0.999);
    EXPECT_GT(r.reference_tessellated_triangles, r.reference_base_triangles) << "the tessellation refines the base";
    return;
  }
  FAIL() << "no case rivets-capsule-front";
}

TEST_F(ReferenceTest, TheDrawnBaseAtDepthZeroIsTheMeshTheOtherModesDraw) {
  // ReferenceParams::Base::Drawn refines the mesh at midpoints and displaces along its
  // interpolated normals; with no depth it must be the very surface normal mapping draws: the
  // same outline, where the Loop limit surface of the same mesh lies inside the triangles.
  for (auto c : render::default_fidelity_cases()) {
    if (c.name != "rivets-capsule-front") continue;
    c.width = 320;
    c.height = 240;
    c.diagnostics.depth_scale = 0.0f;
    c.diagnostics.modes.clear();
    render::ReferenceParams drawn, limit;
    drawn.base = render::ReferenceParams::Base::Drawn;
    const auto on_drawn = render::run_fidelity_case(c, paths::atlas_dir(), false, drawn);
    const auto on_limit = render::run_fidelity_case(c, paths::atlas_dir(), false, limit);
    std::printf("depth 0, normal mode against the drawn base: 1 - IoU %.5f, colour %.2f levels; against the limit base: %.5f, %.2f\n",
                1.0 - on_drawn.normal.mask_iou, on_drawn.normal.mean_color_error * 255.0, 1.0 - on_limit.normal.mask_iou,
                on_limit.normal.mean_color_error * 255.0);
    EXPECT_GT(on_drawn.normal.mask_iou, 0.999);
    EXPECT_GT(on_drawn.normal.mask_iou, on_limit.normal.mask_iou);
    EXPECT_LT(on_drawn.normal.mean_color_error, on_limit.normal.mean_color_error);
    return;
  }
  FAIL() << "no case rivets-capsule-front";
}
