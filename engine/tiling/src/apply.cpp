#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/geometry/subdivision.h>
#include <mesotile/geometry/surface.h>
#include <mesotile/geometry/tangents.h>
#include <mesotile/tiling/tiling.h>

#include <algorithm>
#include <cstring>
#include <sstream>
#include <unordered_map>
#include <vector>

namespace mesotile::tiling {

geometry::TriangleMesh tiling_mesh(const geometry::TriangleMesh& mesh, const TilingOptions& options) {
  MESOTILE_ASSERT(options.refine >= 0 && options.refine <= kRefineMax, "tiling.refine is 0 to 3 here (auto: parametrize_refined)");
  return options.refine > 0 ? geometry::subdivide_linear(mesh, options.refine) : mesh;
}

bool meets_tiling_bounds(const TilingStats& s) {
  return s.scale_within_20 >= 0.95 && s.anisotropy_95 <= 1.3 && s.flipped_faces == 0 && s.degenerate_faces == 0;
}

bool refinement_helps(const TilingStats& coarser, const TilingStats& finer) {
  const std::size_t folds_c = coarser.flipped_faces + coarser.degenerate_faces;
  const std::size_t folds_f = finer.flipped_faces + finer.degenerate_faces;
  if (folds_f > folds_c || finer.scale_within_20 < coarser.scale_within_20 - 0.005) return false;
  return folds_f < folds_c || finer.anisotropy_95 <= 0.97 * coarser.anisotropy_95 ||
         (finer.scale_within_20 >= coarser.scale_within_20 + 0.01 && finer.anisotropy_95 <= 1.01 * coarser.anisotropy_95);
}

RefinedTiling parametrize_refined(const geometry::TriangleMesh& mesh, const TilingOptions& options, const std::string& what,
                                  const fs::path* cache_dir) {
  const auto make = [&](const geometry::TriangleMesh& m, const TilingOptions& o) {
    return cache_dir ? parametrize_cached(m, o, what, *cache_dir) : parametrize(m, o, what);
  };
  RefinedTiling out;
  if (options.refine != kRefineAuto) {
    out.mesh = tiling_mesh(mesh, options);
    out.tiling = make(out.mesh, options);
    return out;
  }
  // The measured choice (docs/TILING.md, "Coarse models: the level by measurement").
  TilingOptions level = options;
  level.refine = 0;
  out.mesh = mesh;
  out.tiling = make(out.mesh, level);
  std::vector<TilingStats> measured{out.tiling.stats};
  const bool coarse = median_edge_tiles(mesh, options) >= kRefineAutoMinEdgeTiles;
  while (coarse && level.refine < kRefineAutoMax && !meets_tiling_bounds(out.tiling.stats) &&
         out.mesh.triangle_count() * 4 <= kRefineAutoTriangles) {
    TilingOptions next = level;
    next.refine = level.refine + 1;
    geometry::TriangleMesh finer = geometry::subdivide_linear(out.mesh, 1);
    TileParametrization t;
    try {
      t = make(finer, next);
    } catch (const Error& e) {
      // A level the tiling refuses (its system did not factor) leaves the one before, which worked.
      std::ostringstream w;
      w << "tiling.refine = \"auto\": level " << next.refine << " refused (" << e.what() << "); kept level " << level.refine;
      log::warn(what, ": ", w.str());
      out.tiling.warnings.push_back(w.str());
      break;
    }
    measured.push_back(t.stats);
    if (!refinement_helps(out.tiling.stats, t.stats)) break;
    level = next;
    out.mesh = std::move(finer);
    out.tiling = std::move(t);
  }
  out.tiling.refine_measured = std::move(measured);
  return out;
}

double median_edge_tiles(const geometry::TriangleMesh& mesh, const TilingOptions& options) {
  std::vector<float> lengths;
  lengths.reserve(mesh.indices.size());
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
    for (std::size_t k = 0; k < 3; ++k)
      lengths.push_back(glm::length(mesh.positions[mesh.indices[t + k]] - mesh.positions[mesh.indices[t + (k + 1) % 3]]));
  if (lengths.empty()) return 0.0;
  std::nth_element(lengths.begin(), lengths.begin() + std::ptrdiff_t(lengths.size() / 2), lengths.end());
  return double(lengths[lengths.size() / 2]) / options.tile_size;
}

geometry::TriangleMesh apply(const geometry::TriangleMesh& mesh, const TileParametrization& tiling, double repeat) {
  MESOTILE_ASSERT(tiling.corner_tiles.size() == mesh.indices.size(), "tile coordinates of another mesh");
  MESOTILE_ASSERT(repeat > 0, "repeat must be positive");
  geometry::TriangleMesh out;
  out.name = mesh.name;
  const bool normals = mesh.normals.size() == mesh.vertex_count();
  // A vertex per (mesh vertex, tile coordinates): corners on either side of a cut get their own,
  // corners of one wedge share one, and the mesh's own splits (hard edges) are kept.
  struct Key {
    std::uint32_t vertex;
    float x, y;
    bool operator==(const Key& o) const {
      return vertex == o.vertex && std::memcmp(&x, &o.x, sizeof x) == 0 && std::memcmp(&y, &o.y, sizeof y) == 0;
    }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::uint32_t bx, by;
      std::memcpy(&bx, &k.x, 4);
      std::memcpy(&by, &k.y, 4);
      return std::size_t((std::uint64_t(k.vertex) * 0x9e3779b97f4a7c15ull) ^ (std::uint64_t(bx) << 32 | by));
    }
  };
  std::unordered_map<Key, std::uint32_t, KeyHash> index;
  index.reserve(mesh.indices.size());
  out.indices.reserve(mesh.indices.size());
  for (std::size_t c = 0; c < mesh.indices.size(); ++c) {
    const std::uint32_t v = mesh.indices[c];
    const glm::vec2 t = tiling.corner_tiles[c];
    const auto [it, inserted] = index.emplace(Key{v, t.x, t.y}, std::uint32_t(out.positions.size()));
    if (inserted) {
      out.positions.push_back(mesh.positions[v]);
      if (normals) out.normals.push_back(mesh.normals[v]);
      // DESIGN 5 reads tile coordinates as uv * repeat with tile y along -B, toward the image's
      // bottom; t's frame is right-handed about the normal, so its y goes to -v: the tile then
      // shows as its image does (tangent w = +1) rather than mirrored.
      out.uvs.push_back(glm::vec2(t.x, -t.y) / float(repeat));
    }
    out.indices.push_back(it->second);
  }
  if (!normals) geometry::make_flat_normals(out);
  geometry::SurfaceOptions options;
  options.keep_mesh_tangents = false;
  options.warn = false;
  geometry::prepare_surface(out, out.name, options);
  return out;
}

TiledMesh tile_cached(const geometry::TriangleMesh& mesh, const TilingOptions& options, double repeat, const std::string& what,
                      const fs::path& cache_dir) {
  RefinedTiling refined = parametrize_refined(mesh, options, what, &cache_dir);
  TiledMesh out;
  out.mesh = apply(refined.mesh, refined.tiling, repeat);
  out.tiling = std::move(refined.tiling);
  return out;
}

}  // namespace mesotile::tiling
