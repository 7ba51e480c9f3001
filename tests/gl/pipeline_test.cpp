// End to end through the bake and the reference mode.
#include "gl_test.h"

#include <mesotile/core/paths.h>
#include <mesotile/geometry/surface.h>
#include <mesotile/image/compare.h>
#include <mesotile/image/fidelity.h>
#include <mesotile/material/material.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/scene_loader.h>

#include <cstdio>
#include <cstring>
#include <sstream>

using namespace mesotile;

namespace {
fs::path scratch() {
  const fs::path dir = fs::path(MESOTILE_TEST_BINARY_DIR) / "scratch" / "pipeline";
  fs::create_directories(dir);
  return dir;
}
}  // namespace

using PipelineTest = test::GLTest;

// DESIGN 8: a plane with a constant-depth material is the plane moved down by delta. Baked by
// the real baker, rendered by vdm and by the reference (real geometry): the images agree to a
// pixel. The albedo is a checkerboard, so a wrong parallax offset would move its edges.
TEST_F(PipelineTest, ConstantDepthPlaneMatchesTheReferenceToAPixel) {
  const fs::path dir = scratch();
  write_png8(dir / "half.png", Image(32, 32, 1, 0.5f));  // H = 0.5: delta = depth / 2
  Image checker(32, 32, 3);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      for (int c = 0; c < 3; ++c) checker.at(x, y, c) = ((x / 8 + y / 8) % 2) ? 0.9f : 0.2f;
  write_png8(dir / "checker.png", checker);
  write_file_atomic(dir / "constant.toml", std::string_view(R"(name = "constant"
[mesostructure]
height_map = "half.png"
depth = 0.2
[textures]
albedo = "checker.png"
[tiling]
repeat = 1.0
[bake]
texels = 16
polar_angles = 32
[features]
shadows = false
)"));
  const auto material = render::GpuMaterial::load(material::load_material(dir / "constant.toml"), dir / "atlas");
  // A regular grid: Loop subdivision has linear precision on regular meshes, so the reference's
  // refined plane keeps the linear UV parameterisation VDM sees (two big triangles would not).
  geometry::TriangleMesh plane;
  plane.name = "plane";
  const int n = 24;
  const float h = 2.0f;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float u = float(i) / n, v = float(j) / n;
      plane.positions.push_back({-h + 2 * h * u, 0.0f, -h + 2 * h * v});
      plane.normals.push_back({0, 1, 0});
      plane.uvs.push_back({2 * h * u, 2 * h * v});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      plane.indices.insert(plane.indices.end(), {a, c, d, a, d, b});
    }
  geometry::prepare_surface(plane, "plane");
  render::SceneRenderer renderer;
  renderer.set_shadows(false);
  renderer.add({"plane", plane, material.get(), glm::mat4(1.0f)});
  scene::Camera camera;
  camera.eye = {0.4f, 1.1f, 1.6f};
  camera.target = {0.0f, -0.1f, 0.0f};
  camera.near_plane = 0.1f;
  camera.far_plane = 10.0f;
  const int w = 160, h_px = 120;
  auto shoot = [&](const char* mode) {
    return render::png_values(render::capture_offscreen({w, h_px, 1}, [&] {
      renderer.render(camera, {}, w, h_px, *render::parse_render_mode(mode));
    }).color);
  };
  const Image reference = shoot("reference"), vdm = shoot("vdm"), normal = shoot("normal");
  // "To a pixel": a pixel may disagree with the reference only where a checker edge of the
  // reference passes within one pixel of it (an edge pixel lands on either side). Count the
  // disagreeing pixels away from every reference edge.
  auto dark = [&](const Image& image, int x, int y) { return image.at(x, y, 0) < 0.5f; };
  auto far_from_edges = [&](const Image& a) {
    int wrong = 0;
    for (int y = 1; y + 1 < h_px; ++y)
      for (int x = 1; x + 1 < w; ++x) {
        if (reference.at(x, y, 0) < 0.2f && reference.at(x, y, 1) < 0.2f) continue;  // background
        if (dark(a, x, y) == dark(reference, x, y)) continue;
        bool edge = false;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) edge = edge || dark(reference, x + dx, y + dy) != dark(reference, x, y);
        wrong += !edge;
      }
    return wrong;
  };
  const int vdm_wrong = far_from_edges(vdm), normal_wrong = far_from_edges(normal);
  std::printf("pixels on the wrong side of a checker edge, more than a pixel from it: vdm %d, normal mapping %d (of %d)\n",
              vdm_wrong, normal_wrong, w * h_px);
  EXPECT_LE(vdm_wrong, w * h_px / 1000) << "at most 0.1% (DESIGN 8's pixel tolerance)";
  EXPECT_GT(normal_wrong, w * h_px / 20) << "normal mapping lacks the parallax offset, so it must disagree widely";
}

// Every shipped scene renders in every mode (issue 5). Shared-model scenes skip without ../shared.
TEST_F(PipelineTest, EverySceneRendersInEveryMode) {
  int scenes = 0;
  for (const auto& entry : fs::directory_iterator(paths::asset_dir() / "scenes")) {
    if (entry.path().extension() != ".toml") continue;
    if (entry.path().filename().string().find("-shared-") != std::string::npos && !paths::shared_asset_dir()) continue;
    auto loaded = render::load_scene(entry.path());
    render::ReferenceParams coarse;
    coarse.max_triangles = 30000;  // enough to render; fidelity is measured elsewhere
    loaded.renderer->set_reference_params(coarse);
    const bool all_views = entry.path().filename() == "bricks-torus.toml";  // the debug views on one scene
    std::vector<const char*> modes{"vdm", "normal", "pom-16", "reference"};
    if (all_views) modes.insert(modes.end(), {"pom", "coverage", "distance", "curvature", "theta", "tile"});
    for (const char* mode : modes) {
      const auto frame = render::capture_offscreen({48, 36, 1}, [&] {
        loaded.renderer->render(loaded.camera(), loaded.description.light, 48, 36, *render::parse_render_mode(mode));
      });
      int covered = 0;
      for (int i = 0; i < 48 * 36; ++i) covered += frame.color.pixels[std::size_t(i) * 4 + 3] > 0.5f;
      EXPECT_GT(covered, 20) << entry.path().filename() << " in mode " << mode;
    }
    ++scenes;
  }
  EXPECT_GE(scenes, 16);
}

// tiling.refine through the scene loader: a material asking for one level of midpoint subdivision
// draws the capsule with four times its triangles and their tile coordinates (docs/TILING.md,
// "Coarse models"), and the record keeps the unrefined source for the game's rebuilds.
TEST_F(PipelineTest, AMaterialsRefineDrawsTheModelSubdivided) {
  const fs::path dir = scratch() / "refine";
  fs::create_directories(dir);
  std::string material = read_text_file(paths::material_dir() / "pebbles.toml");
  const std::string textures = (paths::asset_dir() / "textures").generic_string() + "/";
  for (std::size_t at = material.find("../assets/textures/"); at != std::string::npos; at = material.find("../assets/textures/"))
    material.replace(at, std::strlen("../assets/textures/"), textures);
  material.replace(material.find("name = \"pebbles\""), std::strlen("name = \"pebbles\""), "name = \"pebbles_refined\"");
  material.replace(material.find("[tiling]\n"), std::strlen("[tiling]\n"), "[tiling]\nrefine = 1\n");
  write_file_atomic(dir / "pebbles_refined.toml", material);
  std::ostringstream text;  // (a stream: GCC 12 misreads chains of string additions, -Wrestrict)
  text << "name = \"refined capsule\"\n\n[[objects]]\nname = \"capsule\"\ngltf = \""
       << (paths::asset_dir() / "meshes" / "capsule.glb").generic_string() << "\"\nmaterial = \""
       << (dir / "pebbles_refined.toml").generic_string() << "\"\n";
  write_file_atomic(dir / "capsule.toml", text.str());
  const auto loaded = render::load_scene(dir / "capsule.toml");
  ASSERT_EQ(loaded.tilings.size(), 1u);
  const render::ObjectTiling& t = loaded.tilings[0];
  EXPECT_EQ(t.options.refine, 1);
  EXPECT_EQ(t.stats.faces, 4 * t.source.triangle_count());
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_EQ(loaded.renderer->object(t.object_index).mesh.triangle_count(), 4 * t.source.triangle_count());
}

// A model look (textures = "model") through the game's rebuild at another refinement: the new
// mesh has four times the corners of the one drawn, and the model's UVs come from the object's
// source (SceneRenderer::set_mesh), refined as the tiling refined it, and so they do on the way
// back to fewer; before 2026-12-25d the rebuild carried them from the mesh drawn, which another
// refinement does not match corner for corner, and left none (the tile coordinates were read in
// their place).
TEST_F(PipelineTest, AModelLookKeepsTheModelsUvsThroughARebuildAtAnotherRefinement) {
  const fs::path dir = scratch() / "look_refine";
  fs::create_directories(dir);
  std::ostringstream text;
  text << "name = \"look capsule\"\n\n[[objects]]\nname = \"capsule\"\ngltf = \""
       << (paths::asset_dir() / "meshes" / "capsule.glb").generic_string() << "\"\nmaterial = \""
       << (paths::material_dir() / "model-look" / "bricks.toml").generic_string() << "\"\n";
  write_file_atomic(dir / "capsule.toml", text.str());
  auto loaded = render::load_scene(dir / "capsule.toml");
  ASSERT_EQ(loaded.tilings.size(), 1u);
  const render::ObjectTiling& t = loaded.tilings[0];
  ASSERT_TRUE(loaded.renderer->object(t.object_index).model_look) << "the material reads the model's textures";
  ASSERT_EQ(t.source.uvs.size(), t.source.vertex_count()) << "the capsule has UVs of its own";
  tiling::TilingOptions o = t.options;
  o.refine = t.refine_levels + 1;
  tiling::TiledMesh rebuilt = tiling::tile_cached(t.source, o, t.repeat, "capsule", scratch() / "look_refine_cache");
  ASSERT_EQ(rebuilt.mesh.indices.size(), loaded.renderer->object(t.object_index).mesh.indices.size() * 4);
  const std::vector<glm::vec2> expected = render::carried_uvs(t.source, rebuilt.mesh);
  ASSERT_EQ(expected.size(), rebuilt.mesh.vertex_count());
  loaded.renderer->set_mesh(t.object_index, std::move(rebuilt.mesh), {}, t.source);
  const render::SceneObject& drawn = loaded.renderer->object(t.object_index);
  EXPECT_EQ(drawn.model_uvs, expected);
  EXPECT_NE(drawn.model_uvs, drawn.mesh.uvs) << "the model's UVs, not the tile coordinates";
  // And back to fewer corners, which no mesh drawn since can give.
  o.refine = t.refine_levels;
  tiling::TiledMesh back = tiling::tile_cached(t.source, o, t.repeat, "capsule", scratch() / "look_refine_cache");
  const std::vector<glm::vec2> expected_back = render::carried_uvs(t.source, back.mesh);
  ASSERT_EQ(expected_back.size(), back.mesh.vertex_count());
  loaded.renderer->set_mesh(t.object_index, std::move(back.mesh), {}, t.source);
  EXPECT_EQ(loaded.renderer->object(t.object_index).model_uvs, expected_back);
}

// The materials' default, tiling.refine = "auto", through the scene loader: the shipped
// pebbles-genus2 scene (the frame at its scale, 0.30 m pebbles) misses the anisotropy bound as it is
// (p95 1.317, measured 2026-12-25) and one level lowers it by 3.3% (1.273): the loader draws the
// refined mesh and says so in the record. The bricks-torus scene misses the bounds too (within 20%
// 0.888, p95 1.462), but its median edge is 0.18 tiles (the torus at scale 0.84 under 0.30 m
// bricks), under tiling::kRefineAutoMinEdgeTiles: no level is tried and it is drawn as it is.
TEST_F(PipelineTest, TheDefaultRefineDrawsAModelRefinedOnlyWhereTheTilingGains) {
  const auto genus2 = render::load_scene(paths::asset_dir() / "scenes" / "pebbles-genus2.toml");
  ASSERT_EQ(genus2.tilings.size(), 1u);
  const render::ObjectTiling& g = genus2.tilings[0];
  EXPECT_EQ(g.options.refine, tiling::kRefineAuto) << "the material sets no refine";
  EXPECT_EQ(g.refine_levels, 1);
  EXPECT_EQ(g.stats.faces, 4 * g.source.triangle_count());
  EXPECT_LE(g.stats.anisotropy_95, 1.3);
  EXPECT_EQ(genus2.renderer->object(g.object_index).mesh.triangle_count(), 4 * g.source.triangle_count());
  const auto torus = render::load_scene(paths::asset_dir() / "scenes" / "bricks-torus.toml");
  ASSERT_EQ(torus.tilings.size(), 1u);
  std::printf("bricks torus: within20 %.3f, p95 %.3f, %zu faces\n", torus.tilings[0].stats.scale_within_20,
              torus.tilings[0].stats.anisotropy_95, torus.tilings[0].stats.faces);
  EXPECT_FALSE(tiling::meets_tiling_bounds(torus.tilings[0].stats));
  EXPECT_EQ(torus.tilings[0].refine_levels, 0);
  EXPECT_EQ(torus.renderer->object(torus.tilings[0].object_index).mesh.triangle_count(), torus.tilings[0].source.triangle_count());
}

// A primitive's surface warnings are said once per scene load, however many objects use its
// file: the gallery's five pedestals (uv mode, 60 of 6048 vertices with anisotropic UVs) said the
// same line five times in scripts/run.sh's log.
TEST_F(PipelineTest, ASharedModelsSurfaceWarningIsSaidOnce) {
  const fs::path dir = scratch() / "shared_warning";
  fs::create_directories(dir);
  const std::string pedestal = (paths::asset_dir() / "meshes" / "pedestal.glb").generic_string();
  std::ostringstream text;  // (a stream: GCC 12 misreads chains of string additions, -Wrestrict)
  text << "name = \"three pedestals\"\n";
  for (int i = 0; i < 3; ++i)
    text << "\n[[objects]]\nname = \"pedestal_" << i << "\"\ngltf = \"" << pedestal
         << "\"\nmaterial = \"rivets\"\ntiling = \"uv\"\nposition = [" << 2 * i << ".0, 0.5, 0.0]\n";
  write_file_atomic(dir / "pedestals.toml", text.str());
  const log::Capture capture;
  const auto loaded = render::load_scene(dir / "pedestals.toml");
  ASSERT_EQ(loaded.renderer->object_count(), 3u);
  std::size_t said = 0;
  for (std::size_t at = capture.text().find("UV density differs"); at != std::string::npos;
       at = capture.text().find("UV density differs", at + 1))
    ++said;
  EXPECT_EQ(said, 1u) << capture.text();
}
