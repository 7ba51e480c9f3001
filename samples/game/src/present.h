// Shows the offscreen frame in the window (sRGB-encoded, scaled to the window with bilinear
// filtering when the render scale is below 1).
//
// The one place in the game that calls OpenGL itself (engine/render has no "draw this texture to
// the default framebuffer" yet); it uses render::ShaderProgram, so the shader hot-reloads like the
// engine's.
#pragma once

#include <mesotile/render/framebuffer.h>
#include <mesotile/render/shader_program.h>

#include <memory>

namespace mesotile::game {

class Presenter {
 public:
  Presenter();  // throws Error when the shader does not build
  ~Presenter();
  // Draws `frame` over the whole window framebuffer (bound as framebuffer 0).
  void present(const render::Framebuffer& frame, int window_width, int window_height);
  render::ShaderProgram& program() { return *program_; }

 private:
  std::unique_ptr<render::ShaderProgram> program_;
  unsigned vertex_array_ = 0;
};

}  // namespace mesotile::game

namespace mesotile::game {
// Waits until GL has finished every command (honest frame times on a software rasterizer).
void finish_gl();
// The window's back buffer as it will be shown (sRGB-encoded RGB in [0, 1], top row first):
// the frame and the panel. Read it before swapping buffers.
Image read_window(int width, int height);
}  // namespace mesotile::game
