#include <mesotile/core/error.h>
#include <mesotile/render/uniforms.h>
#include <mesotile/scene/camera.h>

#include <epoxy/gl.h>

namespace mesotile::render {

FrameUniforms make_frame_uniforms(const scene::Camera& camera, const scene::DirectionalLight& light, int width, int height) {
  FrameUniforms frame{};
  frame.view = camera.view();
  frame.projection = camera.projection(float(width) / float(height));
  frame.view_projection = frame.projection * frame.view;
  frame.camera_position = glm::vec4(camera.eye, 1.0f);
  frame.light_direction = glm::vec4(glm::normalize(light.direction), 0.0f);
  frame.light_color = glm::vec4(light.color * light.intensity, 1.0f);
  frame.viewport = {float(width), float(height), 1.0f / float(width), 1.0f / float(height)};
  return frame;
}

UniformBuffer::UniformBuffer(std::size_t size, unsigned binding) : binding_(binding), size_(size) {
  glCreateBuffers(1, &buffer_);
  glNamedBufferStorage(buffer_, GLsizeiptr(size), nullptr, GL_DYNAMIC_STORAGE_BIT);
}

UniformBuffer::~UniformBuffer() { glDeleteBuffers(1, &buffer_); }

void UniformBuffer::update(const void* data, std::size_t size) const {
  MESOTILE_ASSERT(size == size_, "uniform buffer size mismatch");
  glNamedBufferSubData(buffer_, 0, GLsizeiptr(size), data);
  glBindBufferBase(GL_UNIFORM_BUFFER, binding_, buffer_);
}

}  // namespace mesotile::render
