#include <mesotile/core/error.h>
#include <mesotile/render/uniforms.h>

#include <epoxy/gl.h>

namespace mesotile::render {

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
