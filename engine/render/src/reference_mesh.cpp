#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/geometry/subdivision.h>
#include <mesotile/geometry/tangents.h>
#include <mesotile/geometry/topology.h>
#include <mesotile/render/reference_mesh.h>
#include <mesotile/vdm/height_field.h>

#include <cmath>
#include <string>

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

// True when tile positions a and b differ by whole tiles (x by an integer, y by a multiple of the
// tile's aspect): the periodic height map has the same value at both.
bool congruent(glm::dvec2 a, glm::dvec2 b, double aspect) {
  const glm::dvec2 d = (a - b) / glm::dvec2(1.0, aspect);
  constexpr double kTolerance = 1e-5;  // tiles; UVs are floats
  return std::abs(d.x - std::round(d.x)) < kTolerance && std::abs(d.y - std::round(d.y)) < kTolerance;
}

}  // namespace

ReferenceParams ReferenceParams::finer() const {
  ReferenceParams p = *this;
  p.edge_pixels *= 0.5f;
  p.edge_texels *= 0.5f;
  p.texels_per_edge *= 0.5;  // one more base level, also where the cap stopped it
  p.max_triangles *= 4;
  if (p.level >= 0) ++p.level;
  return p;
}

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

ReferenceMesh build_reference(const geometry::TriangleMesh& base, const vdm::HeightField& field, const ReferenceParams& params) {
  ReferenceMesh out;
  out.level = params.level >= 0 ? params.level : reference_level(base, field, params);
  geometry::TriangleMesh& mesh = out.mesh;
  if (out.level == 0)
    mesh = base;
  else if (params.base == ReferenceParams::Base::Drawn)
    mesh = geometry::subdivide_linear(base, out.level);
  else
    mesh = geometry::subdivide(base, out.level);
  mesh.name = base.name + " (reference, " + (params.base == ReferenceParams::Base::Drawn ? "drawn" : "limit") + " base, level " +
              std::to_string(out.level) + ")";
  if (mesh.uvs.size() != mesh.vertex_count() || mesh.normals.size() != mesh.vertex_count())
    throw Error(ErrorId::MeshInvalid, base.name, "the refined mesh lacks UVs or normals", "a mesh with UVs and normals");
  // The tile scale comes through the refinement from the base mesh (continuous, the s the vdm
  // mode interpolates); computed afresh only for a base mesh without one.
  if (mesh.tile_scales.size() != mesh.vertex_count()) geometry::compute_tile_scales(mesh);
  if (mesh.tangents.size() != mesh.vertex_count()) geometry::generate_tangents(mesh);
  mesh.curvatures.clear();  // the reference has no use for them (the GPU vertex holds directions there)
  mesh.curvature_rates.clear();
  const geometry::Topology topology = geometry::weld(mesh);

  // Per welded vertex: mean normal, mean s, mean displacement, and whether the copies' tile
  // coordinates disagree (a chart seam).
  const std::size_t welded = topology.welded_positions.size();
  const double aspect = field.aspect();
  std::vector<glm::dvec3> normal(welded, glm::dvec3(0.0));
  std::vector<double> scale(welded, 0.0), offset(welded, 0.0);
  std::vector<int> copies(welded, 0);
  std::vector<std::uint8_t> seam(welded, 0);
  std::vector<glm::dvec2> first_tile(welded);
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    const std::uint32_t w = topology.welded_index[i];
    const glm::dvec2 tile = glm::dvec2(mesh.uvs[i]) * params.repeat;
    const double s = double(mesh.tile_scales[i]) / params.repeat;  // metres per tile
    if (copies[w] == 0)
      first_tile[w] = tile;
    else if (!congruent(tile, first_tile[w], aspect))
      seam[w] = 1;
    offset[w] += params.depth * (1.0 - field.sample(tile.x, tile.y)) * s;
    scale[w] += s;
    normal[w] += glm::dvec3(mesh.normals[i]);
    ++copies[w];
  }
  const std::size_t n = mesh.vertex_count();
  out.directions.resize(n);
  out.scales.resize(n);
  out.offsets.resize(n);
  out.seam.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t w = topology.welded_index[i];
    const double len = glm::length(normal[w]);
    out.directions[i] = len > 0.0 ? glm::vec3(normal[w] / len) : mesh.normals[i];
    out.scales[i] = float(scale[w] / copies[w]);
    out.offsets[i] = float(offset[w] / copies[w]);
    out.seam[i] = float(seam[w]);
    // Split copies of one point must be bit-identical, as the GPU interpolates them on both sides.
    mesh.positions[i] = topology.welded_positions[w];
  }
  for (std::size_t w = 0; w < welded; ++w) out.seam_vertices += seam[w];
  log::debug(mesh.name, ": ", mesh.triangle_count(), " triangles, ", out.seam_vertices, " seam vertices");
  return out;
}

}  // namespace mesotile::render
