#include "gl_test.h"

#include <mesotile/core/error.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/shader_program.h>

#include <epoxy/gl.h>

#include <fstream>

using namespace mesotile;
using render::ShaderStage;

namespace {
const fs::path fixtures = fs::path(MESOTILE_TEST_SOURCE_DIR) / "fixtures" / "shaders";

Image draw_fullscreen(const render::ShaderProgram& program) {
  GLuint vao = 0;
  glCreateVertexArrays(1, &vao);
  auto frame = render::capture_offscreen({4, 4, 1}, [&] {
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    program.use();
    glBindVertexArray(vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  });
  glDeleteVertexArrays(1, &vao);
  return frame.color;
}
}  // namespace

using ShaderProgramTest = test::GLTest;

TEST_F(ShaderProgramTest, CompileErrorNamesTheIncludedFileAndLine) {
  try {
    render::ShaderProgram program({"broken", {{ShaderStage::Vertex, fixtures / "solid.vert"},
                                              {ShaderStage::Fragment, fixtures / "broken_include.frag"}}, {}});
    FAIL() << "the fixture must not compile";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::ShaderCompile);
    EXPECT_NE(e.file().find("lib/broken.glsl"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 4) << e.what();
    EXPECT_NE(std::string(e.what()).find("broken.glsl:4: "), std::string::npos) << e.what();
  }
}

TEST_F(ShaderProgramTest, FailedReloadKeepsTheLastGoodProgram) {
  const fs::path dir = fs::path(MESOTILE_TEST_BINARY_DIR) / "scratch" / "reload";
  fs::create_directories(dir);
  fs::copy_file(fixtures / "solid.vert", dir / "solid.vert", fs::copy_options::overwrite_existing);
  fs::copy_file(fixtures / "solid.frag", dir / "solid.frag", fs::copy_options::overwrite_existing);
  render::ShaderProgram program({"solid", {{ShaderStage::Vertex, dir / "solid.vert"}, {ShaderStage::Fragment, dir / "solid.frag"}}, {}});
  EXPECT_NEAR(draw_fullscreen(program).at(1, 1, 1), 0.5f, 1e-3f);

  std::ofstream(dir / "solid.frag") << "#version 450 core\nlayout(location = 0) out vec4 o_color;\nvoid main() { o_color = vec4(0.25, oops, 0.75, 1.0); }\n";
  const unsigned good = program.id();
  {
    log::Capture capture;
    EXPECT_FALSE(program.reload());
    EXPECT_TRUE(capture.contains("keeping the last good program"));
  }
  EXPECT_EQ(program.id(), good);
  EXPECT_NE(program.last_error().find("solid.frag:3: "), std::string::npos) << program.last_error();
  EXPECT_NEAR(draw_fullscreen(program).at(1, 1, 1), 0.5f, 1e-3f) << "the old program still draws";

  std::ofstream(dir / "solid.frag") << "#version 450 core\nlayout(location = 0) out vec4 o_color;\nvoid main() { o_color = vec4(0.25, 1.0, 0.75, 1.0); }\n";
  EXPECT_TRUE(program.reload());
  EXPECT_TRUE(program.last_error().empty());
  EXPECT_NEAR(draw_fullscreen(program).at(1, 1, 1), 1.0f, 1e-3f) << "the new program draws";
}

TEST_F(ShaderProgramTest, MissingShaderFileIsFileNotFound) {
  try {
    render::ShaderProgram program({"missing", {{ShaderStage::Vertex, fixtures / "nope.vert"}}, {}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::FileNotFound);
  }
}
