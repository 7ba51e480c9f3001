// Seams (DESIGN 6): no line where the torus's UVs wrap (the two sides differ by whole tiles), no
// line at tile borders on a plane, seen at a grazing angle at full resolution and minified, and
// no line at the engine-made tiling's seams (whole tiles and quarter turns of the lattice) on
// convex generated meshes in every mode, with shadows, near and minified.
//
// Lines are found with the tile-coordinate debug view (exact floats, RGBA32F) of the same camera;
// the colour step across a line is the mean absolute sRGB difference (levels) of horizontally
// adjacent pixel pairs that straddle it. A seam or border must not step more than a line through
// the middle of the tiles: at most 1.5 times as much plus 2 levels, which absorbs the sampling
// noise of ~100 pairs per line on a random pebble pattern while a real seam (a crack, a jump in
// the pattern, a row of missed pixels) steps several times more.
#include "gl_test.h"

#include <mesotile/core/paths.h>
#include <mesotile/geometry/surface.h>
#include <mesotile/render/capture.h>
#include <mesotile/material/material.h>
#include <mesotile/render/scene_loader.h>
#include <mesotile/tiling/tiling.h>

#include <cmath>

using namespace mesotile;

namespace {

struct LineSteps {
  double seam = 0, border = 0, middle = 0;
  int seam_pairs = 0, border_pairs = 0, middle_pairs = 0;
};

LineSteps measure_lines(const Image& color, const Image& tile) {
  LineSteps s;
  for (int y = 0; y < color.height; ++y)
    for (int x = 0; x + 1 < color.width; ++x) {
      if (tile.at(x, y, 3) <= 0.0f || tile.at(x + 1, y, 3) <= 0.0f) continue;
      const double a = tile.at(x, y, 0), b = tile.at(x + 1, y, 0);
      double step = 0;
      for (int c = 0; c < 3; ++c) step += std::abs(color.at(x, y, c) - color.at(x + 1, y, c)) * 255.0 / 3.0;
      // A seam: the coordinates jump between neighbouring pixels (a wrap, or an engine-made
      // transition that also turns the lattice, where y may jump while x does not).
      if (std::abs(b - a) > 0.5 || std::abs(tile.at(x + 1, y, 1) - tile.at(x, y, 1)) > 0.5) {
        s.seam += step;
        ++s.seam_pairs;
      } else if (std::floor(a) != std::floor(b)) {
        s.border += step;
        ++s.border_pairs;
      } else if (std::floor(a - 0.5) != std::floor(b - 0.5)) {
        s.middle += step;
        ++s.middle_pairs;
      }
    }
  if (s.seam_pairs) s.seam /= s.seam_pairs;
  if (s.border_pairs) s.border /= s.border_pairs;
  if (s.middle_pairs) s.middle /= s.middle_pairs;
  return s;
}

struct Views {
  Image color, tile;
};

Views render_views(render::SceneRenderer& renderer, const scene::Camera& camera, const scene::DirectionalLight& light,
                   int w, int h, render::SurfaceMode mode) {
  render::RenderMode shaded;
  shaded.surface = mode;
  render::RenderMode tiles;
  tiles.surface = render::SurfaceMode::Normal;  // tile coordinates of the mesh surface itself
  tiles.debug = render::DebugView::TileCoordinates;
  Views v;
  v.color = render::png_values(render::capture_offscreen({w, h, 1}, [&] { renderer.render(camera, light, w, h, shaded); }).color);
  v.tile = render::capture_offscreen({w, h, 1, true}, [&] { renderer.render(camera, light, w, h, tiles); }).color;
  return v;
}

}  // namespace

using SeamsTest = test::GLTest;

TEST_F(SeamsTest, TorusWrapSeamIsInvisible) {
  // The generated torus with engine-made coordinates (its hint, docs/TILING.md "Using it"): the
  // seams are the cut graph's, where the coordinates jump by a lattice symmetry; 160 pixel pairs
  // of them face this orbit from azimuth 0 (measured 2026-12-25).
  auto loaded = render::load_scene(paths::asset_dir() / "scenes" / "pebbles-torus.toml");
  const auto camera = scene::orbit_camera(loaded.renderer->bounds(), 0.0f, 25.0f, 1.6f * loaded.renderer->bounds().radius());
  for (auto mode : {render::SurfaceMode::Vdm, render::SurfaceMode::Pom}) {
    const Views v = render_views(*loaded.renderer, camera, loaded.description.light, 320, 240, mode);
    const LineSteps s = measure_lines(v.color, v.tile);
    std::printf("%s: seam %.2f levels (%d pairs), borders %.2f (%d), middle %.2f (%d)\n", surface_mode_name(mode), s.seam,
                s.seam_pairs, s.border, s.border_pairs, s.middle, s.middle_pairs);
    ASSERT_GT(s.seam_pairs, 40) << "the seam must be in view";
    ASSERT_GT(s.middle_pairs, 200);
    EXPECT_LE(s.seam, 1.5 * s.middle + 2.0) << surface_mode_name(mode) << ": seam " << s.seam << " levels, middle " << s.middle;
    EXPECT_LE(s.border, 1.5 * s.middle + 2.0) << surface_mode_name(mode) << ": borders " << s.border << ", middle " << s.middle;
  }
}

TEST_F(SeamsTest, NoLineAtTileBordersOnAGrazingPlaneAtFullResolutionAndMinified) {
  // A 40 m plane, one UV unit per metre, with the pebbles material (1/3 m tiles).
  geometry::TriangleMesh plane;
  const float h = 20.0f;
  plane.name = "plane";
  plane.positions = {{-h, 0, -h}, {-h, 0, h}, {h, 0, h}, {h, 0, -h}};
  plane.normals.assign(4, {0, 1, 0});
  plane.uvs = {{0, 0}, {0, 2 * h}, {2 * h, 2 * h}, {2 * h, 0}};
  plane.indices = {0, 1, 2, 0, 2, 3};
  geometry::prepare_surface(plane, "plane");
  const auto material = render::GpuMaterial::load(material::load_material(paths::material_dir() / "pebbles.toml"), paths::atlas_dir());
  render::SceneRenderer renderer;
  renderer.add({"plane", plane, material.get(), glm::mat4(1.0f)});
  scene::DirectionalLight light;
  light.direction = scene::direction_from_angles(60.0f, 35.0f);
  for (const float height : {0.4f, 3.0f}) {  // 0.4 m: full resolution near the camera; 3 m: minified
    scene::Camera camera;
    camera.eye = {0.0f, height, 6.0f};
    camera.target = {0.0f, 0.0f, -6.0f};
    camera.near_plane = 0.05f;
    camera.far_plane = 60.0f;
    const Views v = render_views(renderer, camera, light, 320, 240, render::SurfaceMode::Vdm);
    const LineSteps s = measure_lines(v.color, v.tile);
    std::printf("eye height %.1f m: borders %.2f levels (%d pairs), middle %.2f (%d)\n", height, s.border, s.border_pairs,
                s.middle, s.middle_pairs);
    ASSERT_GT(s.border_pairs, 200) << "eye height " << height;
    EXPECT_LE(s.border, 1.5 * s.middle + 2.0) << "eye height " << height << ": borders " << s.border << " levels, middle " << s.middle;
  }
}

TEST_F(SeamsTest, EngineMadeTilingSeamsAreInvisibleInEveryMode) {
  // Rivets (symmetry 2: the panel maps to itself under a half turn) on a convex mesh, so that a
  // jump of the coordinates between neighbouring pixels is a seam and never an occlusion edge;
  // the rounded box's tiling has 8 cones and about 250 turning seam edges.
  for (const char* mesh : {"rounded_box.glb"}) {
    auto loaded = render::load_scene(paths::asset_dir() / "meshes" / mesh, paths::material_dir() / "rivets.toml", {},
                                     tiling::TilingMode::Auto);
    ASSERT_EQ(loaded.tilings.size(), 1u);
    ASSERT_EQ(loaded.tilings[0].mode, tiling::TilingMode::Auto);
    ASSERT_GT(loaded.tilings[0].stats.rotation_seams, 0u) << mesh << ": the case needs turning seams";
    scene::DirectionalLight light;
    light.direction = scene::direction_from_angles(50.0f, 40.0f);  // shadows across the seams
    for (const glm::vec2 view : {glm::vec2(35.0f, 1.6f), glm::vec2(215.0f, 1.6f), glm::vec2(35.0f, 5.0f)}) {
      // Two sides near, one minified (mip levels at the seams).
      const float distance = view.y;
      const auto camera = scene::orbit_camera(loaded.renderer->bounds(), view.x, 30.0f, distance * loaded.renderer->bounds().radius());
      for (auto mode : {render::SurfaceMode::Vdm, render::SurfaceMode::Pom, render::SurfaceMode::Normal,
                        render::SurfaceMode::Reference}) {
        const Views v = render_views(*loaded.renderer, camera, light, 320, 240, mode);
        const LineSteps s = measure_lines(v.color, v.tile);
        std::printf("%s at %.1f radii, %s: seam %.2f levels (%d pairs), middle %.2f (%d)\n", mesh, distance,
                    surface_mode_name(mode), s.seam, s.seam_pairs, s.middle, s.middle_pairs);
        ASSERT_GT(s.seam_pairs, 20) << mesh << ": the seams must be in view";
        ASSERT_GT(s.middle_pairs, 100);
        EXPECT_LE(s.seam, 1.5 * s.middle + 2.0)
            << mesh << " at " << distance << " radii, " << surface_mode_name(mode) << ": seam " << s.seam << " levels, middle " << s.middle;
      }
    }
  }
}
