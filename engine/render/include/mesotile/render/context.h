// An OpenGL 4.5 core context: headless (EGL on Mesa's surfaceless platform, no X server) or a
// GLFW window. Automatic picks headless when DISPLAY is unset. GL functions are loaded by
// libepoxy; KHR_debug messages are routed to the log.
#pragma once

#include <memory>
#include <string>

namespace mesotile::render {

enum class ContextKind { Automatic, Headless, Window };

struct ContextOptions {
  ContextKind kind = ContextKind::Automatic;
  int width = 1280;   // window size (headless contexts have no default framebuffer)
  int height = 720;
  std::string title = "mesotile";
  bool debug = true;  // KHR_debug output, synchronous, to the log
  bool vsync = true;
};

class GLContext {
 public:
  // Throws Error(GLContext) saying what failed and what to install or set.
  static std::unique_ptr<GLContext> create(const ContextOptions& options = {});
  virtual ~GLContext() = default;

  virtual bool headless() const = 0;
  virtual void make_current() = 0;
  // Window only; no-ops when headless.
  virtual void swap_buffers() {}
  virtual void poll_events() {}
  virtual bool should_close() const { return false; }
  virtual void framebuffer_size(int& width, int& height) const = 0;
  virtual void* native_window() const { return nullptr; }  // GLFWwindow* for a window

  std::string renderer() const;  // GL_RENDERER
  std::string version() const;   // GL_VERSION

 protected:
  void after_make_current(bool debug);
};

// True when a headless context will be chosen automatically (no DISPLAY).
bool headless_by_default();

}  // namespace mesotile::render
