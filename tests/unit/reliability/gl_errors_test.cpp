// The catalogue entries that need a GL context (label gl): GLContext, ShaderLink, InvalidValue
// for a framebuffer, SceneInvalid from the scene loader.
#include "reliability.h"

#include <mesotile/render/context.h>
#include <mesotile/render/framebuffer.h>
#include <mesotile/render/scene_loader.h>
#include <mesotile/render/shader_program.h>

#include <cstdlib>

using namespace mesotile;
using test::error_of;

namespace {

std::unique_ptr<render::GLContext>& context() {
  static std::unique_ptr<render::GLContext> c = render::GLContext::create({.kind = render::ContextKind::Headless});
  return c;
}

}  // namespace

TEST(GLCatalogue, WindowWithoutADisplayIsGLContext) {
  const char* display = std::getenv("DISPLAY");
  const std::string saved = display ? display : "";
  ::unsetenv("DISPLAY");
  ::unsetenv("WAYLAND_DISPLAY");
  std::string what;
  EXPECT_EQ(error_of([&] { render::GLContext::create({.kind = render::ContextKind::Window}); }, &what), ErrorId::GLContext);
  if (display) ::setenv("DISPLAY", saved.c_str(), 1);
}

TEST(GLCatalogue, ProgramThatDoesNotLinkIsShaderLink) {
  context()->make_current();
  const fs::path dir = test::scratch("gl_link");
  test::write_text(dir / "link.vert", "#version 450 core\nvoid main() { gl_Position = vec4(0.0); }\n");
  // Declared, never defined: every stage compiles, the link fails.
  test::write_text(dir / "link.frag", "#version 450 core\nvec4 colour_of_nothing();\nout vec4 c;\nvoid main() { c = colour_of_nothing(); }\n");
  render::ShaderProgramDesc desc;
  desc.name = "link";
  desc.stages = {{render::ShaderStage::Vertex, dir / "link.vert"}, {render::ShaderStage::Fragment, dir / "link.frag"}};
  EXPECT_EQ(error_of([&] { render::ShaderProgram program(desc); }), ErrorId::ShaderLink);
}

TEST(GLCatalogue, FramebufferOfZeroSizeIsInvalidValue) {
  context()->make_current();
  EXPECT_EQ(error_of([&] { render::Framebuffer fb({.width = 0, .height = 0}); }), ErrorId::InvalidValue);
}

TEST(GLCatalogue, SceneWithoutTrianglesIsSceneInvalid) {
  context()->make_current();
  const fs::path dir = test::scratch("gl_scene_invalid");
  // Points only: the loader skips them (a warning), so nothing is left to render.
  test::GltfMesh m{{0, 0, 0, 1, 0, 0, 0, 1, 0}, {}, {}, ""};
  std::string json = test::gltf_json(m);
  json.replace(json.find(R"("attributes":{"POSITION":0})"), std::string(R"("attributes":{"POSITION":0})").size(),
               R"("attributes":{"POSITION":0},"mode":0)");
  test::write_text(dir / "points.gltf", json);
  test::write_height_map(dir / "h.png");
  test::write_text(dir / "m.toml", "[mesostructure]\nheight_map = \"h.png\"\n[bake]\ntexels = 8\npolar_angles = 2\nazimuths = 4\ncurvatures = 1\n");
  EXPECT_EQ(error_of([&] { render::load_scene(dir / "points.gltf", dir / "m.toml", dir / "atlas"); }), ErrorId::SceneInvalid);
}
