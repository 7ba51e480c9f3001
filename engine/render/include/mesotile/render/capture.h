// Frame capture: render offscreen, read back, and write colour (8-bit sRGB PNG or float EXR) and
// depth (float EXR, distance along the view axis in scene units, 0 where nothing was drawn).
#pragma once

#include <mesotile/image/image.h>
#include <mesotile/render/framebuffer.h>
#include <mesotile/scene/camera.h>

#include <functional>

namespace mesotile::render {

struct CapturedFrame {
  Image color;  // RGBA, linear
  Image depth;  // window-space depth in [0, 1]
};

// Binds an offscreen framebuffer of the given size, calls draw(), resolves and reads back.
CapturedFrame capture_offscreen(const FramebufferDesc& desc, const std::function<void()>& draw);

// Window depth -> distance along the view axis for the camera's perspective projection
// (background, depth 1, becomes 0).
Image linear_view_depth(const Image& window_depth, const scene::Camera& camera);

// What an 8-bit sRGB PNG of `linear` stores (RGB, values in [0, 1] before quantisation).
Image png_values(const Image& linear);

// Writes colour by extension: .png as 8-bit sRGB RGB, .exr as linear float RGBA. Atomic.
void write_color(const fs::path& path, const Image& linear);

}  // namespace mesotile::render
