// Offscreen render targets and their readback. Colour is RGBA16F (linear; the capture encodes
// sRGB so that PNGs are deterministic and EXRs keep the full range), depth is 32-bit float.
// With samples > 1 rendering goes to multisample renderbuffers, resolved before readback.
#pragma once

#include <mesotile/image/image.h>

namespace mesotile::render {

struct FramebufferDesc {
  int width = 0;
  int height = 0;
  int samples = 1;         // 1: no MSAA
  bool float32 = false;    // RGBA32F colour instead of RGBA16F (exact debug outputs)
};

class Framebuffer {
 public:
  explicit Framebuffer(const FramebufferDesc& desc);  // throws Error(GLFramebuffer)
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  // Binds for drawing and sets the viewport.
  void bind() const;
  // Multisample resolve (no-op without MSAA).
  void resolve() const;
  // RGBA linear colour, top row first.
  Image read_color() const;
  // The depth buffer's window-space values in [0, 1], one channel, top row first.
  Image read_depth() const;

  int width() const { return desc_.width; }
  int height() const { return desc_.height; }
  unsigned draw_framebuffer() const { return draw_fbo_; }
  unsigned color_texture() const { return color_texture_; }

 private:
  FramebufferDesc desc_;
  unsigned draw_fbo_ = 0, resolve_fbo_ = 0;
  unsigned color_texture_ = 0, depth_texture_ = 0;      // single-sample, read back
  unsigned color_msaa_ = 0, depth_msaa_ = 0;            // renderbuffers when samples > 1
};

}  // namespace mesotile::render
