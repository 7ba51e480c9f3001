#include <mesotile/core/error.h>
#include <mesotile/render/capture.h>

#include <epoxy/gl.h>

namespace mesotile::render {

CapturedFrame capture_offscreen(const FramebufferDesc& desc, const std::function<void()>& draw) {
  Framebuffer framebuffer(desc);
  framebuffer.bind();
  if (desc.samples > 1) glEnable(GL_MULTISAMPLE);
  draw();
  framebuffer.resolve();
  glFinish();
  CapturedFrame frame{framebuffer.read_color(), framebuffer.read_depth()};
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return frame;
}

Image linear_view_depth(const Image& window_depth, const scene::Camera& camera) {
  const double n = camera.near_plane, f = camera.far_plane;
  Image out(window_depth.width, window_depth.height, 1);
  for (std::size_t i = 0; i < out.pixels.size(); ++i) {
    const double d = window_depth.pixels[i];
    if (d >= 1.0) continue;  // background
    const double ndc = 2.0 * d - 1.0;
    out.pixels[i] = float(2.0 * n * f / ((f + n) - ndc * (f - n)));
  }
  return out;
}

Image png_values(const Image& linear) {
  MESOTILE_ASSERT(linear.channels >= 3, "colour image needs RGB");
  Image rgb(linear.width, linear.height, 3);
  for (int y = 0; y < linear.height; ++y)
    for (int x = 0; x < linear.width; ++x)
      for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = linear_to_srgb(linear.at(x, y, c));
  return rgb;
}

void write_color(const fs::path& path, const Image& linear) {
  const std::string ext = path.extension().string();
  if (ext == ".png") return write_png8(path, png_values(linear));
  if (ext == ".exr") return write_exr(path, linear);
  throw Error(ErrorId::UnsupportedFormat, path.string(), "unsupported colour capture extension '" + ext + "'", ".png or .exr");
}

}  // namespace mesotile::render
