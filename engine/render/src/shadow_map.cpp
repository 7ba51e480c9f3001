#include <mesotile/core/error.h>
#include <mesotile/render/shadow_map.h>

#include <common/bindings.h>
#include <epoxy/gl.h>

#include <glm/gtc/matrix_transform.hpp>

namespace mesotile::render {

ShadowMap::ShadowMap(int size) : size_(size) {
  glCreateTextures(GL_TEXTURE_2D, 1, &texture_);
  glTextureStorage2D(texture_, 1, GL_DEPTH_COMPONENT32F, size, size);
  glTextureParameteri(texture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(texture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(texture_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(texture_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTextureParameteri(texture_, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTextureParameteri(texture_, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glCreateFramebuffers(1, &framebuffer_);
  glNamedFramebufferTexture(framebuffer_, GL_DEPTH_ATTACHMENT, texture_, 0);
  glNamedFramebufferDrawBuffer(framebuffer_, GL_NONE);
  glNamedFramebufferReadBuffer(framebuffer_, GL_NONE);
  if (glCheckNamedFramebufferStatus(framebuffer_, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw Error(ErrorId::GLFramebuffer, "", "shadow map framebuffer incomplete");
}

ShadowMap::~ShadowMap() {
  glDeleteFramebuffers(1, &framebuffer_);
  glDeleteTextures(1, &texture_);
}

FrameUniforms ShadowMap::begin(const geometry::Bounds& bounds, const scene::DirectionalLight& light) {
  MESOTILE_ASSERT(!bounds.empty(), "shadow map of an empty scene");
  const glm::vec3 to_light = glm::normalize(light.direction);
  const float radius = std::max(bounds.radius(), 1e-3f);
  const glm::vec3 centre = bounds.center();
  const glm::vec3 up = std::abs(to_light.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
  const glm::mat4 view = glm::lookAt(centre + to_light * (2.0f * radius), centre, up);
  const glm::mat4 projection = glm::ortho(-radius, radius, -radius, radius, radius * 0.5f, radius * 3.5f);
  light_view_projection_ = projection * view;
  // About two texels of depth slope, in window depth units: the depth range is 3 radius deep and
  // one texel is 2 radius / size wide.
  bias_ = 2.0f * (2.0f * radius / float(size_)) / (3.0f * radius);

  FrameUniforms frame{};
  frame.view = view;
  frame.projection = projection;
  frame.view_projection = light_view_projection_;
  frame.camera_position = glm::vec4(centre + to_light * (2.0f * radius), 1.0f);
  frame.light_direction = glm::vec4(to_light, 0.0f);
  frame.light_color = glm::vec4(light.color * light.intensity, 1.0f);
  frame.viewport = {float(size_), float(size_), 1.0f / float(size_), 1.0f / float(size_)};
  frame.view_direction = glm::vec4(-to_light, 1.0f);

  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &saved_framebuffer_);
  glGetIntegerv(GL_VIEWPORT, saved_viewport_);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, size_, size_);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  return frame;
}

void ShadowMap::end() {
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(saved_framebuffer_));
  glViewport(saved_viewport_[0], saved_viewport_[1], saved_viewport_[2], saved_viewport_[3]);
}

void ShadowMap::apply(FrameUniforms& frame) const {
  frame.light_view_projection = light_view_projection_;
  frame.shadow = {1.0f, bias_, 1.0f / float(size_), 0.0f};
  glBindTextureUnit(MT_TEX_SHADOW, texture_);
}

}  // namespace mesotile::render
