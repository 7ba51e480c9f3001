#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/render/context.h>

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <GLFW/glfw3.h>

#include <cstdlib>

namespace mesotile::render {
namespace {

void APIENTRY debug_message(GLenum source, GLenum type, GLuint id, GLenum severity, GLsizei length,
                            const GLchar* message, const void*) {
  (void)length;
  // Compiler messages arrive again, mapped to file and line, in the ShaderCompile error.
  if (source == GL_DEBUG_SOURCE_SHADER_COMPILER) return;
  const char* kind = type == GL_DEBUG_TYPE_ERROR ? "error" : type == GL_DEBUG_TYPE_PERFORMANCE ? "performance" : "message";
  switch (severity) {
    case GL_DEBUG_SEVERITY_HIGH: log::error("GL ", kind, " ", id, ": ", message); break;
    case GL_DEBUG_SEVERITY_MEDIUM: log::warn("GL ", kind, " ", id, ": ", message); break;
    case GL_DEBUG_SEVERITY_LOW: log::info("GL ", kind, " ", id, ": ", message); break;
    default: log::debug("GL ", kind, " ", id, ": ", message); break;
  }
}

// Headless: EGL on Mesa's surfaceless platform (no X server, no GPU needed; llvmpipe renders).
class EglContext final : public GLContext {
 public:
  explicit EglContext(const ContextOptions& options) {
    if (!epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless"))
      throw Error(ErrorId::GLContext, "", "EGL has no surfaceless platform (EGL_MESA_platform_surfaceless)",
                  "Mesa's EGL (apt-get install libegl-mesa0 libgl1-mesa-dri)");
    display_ = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor))
      throw Error(ErrorId::GLContext, "", "eglInitialize failed on the surfaceless platform");
    if (!eglBindAPI(EGL_OPENGL_API)) throw Error(ErrorId::GLContext, "", "eglBindAPI(EGL_OPENGL_API) failed");
    const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                        EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
                                        EGL_DEPTH_SIZE, 24, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(display_, config_attributes, &config, 1, &count) || count == 0)
      throw Error(ErrorId::GLContext, "", "no EGL config with RGBA8 and depth 24 for OpenGL");
    // 4.5 core: llvmpipe refuses 4.6 with EGL_BAD_MATCH (../shared/docs/PLATFORM.md).
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_CONTEXT_OPENGL_DEBUG, options.debug ? EGL_TRUE : EGL_FALSE, EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attributes);
    if (context_ == EGL_NO_CONTEXT)
      throw Error(ErrorId::GLContext, "", "eglCreateContext failed (error 0x" + hex(eglGetError()) + ")",
                  "an OpenGL 4.5 core context");
    make_current();
    after_make_current(options.debug);
  }
  ~EglContext() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }
  bool headless() const override { return true; }
  void make_current() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw Error(ErrorId::GLContext, "", "eglMakeCurrent failed");
  }
  void framebuffer_size(int& width, int& height) const override { width = height = 0; }

 private:
  static std::string hex(EGLint value) {
    char text[16];
    std::snprintf(text, sizeof text, "%04x", unsigned(value));
    return text;
  }
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

class GlfwContext final : public GLContext {
 public:
  explicit GlfwContext(const ContextOptions& options) {
    glfwSetErrorCallback([](int code, const char* text) { log::warn("GLFW error ", code, ": ", text); });
    if (!glfwInit())
      throw Error(ErrorId::GLContext, "", "glfwInit failed (DISPLAY='" + std::string(std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "") + "')",
                  "an X display (run under xvfb-run), or unset DISPLAY for headless rendering");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, options.debug ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
    window_ = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
    if (!window_) {
      glfwTerminate();
      throw Error(ErrorId::GLContext, "", "glfwCreateWindow failed", "an OpenGL 4.5 core capable display");
    }
    make_current();
    glfwSwapInterval(options.vsync ? 1 : 0);
    after_make_current(options.debug);
  }
  ~GlfwContext() override {
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  bool headless() const override { return false; }
  void make_current() override { glfwMakeContextCurrent(window_); }
  void swap_buffers() override { glfwSwapBuffers(window_); }
  void poll_events() override { glfwPollEvents(); }
  bool should_close() const override { return glfwWindowShouldClose(window_); }
  void framebuffer_size(int& width, int& height) const override { glfwGetFramebufferSize(window_, &width, &height); }
  void* native_window() const override { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace

bool headless_by_default() {
  const char* display = std::getenv("DISPLAY");
  return !display || !*display;
}

std::unique_ptr<GLContext> GLContext::create(const ContextOptions& options) {
  ContextKind kind = options.kind;
  if (kind == ContextKind::Automatic) kind = headless_by_default() ? ContextKind::Headless : ContextKind::Window;
  std::unique_ptr<GLContext> context;
  if (kind == ContextKind::Headless)
    context = std::make_unique<EglContext>(options);
  else
    context = std::make_unique<GlfwContext>(options);
  log::debug("GL context: ", context->renderer(), ", ", context->version(), context->headless() ? " (headless EGL)" : " (GLFW window)");
  return context;
}

void GLContext::after_make_current(bool debug) {
  if (epoxy_gl_version() < 45)
    throw Error(ErrorId::GLContext, "", "got OpenGL " + version(), "OpenGL 4.5 core");
  if (debug && epoxy_has_gl_extension("GL_KHR_debug")) {
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(debug_message, nullptr);
    glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, nullptr, GL_TRUE);
  }
}

std::string GLContext::renderer() const { return reinterpret_cast<const char*>(glGetString(GL_RENDERER)); }
std::string GLContext::version() const { return reinterpret_cast<const char*>(glGetString(GL_VERSION)); }

}  // namespace mesotile::render
