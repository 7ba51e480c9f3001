#include <mesotile/core/error.h>
#include <mesotile/render/shader_source.h>

#include <gtest/gtest.h>

using namespace mesotile;
using namespace mesotile::render;

namespace {
const fs::path fixtures = fs::path(MESOTILE_TEST_SOURCE_DIR) / "fixtures" / "shaders";
}

TEST(ShaderSource, VersionStaysFirstThenDefinesThenLineDirectives) {
  const auto source = preprocess_shader(fixtures / "broken_include.frag", {fixtures}, {"MT_TEST 1"});
  EXPECT_EQ(source.text.rfind("#version 450 core\n#define MT_TEST 1\n#line 2 0\n", 0), 0u) << source.text;
  ASSERT_EQ(source.files.size(), 2u);
  EXPECT_EQ(source.files[1], "shaders/lib/broken.glsl");
  EXPECT_NE(source.text.find("#line 100001 1\n"), std::string::npos);
  EXPECT_NE(source.text.find("#line 5 0\n"), std::string::npos) << "back in the including file after line 4";
}

TEST(ShaderSource, EachFileIsIncludedOnce) {
  const auto source = preprocess_shader(fixtures / "twice.frag", {fixtures});
  std::size_t count = 0;
  for (std::size_t at = 0; (at = source.text.find("float once_marker", at)) != std::string::npos; ++at) ++count;
  EXPECT_EQ(count, 1u);
}

TEST(ShaderSource, MissingIncludeNamesTheIncludingFileAndLine) {
  try {
    preprocess_shader(fixtures / "missing_include.frag", {fixtures});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::IncludeNotFound);
    EXPECT_EQ(e.file(), "shaders/missing_include.frag");
    EXPECT_EQ(e.line(), 3);
  }
}

TEST(ShaderSource, IncludeCycleIsAnError) {
  try {
    preprocess_shader(fixtures / "cycle_a.glsl", {fixtures});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::IncludeCycle);
  }
}

TEST(ShaderSource, DriverLogsAreMappedToFilesAndLines) {
  const std::vector<std::string> files{"shaders/main.frag", "shaders/lib/a.glsl"};
  ShaderMessage first;
  // Mesa's format.
  EXPECT_EQ(map_shader_log("1:100007(12): error: `x' undeclared\n", files, &first), "shaders/lib/a.glsl:7: error: `x' undeclared\n");
  EXPECT_EQ(first.file, "shaders/lib/a.glsl");
  EXPECT_EQ(first.line, 7);
  // Mesa's stale source-string number: the file comes from the line number.
  EXPECT_EQ(map_shader_log("0:100004(13): error: e\n", files), "shaders/lib/a.glsl:4: error: e\n");
  // NVIDIA's format.
  EXPECT_EQ(map_shader_log("0(3) : error C1008: undefined variable\n", files), "shaders/main.frag:3: error C1008: undefined variable\n");
  // Lines without a location pass through.
  EXPECT_EQ(map_shader_log("link failed\n", files), "link failed\n");
}
