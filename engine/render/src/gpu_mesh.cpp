#include <mesotile/core/error.h>
#include <mesotile/geometry/subdivision.h>
#include <mesotile/render/gpu_mesh.h>

#include "vertex_array.h"

#include <common/bindings.h>
#include <epoxy/gl.h>

#include <cstddef>

namespace mesotile::render {
namespace {
struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec4 tangent;
  glm::vec2 uv;
  glm::vec3 curvature;  // (k11, k12, k22); zero when the mesh has none (flat)
  float tile_scale;     // metres per UV unit; 1 when the mesh has none (geometry::prepare_surface fills both)
  glm::vec2 model_uv;   // the model's own UV
  glm::vec4 curvature_rate;  // (c111, c112, c122, c222); zero when the mesh has none
};
}  // namespace

std::vector<glm::vec2> carried_uvs(const geometry::TriangleMesh& source, const geometry::TriangleMesh& tiled) {
  if (source.uvs.size() != source.vertex_count() || source.indices.empty()) return {};
  int levels = 0;
  while (levels <= 3 && (source.indices.size() << (2 * levels)) < tiled.indices.size()) ++levels;
  if ((source.indices.size() << (2 * levels)) != tiled.indices.size()) return {};
  // subdivide_linear orders the children's corners by their parent's, so corner c of the refined
  // source is corner c of the mesh the tiling refined and applied.
  const geometry::TriangleMesh refined = levels > 0 ? geometry::subdivide_linear(source, levels) : geometry::TriangleMesh{};
  const geometry::TriangleMesh& from = levels > 0 ? refined : source;
  std::vector<glm::vec2> out(tiled.vertex_count(), glm::vec2(0.0f));
  for (std::size_t c = 0; c < tiled.indices.size(); ++c) out[tiled.indices[c]] = from.uvs[from.indices[c]];
  return out;
}

GpuMesh::GpuMesh(const geometry::TriangleMesh& mesh, std::span<const glm::vec2> model_uvs) : bounds_(mesh.bounds()) {
  MESOTILE_ASSERT(mesh.normals.size() == mesh.positions.size(), "mesh without per-vertex normals");
  std::vector<Vertex> vertices(mesh.vertex_count());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    vertices[i].position = mesh.positions[i];
    vertices[i].normal = mesh.normals[i];
    vertices[i].tangent = i < mesh.tangents.size() ? mesh.tangents[i] : glm::vec4(1, 0, 0, 1);
    vertices[i].uv = i < mesh.uvs.size() ? mesh.uvs[i] : glm::vec2(0);
    vertices[i].curvature = i < mesh.curvatures.size() ? mesh.curvatures[i] : glm::vec3(0.0f);
    vertices[i].tile_scale = i < mesh.tile_scales.size() && mesh.tile_scales[i] > 0.0f ? mesh.tile_scales[i] : 1.0f;
    vertices[i].model_uv = i < model_uvs.size() ? model_uvs[i] : vertices[i].uv;
    vertices[i].curvature_rate = i < mesh.curvature_rates.size() ? mesh.curvature_rates[i] : glm::vec4(0.0f);
  }
  index_count_ = int(mesh.indices.size());
  const VertexArrayNames names = create_vertex_array(vertices, mesh.indices,
                                                     {{MT_ATTRIB_POSITION, 3, offsetof(Vertex, position)},
                                                      {MT_ATTRIB_NORMAL, 3, offsetof(Vertex, normal)},
                                                      {MT_ATTRIB_TANGENT, 4, offsetof(Vertex, tangent)},
                                                      {MT_ATTRIB_UV, 2, offsetof(Vertex, uv)},
                                                      {MT_ATTRIB_CURVATURE, 3, offsetof(Vertex, curvature)},
                                                      {MT_ATTRIB_TILE_SCALE, 1, offsetof(Vertex, tile_scale)},
                                                      {MT_ATTRIB_MODEL_UV, 2, offsetof(Vertex, model_uv)},
                                                      {MT_ATTRIB_CURVATURE_RATE, 4, offsetof(Vertex, curvature_rate)}});
  vao_ = names.vao;
  vertex_buffer_ = names.vertex_buffer;
  index_buffer_ = names.index_buffer;
}

GpuMesh::~GpuMesh() { delete_vertex_array(vao_, vertex_buffer_, index_buffer_); }

void GpuMesh::draw() const {
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
}

}  // namespace mesotile::render
