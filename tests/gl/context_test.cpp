#include "gl_test.h"

#include <mesotile/core/log.h>
#include <mesotile/render/uniforms.h>
#include <mesotile/render/shader_program.h>

#include <epoxy/gl.h>

#include <cstdlib>

using namespace mesotile;

TEST(Context, AutomaticIsHeadlessWithoutDisplay) {
  const char* saved = std::getenv("DISPLAY");
  const std::string display = saved ? saved : "";
  ::unsetenv("DISPLAY");
  EXPECT_TRUE(render::headless_by_default());
  {
    auto context = render::GLContext::create();
    EXPECT_TRUE(context->headless());
    GLint major = 0, minor = 0, mask = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &mask);
    EXPECT_EQ(major * 10 + minor, 45);
    EXPECT_TRUE(mask & GL_CONTEXT_CORE_PROFILE_BIT);
    EXPECT_FALSE(context->renderer().empty());
  }
  if (saved) ::setenv("DISPLAY", display.c_str(), 1);
}

using GLState = test::GLTest;

TEST_F(GLState, DebugMessagesReachTheLog) {
  log::Capture capture;
  glDebugMessageInsert(GL_DEBUG_SOURCE_APPLICATION, GL_DEBUG_TYPE_MARKER, 42, GL_DEBUG_SEVERITY_MEDIUM, -1, "hello from the test");
  EXPECT_TRUE(capture.contains("hello from the test")) << capture.text();
}

// The C++ mirrors of the uniform blocks have exactly the size GL computes for the GLSL blocks.
TEST_F(GLState, UniformBlocksMatchTheirCppMirrors) {
  render::ShaderProgram program({"builtin/lit", {{render::ShaderStage::Vertex, "builtin/lit.vert"},
                                                 {render::ShaderStage::Fragment, "builtin/lit.frag"}}, {}});
  auto block_size = [&](const char* name) {
    const GLuint index = glGetUniformBlockIndex(program.id(), name);
    EXPECT_NE(index, GL_INVALID_INDEX) << name;
    GLint size = 0;
    glGetActiveUniformBlockiv(program.id(), index, GL_UNIFORM_BLOCK_DATA_SIZE, &size);
    return size;
  };
  EXPECT_EQ(block_size("Frame"), GLint(sizeof(render::FrameUniforms)));
  EXPECT_EQ(block_size("Object"), GLint(sizeof(render::ObjectUniforms)));
}
