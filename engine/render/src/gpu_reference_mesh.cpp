#include <mesotile/core/error.h>
#include <mesotile/render/gpu_reference_mesh.h>

#include "vertex_array.h"

#include <common/bindings.h>
#include <epoxy/gl.h>

#include <algorithm>
#include <cstddef>
#include <string>

namespace mesotile::render {
namespace {
struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;     // shading frame (per corner)
  glm::vec4 tangent;
  glm::vec2 uv;
  glm::vec3 direction;  // displacement direction (welded)
  float tile_scale;     // metres per UV unit (per corner, for the tile view)
  glm::vec3 reference;  // welded s (metres per tile), welded offset (metres), seam flag
};
}  // namespace

ReferenceUniforms make_reference_uniforms(const glm::mat4& view_projection, const glm::mat4& projection, const glm::vec3& eye,
                                          const glm::vec4& view_direction, float viewport_height,
                                          const ReferenceParams& params, int height_map_width) {
  ReferenceUniforms u{};
  u.camera_view_projection = view_projection;
  const bool orthographic = view_direction.w > 0.5f;
  u.camera_eye = glm::vec4(eye, orthographic ? 1.0f : 0.0f);
  // projection[1][1] = cot(fov / 2) (perspective) or 2 / height in metres (orthographic): either
  // way pixels per metre is that times half the viewport (at unit distance for a perspective).
  u.camera_view = glm::vec4(glm::vec3(view_direction), projection[1][1] * viewport_height * 0.5f);
  u.tessellation = {params.edge_pixels, params.edge_texels, float(params.max_tessellation), float(height_map_width)};
  u.flags = {params.cull ? 1.0f : 0.0f, params.filter_pixels, 0.0f, 0.0f};
  return u;
}

int tessellated_vertex_bound(int n) {
  MESOTILE_ASSERT(n >= 1 && n <= 64, "a tessellation level GL allows");
  int points = 3 * n + (n % 2 == 0 ? 1 : 0);
  for (int k = 1; n - 2 * k >= 1; ++k) points += 3 * (n - 2 * k);
  return points;
}

int patches_per_draw(int most_pieces) {
  constexpr int kMostTessellatedVertices = 65535;
  return std::max(1, kMostTessellatedVertices / tessellated_vertex_bound(std::clamp(most_pieces, 1, 64)));
}

bool uses_mesa_draw_module(const char* gl_renderer) {
  const std::string renderer = gl_renderer ? gl_renderer : "";
  return renderer.find("llvmpipe") != std::string::npos || renderer.find("softpipe") != std::string::npos;
}

GpuReferenceMesh::GpuReferenceMesh(const ReferenceMesh& reference) : level_(reference.level) {
  draw_module_ = uses_mesa_draw_module(reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
  const geometry::TriangleMesh& mesh = reference.mesh;
  bounds_ = mesh.bounds();
  const std::size_t n = mesh.vertex_count();
  MESOTILE_ASSERT(mesh.normals.size() == n && mesh.uvs.size() == n && mesh.tangents.size() == n &&
                      mesh.tile_scales.size() == n && reference.directions.size() == n,
                  "reference mesh without its per-vertex data");
  std::vector<Vertex> vertices(n);
  for (std::size_t i = 0; i < n; ++i)
    vertices[i] = {mesh.positions[i], mesh.normals[i], mesh.tangents[i], mesh.uvs[i], reference.directions[i],
                   mesh.tile_scales[i], {reference.scales[i], reference.offsets[i], reference.seam[i]}};
  index_count_ = int(mesh.indices.size());
  const VertexArrayNames names = create_vertex_array(vertices, mesh.indices,
                                                     {{MT_ATTRIB_POSITION, 3, offsetof(Vertex, position)},
                                                      {MT_ATTRIB_NORMAL, 3, offsetof(Vertex, normal)},
                                                      {MT_ATTRIB_TANGENT, 4, offsetof(Vertex, tangent)},
                                                      {MT_ATTRIB_UV, 2, offsetof(Vertex, uv)},
                                                      {MT_ATTRIB_CURVATURE, 3, offsetof(Vertex, direction)},
                                                      {MT_ATTRIB_TILE_SCALE, 1, offsetof(Vertex, tile_scale)},
                                                      {MT_ATTRIB_REFERENCE, 3, offsetof(Vertex, reference)}});
  vao_ = names.vao;
  vertex_buffer_ = names.vertex_buffer;
  index_buffer_ = names.index_buffer;
}

GpuReferenceMesh::~GpuReferenceMesh() { delete_vertex_array(vao_, vertex_buffer_, index_buffer_); }

void GpuReferenceMesh::draw(int most_pieces) const {
  glBindVertexArray(vao_);
  glPatchParameteri(GL_PATCH_VERTICES, 3);
  const int batch = draw_module_ ? 3 * patches_per_draw(most_pieces) : index_count_;
  if (batch <= 0) return;
  for (int first = 0; first < index_count_; first += batch)
    glDrawElements(GL_PATCHES, std::min(batch, index_count_ - first), GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(std::size_t(first) * sizeof(GLuint)));
}

}  // namespace mesotile::render
