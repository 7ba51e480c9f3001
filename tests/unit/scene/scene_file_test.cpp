#include <mesotile/core/error.h>
#include <mesotile/core/paths.h>
#include <mesotile/scene/scene_file.h>

#include <gtest/gtest.h>

using namespace mesotile;

namespace {
// Scene text parsed as if it were a file in assets/scenes/ (so ../meshes/... resolves).
scene::SceneFile parse(const std::string& text) {
  return scene::parse_scene_file(text, paths::asset_dir() / "scenes" / "test.toml");
}
void expect_error(const std::string& text, ErrorId id, int line, const std::string& needle) {
  try {
    parse(text);
    FAIL() << "no error for:\n" << text;
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), id) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(e.file().find("test.toml"), std::string::npos);
  }
}
const std::string kObject = "[[objects]]\ngltf = \"../meshes/torus.glb\"\nmaterial = \"weave\"\n";
}  // namespace

TEST(SceneFile, ParsesObjectsCamerasLightAndMode) {
  const auto s = parse("name = \"t\"\nmode = \"pom-16\"\n[light]\nazimuth = 90.0\nelevation = 0.0\n"
                       "[[cameras]]\nname = \"a\"\norbit = [10.0, 20.0, 5.0]\n"
                       "[[cameras]]\nname = \"b\"\neye = [0, 1, 5]\ntarget = [0, 0, 0]\nfov = 30.0\n" +
                       kObject + "position = [1, 2, 3]\nscale = 2.0\nmaterials = { torus = \"bricks\" }\n");
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.mode, "pom-16");
  EXPECT_NEAR(s.light.direction.x, 1.0f, 1e-6f);  // azimuth 90: from +X (DESIGN 10)
  ASSERT_EQ(s.cameras.size(), 2u);
  EXPECT_TRUE(s.cameras[0].orbit);
  EXPECT_EQ(s.cameras[0].orbit_angles, glm::vec3(10, 20, 5));
  EXPECT_FALSE(s.cameras[1].orbit);
  EXPECT_EQ(s.cameras[1].fov_y_degrees, 30.0f);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].material->filename(), "weave.toml");
  ASSERT_EQ(s.objects[0].materials.size(), 1u);
  EXPECT_EQ(s.objects[0].materials[0].first, "torus");
  EXPECT_EQ(s.objects[0].materials[0].second.filename(), "bricks.toml");
  // Translate then scale: the origin lands at the position, a unit offset doubles.
  EXPECT_EQ(glm::vec3(s.objects[0].transform * glm::vec4(0, 0, 0, 1)), glm::vec3(1, 2, 3));
  EXPECT_EQ(glm::vec3(s.objects[0].transform * glm::vec4(1, 0, 0, 1)), glm::vec3(3, 2, 3));
}

TEST(SceneFile, EveryShippedSceneParses) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(paths::asset_dir() / "scenes")) {
    if (entry.path().extension() != ".toml") continue;
    if (entry.path().filename().string().find("-shared-") != std::string::npos && !paths::shared_asset_dir()) continue;
    EXPECT_NO_THROW(scene::load_scene_file(entry.path())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 16);
}

TEST(SceneFile, ErrorsNameFileLineAndKey) {
  expect_error(kObject + "positon = [0, 0, 0]\n", ErrorId::ConfigUnknownKey, 4, "unknown key objects[0].positon");
  expect_error("[light]\nazimut = 3.0\n" + kObject, ErrorId::ConfigUnknownKey, 2, "light.azimut");
  expect_error("[light]\nelevation = 95.0\n" + kObject, ErrorId::ConfigRange, 2, "light.elevation = 95");
  expect_error(kObject + "position = [0, 0]\n", ErrorId::ConfigType, 4, "objects[0].position");
  expect_error("[[objects]]\nmaterial = \"weave\"\n", ErrorId::ConfigMissingKey, 1, "objects[0].gltf is required");
  expect_error("[[objects]]\ngltf = \"../meshes/nothing.glb\"\n", ErrorId::FileNotFound, 2, "nothing.glb");
  expect_error("[[objects]]\ngltf = \"../meshes/torus.glb\"\nmaterial = \"marble\"\n", ErrorId::FileNotFound, 3,
               "no such material");
  expect_error("[[cameras]]\norbit = [0, 0, 1]\neye = [0, 0, 1]\ntarget = [0, 0, 0]\n" + kObject, ErrorId::ConfigRange, 2,
               "together with eye");
  expect_error("name = \"x\"\n", ErrorId::ConfigMissingKey, 1, "objects is required");
  expect_error("name = \"x\n", ErrorId::ParseError, 1, "");
}

TEST(SceneFile, ObjectTilingIsOptionalAndEitherMode) {
  const auto s = parse(kObject + "tiling = \"uv\"\n" + kObject + "tiling = \"auto\"\n" + kObject);
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].tiling, tiling::TilingMode::Uv);
  EXPECT_EQ(s.objects[1].tiling, tiling::TilingMode::Auto);
  EXPECT_FALSE(s.objects[2].tiling) << "absent: the material and the model decide";
}

TEST(SceneFile, ObjectTilingErrorsNameTheLineAndTheChoices) {
  // Line 4: the key's own line inside the second table's body (kObject is 3 lines).
  expect_error(kObject + "tiling = \"UV\"\n", ErrorId::ConfigRange, 4, "objects[0].tiling = \"UV\" is not allowed");
  expect_error(kObject + "tiling = \"atlas\"\n", ErrorId::ConfigRange, 4, "\"auto\" \"uv\"");
  expect_error(kObject + kObject + "tiling = true\n", ErrorId::ConfigType, 7, "objects[1].tiling is a boolean");
  expect_error(kObject + "[objects.tiling]\nmode = \"uv\"\n", ErrorId::ConfigType, 4, "objects[0].tiling is a table");
}

TEST(SceneFile, TilingPrecedenceIsObjectThenMaterialThenModelThenAuto) {
  using tiling::TilingMode;
  const std::optional<TilingMode> none;
  EXPECT_EQ(scene::effective_tiling_mode(none, none, none), TilingMode::Auto) << "a model's UVs are an atlas unless it says so";
  EXPECT_EQ(scene::effective_tiling_mode(none, none, TilingMode::Uv), TilingMode::Uv) << "a model that says uv keeps its UVs (the rounded box)";
  EXPECT_EQ(scene::effective_tiling_mode(none, TilingMode::Auto, TilingMode::Uv), TilingMode::Auto) << "the material over the model";
  EXPECT_EQ(scene::effective_tiling_mode(none, TilingMode::Uv, TilingMode::Auto), TilingMode::Uv);
  EXPECT_EQ(scene::effective_tiling_mode(TilingMode::Uv, TilingMode::Auto, TilingMode::Auto), TilingMode::Uv) << "the scene over all";
  EXPECT_EQ(scene::effective_tiling_mode(TilingMode::Auto, TilingMode::Uv, TilingMode::Uv), TilingMode::Auto);
}
