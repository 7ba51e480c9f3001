#include <mesotile/render/window_presenter.h>

#include <epoxy/gl.h>

#include <vector>

namespace mesotile::render {

WindowPresenter::WindowPresenter() {
  program_ = std::make_unique<ShaderProgram>(
      ShaderProgramDesc{"present", {{ShaderStage::Vertex, "present/present.vert"}, {ShaderStage::Fragment, "present/present.frag"}}, {}});
  glCreateVertexArrays(1, &vertex_array_);
}

WindowPresenter::~WindowPresenter() { glDeleteVertexArrays(1, &vertex_array_); }

void WindowPresenter::present(const Framebuffer& frame, int window_width, int window_height) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, window_width, window_height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDisable(GL_FRAMEBUFFER_SRGB);  // the shader encodes sRGB itself, as the capture does
  program_->use();
  glBindTextureUnit(0, frame.color_texture());
  glBindVertexArray(vertex_array_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
}

void finish_gl() { glFinish(); }

Image read_window(int width, int height) {
  std::vector<unsigned char> bytes(std::size_t(width) * std::size_t(height) * 3);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, bytes.data());
  Image image(width, height, 3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c)
        image.at(x, height - 1 - y, c) = float(bytes[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3 + std::size_t(c)]) / 255.0f;
  return image;
}

}  // namespace mesotile::render
