#include <mesotile/core/error.h>
#include <mesotile/render/framebuffer.h>

#include <epoxy/gl.h>

namespace mesotile::render {
namespace {

void check_complete(GLuint fbo, const char* what) {
  const GLenum status = glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw Error(ErrorId::GLFramebuffer, "", std::string(what) + " framebuffer incomplete (status 0x" +
                                                std::to_string(status) + ")");
}

// GL's rows start at the bottom; images start at the top.
Image flip_rows(Image image) {
  const std::size_t row = std::size_t(image.width) * image.channels;
  for (int y = 0; y < image.height / 2; ++y)
    std::swap_ranges(image.pixels.begin() + y * row, image.pixels.begin() + (y + 1) * row,
                     image.pixels.begin() + (image.height - 1 - y) * row);
  return image;
}

}  // namespace

Framebuffer::Framebuffer(const FramebufferDesc& desc) : desc_(desc) {
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (desc.width <= 0 || desc.height <= 0 || desc.width > 16384 || desc.height > 16384)
    throw Error(ErrorId::InvalidValue, "", "framebuffer size " + std::to_string(desc.width) + "x" + std::to_string(desc.height),
                "width and height in [1, 16384]");
  if (desc.samples < 1 || desc.samples > max_samples)
    throw Error(ErrorId::InvalidValue, "", "MSAA sample count " + std::to_string(desc.samples),
                "1 to " + std::to_string(max_samples) + " on this GL");

  glCreateTextures(GL_TEXTURE_2D, 1, &color_texture_);
  const GLenum color_format = desc.float32 ? GL_RGBA32F : GL_RGBA16F;
  glTextureStorage2D(color_texture_, 1, color_format, desc.width, desc.height);
  glCreateTextures(GL_TEXTURE_2D, 1, &depth_texture_);
  glTextureStorage2D(depth_texture_, 1, GL_DEPTH_COMPONENT32F, desc.width, desc.height);

  glCreateFramebuffers(1, &resolve_fbo_);
  glNamedFramebufferTexture(resolve_fbo_, GL_COLOR_ATTACHMENT0, color_texture_, 0);
  glNamedFramebufferTexture(resolve_fbo_, GL_DEPTH_ATTACHMENT, depth_texture_, 0);
  check_complete(resolve_fbo_, "resolve");

  if (desc.samples > 1) {
    glCreateRenderbuffers(1, &color_msaa_);
    glNamedRenderbufferStorageMultisample(color_msaa_, desc.samples, color_format, desc.width, desc.height);
    glCreateRenderbuffers(1, &depth_msaa_);
    glNamedRenderbufferStorageMultisample(depth_msaa_, desc.samples, GL_DEPTH_COMPONENT32F, desc.width, desc.height);
    glCreateFramebuffers(1, &draw_fbo_);
    glNamedFramebufferRenderbuffer(draw_fbo_, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_msaa_);
    glNamedFramebufferRenderbuffer(draw_fbo_, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_msaa_);
    check_complete(draw_fbo_, "multisample");
  } else {
    draw_fbo_ = resolve_fbo_;
  }
}

Framebuffer::~Framebuffer() {
  if (draw_fbo_ != resolve_fbo_) glDeleteFramebuffers(1, &draw_fbo_);
  glDeleteFramebuffers(1, &resolve_fbo_);
  glDeleteTextures(1, &color_texture_);
  glDeleteTextures(1, &depth_texture_);
  if (color_msaa_) glDeleteRenderbuffers(1, &color_msaa_);
  if (depth_msaa_) glDeleteRenderbuffers(1, &depth_msaa_);
}

void Framebuffer::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
  glViewport(0, 0, desc_.width, desc_.height);
}

void Framebuffer::resolve() const {
  if (draw_fbo_ == resolve_fbo_) return;
  // Depth cannot be resolved with linear filtering; NEAREST picks one sample per pixel.
  glBlitNamedFramebuffer(draw_fbo_, resolve_fbo_, 0, 0, desc_.width, desc_.height, 0, 0, desc_.width, desc_.height,
                         GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
}

Image Framebuffer::read_color() const {
  Image image(desc_.width, desc_.height, 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTextureImage(color_texture_, 0, GL_RGBA, GL_FLOAT, GLsizei(image.pixels.size() * sizeof(float)), image.pixels.data());
  return flip_rows(std::move(image));
}

Image Framebuffer::read_depth() const {
  Image image(desc_.width, desc_.height, 1);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTextureImage(depth_texture_, 0, GL_DEPTH_COMPONENT, GL_FLOAT, GLsizei(image.pixels.size() * sizeof(float)),
                    image.pixels.data());
  return flip_rows(std::move(image));
}

}  // namespace mesotile::render
