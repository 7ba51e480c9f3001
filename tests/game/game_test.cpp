// mesotile-game as a program: the scripted tour of the default scene under Xvfb matches its
// golden; hot reload of a material (new depth: the next screenshot changes; broken: the look is
// kept and the error names file and line) and of a shader; every shared model loads from the
// command line, Box.glb (no UVs) with engine-made tile coordinates, and fails with the documented
// error only where the scene asks for its UVs; the walker stands on the floor and stops at walls
// and pedestals; the panel's tiling controls (World::set_object_tiling) and a material reload
// with new tiling keys rebuild an object's tile coordinates in the background, and a rebuild that
// fails keeps the last good mesh.
#include "cameras.h"
#include "world.h"

#include <mesotile/core/log.h>
#include <mesotile/core/paths.h>
#include <mesotile/image/compare.h>
#include <mesotile/image/image.h>
#include <mesotile/render/context.h>
#include <mesotile/scene/gltf.h>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

using namespace mesotile;
namespace fs = std::filesystem;

namespace {

const fs::path scratch_root = fs::path(MESOTILE_TEST_BINARY_DIR) / "scratch" / "game";

fs::path scratch(const std::string& name) {
  const fs::path dir = scratch_root / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string quoted(const std::string& s) {
  std::ostringstream out;
  out << '\'' << s << '\'';
  return out.str();
}

bool have_display() { return std::getenv("DISPLAY") && *std::getenv("DISPLAY"); }
bool have_xvfb() { return std::system("command -v xvfb-run >/dev/null 2>&1") == 0; }

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct GameRun {
  int status = -1;
  std::string log;
};

// Runs the game with `args`, its stdout and stderr into `log_file`; `window`: under Xvfb unless
// there is a display.
GameRun run_game(const std::string& args, const fs::path& log_file, bool window, const std::string& env = {}) {
  std::ostringstream command;
  command << env << ' ';
  // Under scripts/test.sh --sanitize, leaks inside X11, GLFW and Dear ImGui's GL loader are
  // theirs, as Mesa's are: the suppressions test.sh gives plus these.
  if (const char* lsan = std::getenv("LSAN_OPTIONS")) {
    const fs::path supp = scratch_root / "lsan-game.supp";
    std::string base = lsan;
    const auto at = base.find("suppressions=");
    std::string previous;
    if (at != std::string::npos) previous = read_text(base.substr(at + 13, base.find(':', at) - at - 13));
    std::ofstream(supp) << previous << "leak:libX11\nleak:libxcb\nleak:libglfw\nleak:libGLX\nleak:libGL.so\nleak:libdl\n";
    command << "LSAN_OPTIONS=suppressions=" << quoted(supp.string()) << ":print_suppressions=0 ";
  }
  if (window && !have_display()) command << "xvfb-run -a -s '-screen 0 1280x1024x24' ";
  command << quoted(MESOTILE_GAME) << ' ' << args << (window ? "" : " --headless") << " > " << quoted(log_file.string())
          << " 2>&1";
  const int raw = std::system(command.str().c_str());
  GameRun run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(log_file);
  std::stringstream text;
  text << in.rdbuf();
  run.log = text.str();
  return run;
}

bool wait_for(const fs::path& file, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (fs::exists(file)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// Writes like an editor that saves atomically: the game never sees half a file.
void write_atomic(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  std::ofstream(tmp) << text;
  fs::rename(tmp, path);
}

// materials/bricks.toml with its image paths made absolute and its depth set, in `dir`.
std::string bricks_with_depth(const std::string& depth_line) {
  std::string text = read_text(paths::material_dir() / "bricks.toml");
  const std::string textures = (paths::asset_dir() / "textures").string() + "/";
  text = std::regex_replace(text, std::regex(R"(\.\./assets/textures/)"), textures);
  return std::regex_replace(text, std::regex(R"(depth = 0\.06)"), depth_line);
}

int line_of(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(needle) != std::string::npos) return n;
  return 0;
}

// One torus with a copy of the bricks material, for the hot reload cases.
fs::path torus_scene(const fs::path& dir, const fs::path& material) {
  const fs::path scene = dir / "torus.toml";
  std::ofstream(scene) << "name = \"hot-reload\"\n[[cameras]]\nname = \"front\"\norbit = [20.0, 25.0, 3.2]\n"
                       << "[[objects]]\ngltf = \"" << (paths::asset_dir() / "meshes" / "torus.glb").string() << "\"\n"
                       << "material = \"" << material.string() << "\"\n";
  return scene;
}

// A model as a user brings it: the generated torus without its extras.mesotile_tiling (the
// hint mesotile-assets writes), so the loader gives it auto tiling by its default. `fin`: one
// more triangle on an existing edge, which makes that edge non-manifold (three triangles): the
// tiling refuses it, the loader falls back to the model's UVs.
fs::path user_torus(const fs::path& dir, bool fin = false) {
  scene::GltfOptions options;
  options.load_images = false;
  options.surface.warn = false;  // its UVs' anisotropy: not what these tests are about
  geometry::TriangleMesh mesh = scene::load_gltf(paths::asset_dir() / "meshes" / "torus.glb", options).meshes.at(0).mesh;
  if (fin) {
    const std::uint32_t a = mesh.indices[0], b = mesh.indices[1];
    const glm::vec3 tip = 0.5f * (mesh.positions[a] + mesh.positions[b]) + 0.2f * mesh.normals[a];
    mesh.positions.push_back(tip);
    mesh.normals.push_back(mesh.normals[a]);
    if (!mesh.uvs.empty()) mesh.uvs.push_back(mesh.uvs[a]);
    if (!mesh.tangents.empty()) mesh.tangents.push_back(mesh.tangents[a]);
    const std::uint32_t c = std::uint32_t(mesh.positions.size() - 1);
    mesh.indices.insert(mesh.indices.end(), {b, a, c});
  }
  const fs::path file = dir / (fin ? "torus_fin.glb" : "torus_model.glb");
  scene::write_glb(file, mesh, scene::GlbWriteOptions{});
  return file;
}

// The tile width of the mesh the renderer draws, in metres: tile_scales are metres per UV unit,
// and the shader multiplies UVs by the material's repeat.
double median_tile_width(const geometry::TriangleMesh& mesh, double repeat) {
  std::vector<float> s;
  for (float v : mesh.tile_scales)
    if (v > 0) s.push_back(v);
  if (s.empty()) return 0.0;
  std::nth_element(s.begin(), s.begin() + std::ptrdiff_t(s.size() / 2), s.end());
  return double(s[s.size() / 2]) / repeat;
}

// Polls the world the way the frame loop does until nothing runs in the background.
bool settle(game::World& world, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    world.poll();
    if (!world.busy()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// The index of the first object with a tiling record.
std::size_t tiled_object(const game::World& world) { return world.scene().tilings.at(0).object_index; }

}  // namespace

TEST(Game, ScriptedTourOfTheDefaultSceneUnderXvfbMatchesItsGolden) {
  if (!have_display() && !have_xvfb()) GTEST_SKIP() << "no DISPLAY and no xvfb-run (apt-get install xvfb xauth)";
  const fs::path dir = scratch("tour");
  const fs::path shot = dir / "gallery_tour.png";
  const GameRun run = run_game("--frames 3 --path tour --size 320x180 --screenshot " + quoted(shot.string()), dir / "log.txt", true);
  ASSERT_EQ(run.status, 0) << run.log;
  EXPECT_NE(run.log.find("llvmpipe"), std::string::npos) << "the renderer string is logged";
  ASSERT_TRUE(fs::exists(shot)) << run.log;
  // llvmpipe, as every frame test: at most 0.1% of pixels over 5/255 (image/compare.h).
  const ImageComparison c = compare_with_golden(fs::path(MESOTILE_TEST_SOURCE_DIR) / "game" / "golden" / "gallery_tour.png",
                                                read_image(shot), fs::path(MESOTILE_TEST_BINARY_DIR) / "game" / "actual",
                                                "gallery_tour");
  EXPECT_TRUE(c.passed) << c.summary() << " (actual and diff in build/tests/game/actual/)";
}

TEST(Game, MaterialHotReloadSwapsInANewDepthAndKeepsTheLastGoodVersionOnAnError) {
  const fs::path dir = scratch("hot_reload");
  const fs::path material = dir / "bricks.toml";
  write_atomic(material, bricks_with_depth("depth = 0.06"));
  const fs::path scene = torus_scene(dir, material);
  const fs::path a = dir / "a.png", b = dir / "b.png", c = dir / "c.png";
  GameRun run;
  std::thread game([&] {
    run = run_game(quoted(scene.string()) + " --frames 1 --size 256x192 --no-shadows --timeout 100 --screenshot " +
                       quoted(a.string()) + " --reload-shots " + quoted(b.string() + "," + c.string()),
                   dir / "log.txt", false);
  });
  // Edited while the game runs: a deeper relief (rebaked in the background), then a typo.
  const bool started = wait_for(a, 60);
  if (started) write_atomic(material, bricks_with_depth("depth = 0.25"));
  const bool reloaded = started && wait_for(b, 90);
  const std::string broken = bricks_with_depth("depth = \"deep\"");
  if (reloaded) write_atomic(material, broken);
  game.join();
  ASSERT_TRUE(started && reloaded) << run.log;
  ASSERT_EQ(run.status, 0) << run.log;

  const Image before = read_image(a), deeper = read_image(b), after_error = read_image(c);
  const ImageComparison changed = compare_images(before, deeper);
  EXPECT_GT(changed.mean_difference, 0.005) << "a depth of 0.25 instead of 0.06 changes the look: " << changed.summary();
  EXPECT_GT(changed.failing_fraction, 0.05) << changed.summary();
  const ImageComparison kept = compare_images(deeper, after_error, {0.0f, 0.0});
  EXPECT_TRUE(kept.passed) << "a broken material keeps the last good version: " << kept.summary();
  // The error names the file and the line of the bad key, with its stable id.
  const std::string where = material.string() + ":" + std::to_string(line_of(broken, "depth = \"deep\""));
  EXPECT_NE(run.log.find(where), std::string::npos) << "expected " << where << " in:\n" << run.log;
  EXPECT_NE(run.log.find("error[config-type]"), std::string::npos) << run.log;
  EXPECT_NE(run.log.find("keeping the last good version"), std::string::npos) << run.log;
}

TEST(Game, ShaderHotReloadKeepsTheLastGoodProgramAndNamesFileAndLine) {
  const fs::path dir = scratch("shader_reload");
  const fs::path shaders = dir / "shaders";
  fs::copy(paths::shader_dir(), shaders, fs::copy_options::recursive);
  const fs::path material = dir / "bricks.toml";
  write_atomic(material, bricks_with_depth("depth = 0.06"));
  const fs::path scene = torus_scene(dir, material);
  const fs::path a = dir / "a.png", b = dir / "b.png";
  const fs::path vdm = shaders / "surface" / "vdm.frag";
  ASSERT_TRUE(fs::exists(vdm));
  GameRun run;
  std::thread game([&] {
    run = run_game("--frames 1 --size 256x192 --no-shadows --timeout 60 --screenshot " + quoted(a.string()) +
                       " --reload-shots " + quoted(b.string()) + " " + quoted(scene.string()),
                   dir / "log.txt", false, "MESOTILE_SHADER_DIR=" + quoted(shaders.string()));
  });
  const bool started = wait_for(a, 60);
  const std::string original = read_text(vdm);
  if (started) write_atomic(vdm, original + "\nthis is not GLSL;\n");
  game.join();
  ASSERT_TRUE(started) << run.log;
  ASSERT_EQ(run.status, 0) << run.log;
  const int bad_line = line_of(original + "\nthis is not GLSL;\n", "this is not GLSL");
  const std::string where = "vdm.frag:" + std::to_string(bad_line);
  EXPECT_NE(run.log.find(where), std::string::npos) << "expected " << where << " in:\n" << run.log;
  EXPECT_NE(run.log.find("keeping the last good program"), std::string::npos) << run.log;
  const ImageComparison kept = compare_images(read_image(a), read_image(b), {0.0f, 0.0});
  EXPECT_TRUE(kept.passed) << kept.summary();
}

TEST(Game, EverySharedModelLoadsFromTheCommandLineAndBoxGetsAutoTiling) {
  const auto shared = paths::shared_asset_dir();
  if (!shared) GTEST_SKIP() << "../shared/assets is absent (a fresh clone): nothing to load";
  const fs::path dir = scratch("shared_models");
  const std::vector<std::string> models = {"models/ClearcoatWicker.glb", "models/Fox.glb", "models/geosphere.gltf",
                                           "models/textured_unit_cube.gltf", "models/torusknot.gltf",
                                           "models/spot/spot_triangulated.gltf",
                                           "reference/NormalTangentMirrorTest/NormalTangentMirrorTest.glb"};
  // One headless game per model, all at once (each is mostly load time on one core).
  std::vector<GameRun> runs(models.size());
  std::vector<std::thread> games;
  for (std::size_t i = 0; i < models.size(); ++i)
    games.emplace_back([&, i] {
      const std::string stem = fs::path(models[i]).stem().string();
      runs[i] = run_game(quoted((*shared / models[i]).string()) + " --material bricks --frames 1 --size 128x96 --no-shadows --screenshot " +
                             quoted((dir / (stem + ".png")).string()),
                         dir / (stem + ".txt"), false);
    });
  for (auto& g : games) g.join();
  for (std::size_t i = 0; i < models.size(); ++i) {
    SCOPED_TRACE(models[i]);
    EXPECT_EQ(runs[i].status, 0) << runs[i].log;
    EXPECT_TRUE(fs::exists(dir / (fs::path(models[i]).stem().string() + ".png"))) << runs[i].log;
  }
  // Box.glb has no TEXCOORD_0. From the command line (and dropped on the window, which loads the
  // same way: World::load with the --material) it gets engine-made coordinates and renders.
  const fs::path box_model = *shared / "models/Box.glb";
  const GameRun box = run_game(quoted(box_model.string()) + " --material bricks --frames 1 --size 128x96 --no-shadows --screenshot " +
                                   quoted((dir / "Box.png").string()),
                               dir / "box.txt", false);
  EXPECT_EQ(box.status, 0) << box.log;
  EXPECT_TRUE(fs::exists(dir / "Box.png")) << box.log;
  // Where a scene asks for its UVs, the documented error (geometry/surface.h, require_vdm_attributes).
  const fs::path box_scene = dir / "box_uv.toml";
  std::ofstream(box_scene) << "name = \"box-uv\"\n[[objects]]\ngltf = \"" << box_model.string() << "\"\n"
                           << "material = \"bricks\"\ntiling = \"uv\"\n";
  const GameRun box_uv = run_game(quoted(box_scene.string()) + " --frames 1 --size 128x96", dir / "box_uv.txt", false);
  EXPECT_EQ(box_uv.status, 1) << box_uv.log;
  EXPECT_NE(box_uv.log.find("error[mesh-invalid]"), std::string::npos) << box_uv.log;
  EXPECT_NE(box_uv.log.find("has no texture coordinates"), std::string::npos) << box_uv.log;
  EXPECT_NE(box_uv.log.find("Box.glb"), std::string::npos) << box_uv.log;
}

TEST(Game, WalkingStandsOnTheFloorAndStopsAtWalls) {
  auto context = render::GLContext::create({.kind = render::ContextKind::Headless, .width = 64, .height = 64, .debug = false});
  log::Capture quiet;  // the loader's anisotropy warnings
  game::World world;
  world.load(game::default_scene());
  const game::SceneQuery query(world.renderer());

  // From the entrance camera, the feet settle on the floor's top (y = 0).
  game::WalkCamera walker = game::WalkCamera::looking(world.scene().camera("entrance"));
  walker.settle(query);
  EXPECT_NEAR(walker.feet.y, 0.0f, 0.01f);
  EXPECT_NEAR(walker.camera(world.renderer().bounds()).eye.y, 1.6f, 0.01f);

  // Straight ahead (toward -Z) stands the capsule's pedestal (1 m high, front face at z = -4.05):
  // the walker stops a body radius short of it and stays on the floor.
  for (int i = 0; i < 100; ++i) walker.walk(0.2f, 0.0f, query);
  EXPECT_NEAR(walker.feet.z, -4.05f + 0.3f, 0.05f);
  EXPECT_NEAR(walker.feet.y, 0.0f, 0.01f);

  // Along x = -2 nothing is in the way until the back wall (front face at z = -5.7).
  walker.feet = {-2.0f, 0.0f, 0.0f};
  walker.yaw = 180.0f;
  for (int i = 0; i < 100; ++i) walker.walk(0.2f, 0.0f, query);
  EXPECT_NEAR(walker.feet.z, -5.7f + 0.3f, 0.05f);
  EXPECT_NEAR(walker.feet.y, 0.0f, 0.01f);

  // A ray from the entrance toward the top of the torus's ring (its centre is the hole) picks it.
  const glm::vec3 eye = world.scene().camera("entrance").eye;
  const auto hit = query.cast(eye, glm::normalize(glm::vec3(1.2f, 1.62f + 0.45f, -2.6f) - eye));
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(world.renderer().object(hit->object).name.rfind("torus/", 0), 0u) << world.renderer().object(hit->object).name;
}

// The panel's tile size control calls World::set_object_tiling; the frame loop's poll() starts the
// rebuild on a worker and swaps the new mesh in once it is ready.
TEST(Game, PanelTileSizeRebuildsAnAutoTiledModelInTheBackground) {
  auto context = render::GLContext::create({.kind = render::ContextKind::Headless, .width = 64, .height = 64, .debug = false});
  const fs::path dir = scratch("tiling_panel");
  const fs::path model = user_torus(dir);
  log::Capture log;
  game::World world;
  world.load(model, paths::material_dir() / "bricks.toml");
  ASSERT_FALSE(world.scene().tilings.empty());
  const std::size_t object = tiled_object(world);
  const render::ObjectTiling* record = world.tiling_of(object);
  ASSERT_NE(record, nullptr);
  ASSERT_EQ(record->mode, tiling::TilingMode::Auto) << "a glTF model without a tiling hint gets auto tiling";
  ASSERT_NE(world.tiling_slot(object), nullptr);
  EXPECT_TRUE(world.tiling_slot(object)->has_uvs) << "the panel offers the uv/auto switch";
  const game::TilingRequest before = world.tiling_request(object);
  EXPECT_NEAR(median_tile_width(world.renderer().object(object).mesh, before.repeat), before.options.tile_size,
              0.15 * before.options.tile_size);
  const scene::Camera camera = world.scene().camera();
  world.render(camera, world.scene().description.light, render::RenderMode{}, 160, 120);
  const Image frame_before = world.read_frame();

  game::TilingRequest smaller = before;
  smaller.options.tile_size = 0.5 * before.options.tile_size;
  ASSERT_TRUE(world.set_object_tiling(object, smaller));
  world.poll();
  EXPECT_TRUE(world.busy()) << "the rebuild runs in the background";
  EXPECT_EQ(world.tiling_request(object).options.tile_size, before.options.tile_size) << "the old mesh stays until it is done";
  EXPECT_EQ(world.tiling_target(object).options.tile_size, smaller.options.tile_size) << "the panel shows what was asked for";
  ASSERT_TRUE(settle(world, 90)) << log.text();

  EXPECT_EQ(world.tiling_events(), 1);
  EXPECT_TRUE(world.tiling_slot(object)->error.empty()) << world.tiling_slot(object)->error;
  record = world.tiling_of(object);
  EXPECT_EQ(record->options.tile_size, smaller.options.tile_size);
  EXPECT_EQ(world.tiling_slot(object)->version, 1);
  const double width = median_tile_width(world.renderer().object(object).mesh, record->repeat);
  EXPECT_NEAR(width, smaller.options.tile_size, 0.15 * smaller.options.tile_size) << "the tile width follows the new tile size";
  EXPECT_NEAR(record->stats.tile_width_median, smaller.options.tile_size, 0.15 * smaller.options.tile_size);
  EXPECT_GE(record->stats.scale_within_20, 0.9) << "the quality numbers are the new tiling's";
  world.render(camera, world.scene().description.light, render::RenderMode{}, 160, 120);
  const ImageComparison changed = compare_images(frame_before, world.read_frame());
  EXPECT_GT(changed.failing_fraction, 0.02) << "bricks half the size look different: " << changed.summary();

  // Symmetry and alignment go the same way; and back to the model's own UVs.
  game::TilingRequest other = world.tiling_request(object);
  other.options.symmetry = 4;
  other.options.align = tiling::Alignment::Smooth;
  world.set_object_tiling(object, other);
  ASSERT_TRUE(settle(world, 90)) << log.text();
  EXPECT_EQ(world.tiling_of(object)->options.symmetry, 4);
  EXPECT_EQ(world.tiling_of(object)->options.align, tiling::Alignment::Smooth);
  // The panel's refine: the object drawn subdivided once, four times the triangles of its source
  // (a request that differed only there was taken for the same before 2026-12-25c, and dropped).
  game::TilingRequest refined = world.tiling_request(object);
  refined.options.refine = 1;
  ASSERT_TRUE(world.set_object_tiling(object, refined));
  ASSERT_TRUE(settle(world, 90)) << log.text();
  EXPECT_EQ(world.tiling_of(object)->options.refine, 1);
  EXPECT_EQ(world.tiling_of(object)->stats.faces, 4 * world.tiling_of(object)->source.triangle_count());
  EXPECT_EQ(world.renderer().object(object).mesh.triangle_count(), 4 * world.tiling_of(object)->source.triangle_count());
  game::TilingRequest uv = world.tiling_request(object);
  uv.mode = tiling::TilingMode::Uv;
  world.set_object_tiling(object, uv);
  ASSERT_TRUE(settle(world, 30)) << log.text();
  EXPECT_EQ(world.tiling_of(object)->mode, tiling::TilingMode::Uv);
  EXPECT_EQ(world.renderer().object(object).mesh.uvs, world.tiling_of(object)->source.uvs) << "the model's own UVs";
  EXPECT_EQ(world.tiling_events(), 4);
}

// The loader could not tile the model (a non-manifold edge) and fell back to its UVs; asking for
// auto tiling fails in the background, and the object keeps the mesh it had, with the error named.
TEST(Game, AFailingTilingRebuildKeepsTheLastGoodMeshAndNamesTheError) {
  auto context = render::GLContext::create({.kind = render::ContextKind::Headless, .width = 64, .height = 64, .debug = false});
  const fs::path dir = scratch("tiling_failure");
  const fs::path model = user_torus(dir, true);
  log::Capture log;
  game::World world;
  world.load(model, paths::material_dir() / "bricks.toml");
  const std::size_t object = tiled_object(world);
  ASSERT_EQ(world.tiling_of(object)->mode, tiling::TilingMode::Uv) << "the loader's fallback: " << log.text();
  const geometry::TriangleMesh kept = world.renderer().object(object).mesh;

  game::TilingRequest automatic = world.tiling_request(object);
  automatic.mode = tiling::TilingMode::Auto;
  ASSERT_TRUE(world.set_object_tiling(object, automatic));
  ASSERT_TRUE(settle(world, 90)) << log.text();
  EXPECT_EQ(world.tiling_events(), 1);
  const game::TilingSlot* slot = world.tiling_slot(object);
  EXPECT_NE(slot->error.find("error[mesh-invalid]"), std::string::npos) << slot->error;
  EXPECT_NE(slot->error.find("non-manifold"), std::string::npos) << slot->error;
  EXPECT_NE(slot->error.find("torus_fin.glb"), std::string::npos) << "the error names the model: " << slot->error;
  EXPECT_TRUE(log.contains("keeping the last good coordinates")) << log.text();
  EXPECT_EQ(slot->version, 0);
  EXPECT_EQ(world.tiling_of(object)->mode, tiling::TilingMode::Uv);
  const geometry::TriangleMesh& now = world.renderer().object(object).mesh;
  EXPECT_EQ(now.positions, kept.positions);
  EXPECT_EQ(now.uvs, kept.uvs);
  EXPECT_EQ(now.indices, kept.indices);
  // The renderer still draws it: alpha is the coverage mask (SceneRenderer::render clears it to 0).
  world.render(world.scene().camera(), world.scene().description.light, render::RenderMode{}, 64, 48);
  const Image frame = world.read_frame();
  int covered = 0;
  for (int y = 0; y < frame.height; ++y)
    for (int x = 0; x < frame.width; ++x) covered += frame.at(x, y, 3) > 0.5f;
  EXPECT_GT(covered, 64 * 48 / 10);
}

// A material file whose tiling keys change re-tiles the objects using it, in the background.
TEST(Game, MaterialReloadWithANewTileSizeRetilesItsObjects) {
  auto context = render::GLContext::create({.kind = render::ContextKind::Headless, .width = 64, .height = 64, .debug = false});
  const fs::path dir = scratch("tiling_reload");
  const fs::path model = user_torus(dir);
  const fs::path material = dir / "bricks.toml";
  const std::string text = bricks_with_depth("depth = 0.06");
  ASSERT_NE(text.find("tile_size = 0.30"), std::string::npos);
  write_atomic(material, text);
  log::Capture log;
  game::World world;
  world.load(model, material);
  const std::size_t object = tiled_object(world);
  ASSERT_EQ(world.tiling_of(object)->mode, tiling::TilingMode::Auto);
  ASSERT_DOUBLE_EQ(world.tiling_of(object)->options.tile_size, 0.30);

  // Later than the load's stamp, and a different size: FileStamps sees it whatever the clock.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  // Polls until a reload past `seen` events has finished (two minutes at most).
  auto await_reload = [&](int seen) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while ((world.reload_events() == seen || world.busy()) && std::chrono::steady_clock::now() < until) {
      world.poll();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  };
  write_atomic(material, std::regex_replace(text, std::regex(R"(tile_size = 0\.30)"), "tile_size = 0.45  # bigger"));
  await_reload(0);
  ASSERT_EQ(world.reload_events(), 1) << log.text();
  ASSERT_FALSE(world.busy()) << log.text();
  EXPECT_EQ(world.tiling_events(), 1) << log.text();
  EXPECT_DOUBLE_EQ(world.tiling_of(object)->options.tile_size, 0.45);
  EXPECT_NEAR(median_tile_width(world.renderer().object(object).mesh, world.tiling_of(object)->repeat), 0.45, 0.15 * 0.45);
  EXPECT_TRUE(log.contains("the tiling keys changed")) << log.text();

  // An edit that leaves the tiling keys alone re-tiles nothing (and keeps the panel's edits).
  game::TilingRequest edited = world.tiling_request(object);
  edited.options.tile_size = 0.2;
  world.set_object_tiling(object, edited);
  ASSERT_TRUE(settle(world, 90));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  write_atomic(material, std::regex_replace(text, std::regex(R"(tile_size = 0\.30)"), "tile_size = 0.45  # bigger, again"));
  await_reload(1);
  EXPECT_EQ(world.reload_events(), 2);
  EXPECT_EQ(world.tiling_events(), 2) << "only the panel's rebuild";
  EXPECT_DOUBLE_EQ(world.tiling_of(object)->options.tile_size, 0.2);
}
