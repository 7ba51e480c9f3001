#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/geometry/subdivision.h>
#include <mesotile/geometry/tangents.h>
#include <mesotile/geometry/topology.h>
#include <mesotile/render/reference_mesh.h>
#include <mesotile/vdm/height_field.h>

#include <cmath>

namespace mesotile::render {
namespace {

double mean_edge_uv_length(const geometry::TriangleMesh& mesh) {
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
    for (int e = 0; e < 3; ++e) {
      const glm::vec2 a = mesh.uvs[mesh.indices[t + e]], b = mesh.uvs[mesh.indices[t + (e + 1) % 3]];
      sum += glm::length(b - a);
      ++count;
    }
  return count ? sum / double(count) : 0.0;
}

}  // namespace

int reference_level(const geometry::TriangleMesh& base, const vdm::HeightField& field, const ReferenceParams& params) {
  if (base.uvs.empty()) throw Error(ErrorId::MeshInvalid, base.name, "the reference needs UVs", "a mesh with TEXCOORD_0");
  // Height-map texels per UV unit along x: repeat tiles of width() texels.
  const double texels_per_uv = params.repeat * double(field.width());
  double edge_texels = mean_edge_uv_length(base) * texels_per_uv;
  std::size_t triangles = base.triangle_count();
  int level = 0;
  while (edge_texels > params.texels_per_edge && triangles * 4 <= params.max_triangles && level < 8) {
    edge_texels *= 0.5;  // Loop halves every edge
    triangles *= 4;
    ++level;
  }
  return level;
}

geometry::TriangleMesh displaced_reference(const geometry::TriangleMesh& base, const vdm::HeightField& field,
                                           const ReferenceParams& params) {
  const int level = params.level >= 0 ? params.level : reference_level(base, field, params);
  geometry::TriangleMesh mesh = level > 0 ? geometry::subdivide(base, level) : base;
  mesh.name = base.name + " (reference, level " + std::to_string(level) + ")";
  if (mesh.uvs.size() != mesh.vertex_count() || mesh.normals.size() != mesh.vertex_count())
    throw Error(ErrorId::MeshInvalid, base.name, "the refined mesh lacks UVs or normals", "a mesh with UVs and normals");
  // The tile scale comes through the refinement from the base mesh (continuous, the s the vdm
  // mode interpolates); computed afresh only for a base mesh without one.
  if (mesh.tile_scales.size() != mesh.vertex_count()) geometry::compute_tile_scales(mesh);
  const geometry::Topology topology = geometry::weld(mesh);

  // Displacement per welded vertex: the mean over its split copies of delta(uv) s along the
  // welded (mean) normal.
  const std::size_t welded = topology.welded_positions.size();
  std::vector<double> offset(welded, 0.0);
  std::vector<glm::vec3> normal(welded, glm::vec3(0.0f));
  std::vector<int> copies(welded, 0);
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    const std::uint32_t w = topology.welded_index[i];
    const glm::dvec2 tile = glm::dvec2(mesh.uvs[i]) * params.repeat;
    const double delta = params.depth * (1.0 - field.sample(tile.x, tile.y));
    const double s = double(mesh.tile_scales[i]) / params.repeat;  // metres per tile
    offset[w] += delta * s;
    normal[w] += mesh.normals[i];
    ++copies[w];
  }
  std::vector<glm::vec3> displaced(welded);
  for (std::size_t w = 0; w < welded; ++w) {
    if (!copies[w]) continue;
    const glm::vec3 n = glm::normalize(normal[w]);
    displaced[w] = topology.welded_positions[w] - n * float(offset[w] / copies[w]);
  }
  // Normals of the displaced surface, area-weighted over the welded triangles.
  std::vector<glm::vec3> displaced_normal(welded, glm::vec3(0.0f));
  for (std::size_t t = 0; t + 2 < topology.triangles.size(); t += 3) {
    const std::uint32_t a = topology.triangles[t], b = topology.triangles[t + 1], c = topology.triangles[t + 2];
    const glm::vec3 area_normal = glm::cross(displaced[b] - displaced[a], displaced[c] - displaced[a]);
    displaced_normal[a] += area_normal;
    displaced_normal[b] += area_normal;
    displaced_normal[c] += area_normal;
  }
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    const std::uint32_t w = topology.welded_index[i];
    mesh.positions[i] = displaced[w];
    const float len = glm::length(displaced_normal[w]);
    mesh.normals[i] = len > 0.0f ? displaced_normal[w] / len : mesh.normals[i];
  }
  geometry::generate_tangents(mesh);
  log::debug(mesh.name, ": ", mesh.triangle_count(), " triangles");
  return mesh;
}

}  // namespace mesotile::render
