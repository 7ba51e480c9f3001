// The GL side every mesh upload shares (internal to render/src): an immutable vertex buffer of
// interleaved float attributes, a 32-bit index buffer and the vertex array that reads them.
// GpuMesh and GpuReferenceMesh differ only in their vertex layouts.
#pragma once

#include <epoxy/gl.h>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <vector>

namespace mesotile::render {

struct FloatAttribute {
  GLuint location;     // MT_ATTRIB_* (shaders/common/bindings.h)
  GLint components;    // 1 to 4 floats
  std::size_t offset;  // offsetof(Vertex, member)
};

struct VertexArrayNames {
  GLuint vao = 0, vertex_buffer = 0, index_buffer = 0;
};

template <class Vertex>
VertexArrayNames create_vertex_array(const std::vector<Vertex>& vertices, const std::vector<std::uint32_t>& indices,
                                     std::initializer_list<FloatAttribute> attributes) {
  VertexArrayNames n;
  glCreateBuffers(1, &n.vertex_buffer);
  glNamedBufferStorage(n.vertex_buffer, GLsizeiptr(vertices.size() * sizeof(Vertex)), vertices.data(), 0);
  glCreateBuffers(1, &n.index_buffer);
  glNamedBufferStorage(n.index_buffer, GLsizeiptr(indices.size() * sizeof(std::uint32_t)), indices.data(), 0);
  glCreateVertexArrays(1, &n.vao);
  glVertexArrayVertexBuffer(n.vao, 0, n.vertex_buffer, 0, sizeof(Vertex));
  glVertexArrayElementBuffer(n.vao, n.index_buffer);
  for (const FloatAttribute& a : attributes) {
    glEnableVertexArrayAttrib(n.vao, a.location);
    glVertexArrayAttribFormat(n.vao, a.location, a.components, GL_FLOAT, GL_FALSE, GLuint(a.offset));
    glVertexArrayAttribBinding(n.vao, a.location, 0);
  }
  return n;
}

inline void delete_vertex_array(GLuint vao, GLuint vertex_buffer, GLuint index_buffer) {
  glDeleteVertexArrays(1, &vao);
  glDeleteBuffers(1, &vertex_buffer);
  glDeleteBuffers(1, &index_buffer);
}

}  // namespace mesotile::render
