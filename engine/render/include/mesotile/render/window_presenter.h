// Shows an offscreen frame in a window: the linear RGBA16F colour of a Framebuffer drawn over the
// window's framebuffer (sRGB-encoded, bilinear when scaled), so the window shows exactly what
// mesotile-capture writes for the same view. Also the window-side readback and a GL fence for
// honest frame times on a software rasterizer.
#pragma once

#include <mesotile/image/image.h>
#include <mesotile/render/framebuffer.h>
#include <mesotile/render/shader_program.h>

#include <memory>

namespace mesotile::render {

class WindowPresenter {
 public:
  WindowPresenter();  // throws Error when the shader does not build
  ~WindowPresenter();
  WindowPresenter(const WindowPresenter&) = delete;
  WindowPresenter& operator=(const WindowPresenter&) = delete;
  // Draws `frame` over the whole window framebuffer (framebuffer 0).
  void present(const Framebuffer& frame, int window_width, int window_height);
  ShaderProgram& program() { return *program_; }

 private:
  std::unique_ptr<ShaderProgram> program_;
  unsigned vertex_array_ = 0;
};

// Waits until GL has finished every command.
void finish_gl();
// The window's back buffer as it will be shown (sRGB-encoded RGB in [0, 1], top row first).
// Read it before swapping buffers.
Image read_window(int width, int height);

}  // namespace mesotile::render
