// mesotile-game as a program: the scripted tour of the default scene under Xvfb matches its
// golden; hot reload of a material (new depth: the next screenshot changes; broken: the look is
// kept and the error names file and line) and of a shader; every shared model loads from the
// command line, and Box.glb (no UVs) fails with the documented error; the walker stands on the
// floor and stops at walls and pedestals.
#include "cameras.h"
#include "world.h"

#include <mesotile/core/log.h>
#include <mesotile/core/paths.h>
#include <mesotile/image/compare.h>
#include <mesotile/image/image.h>
#include <mesotile/render/context.h>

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

TEST(Game, EverySharedModelLoadsFromTheCommandLineAndBoxFailsForLackOfUvs) {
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
  // Box.glb has no TEXCOORD_0: the documented error (geometry/surface.h, require_vdm_attributes).
  const GameRun box = run_game(quoted((*shared / "models/Box.glb").string()) + " --material bricks --frames 1 --size 128x96",
                           dir / "box.txt", false);
  EXPECT_EQ(box.status, 1) << box.log;
  EXPECT_NE(box.log.find("error[mesh-invalid]"), std::string::npos) << box.log;
  EXPECT_NE(box.log.find("has no texture coordinates"), std::string::npos) << box.log;
  EXPECT_NE(box.log.find("Box.glb"), std::string::npos) << box.log;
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
