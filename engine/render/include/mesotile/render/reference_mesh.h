// The true-displacement reference of DESIGN 7, the ground truth VDM approximates: the base mesh
// refined with OpenSubdiv (Loop) to a fine level and each vertex moved along its normal by
// -delta(uv) s, with delta = depth (1 - H) in tile units and s the tile's world length there.
// Pure geometry (no GL); the renderer draws it with the same maps and shading as the other modes.
#pragma once

#include <mesotile/geometry/mesh.h>

namespace mesotile::vdm {
class HeightField;
}

namespace mesotile::render {

struct ReferenceParams {
  double depth = 0.05;   // tile units
  double repeat = 1.0;   // tiles per UV unit
  int level = -1;        // refinement level; -1: reference_level() picks it
  double texels_per_edge = 1.0;       // auto level: refine until an edge spans at most this many height-map texels
  std::size_t max_triangles = 3'000'000;  // auto level: never more than this
};

// The level at which the refined mesh's mean edge spans at most `texels_per_edge` height-map
// texels, capped so the triangle count stays under `max_triangles` (each Loop level x4).
int reference_level(const geometry::TriangleMesh& base, const vdm::HeightField& field, const ReferenceParams& params);

// The displaced mesh: normals of the displaced surface (area-weighted, continuous across UV seams
// because split vertices are welded for the displacement and the normals), UVs kept, tile scales
// kept so the same shaders apply. Vertices split at a seam get the mean of their displacements,
// so the reference never cracks where the two sides' UVs disagree.
geometry::TriangleMesh displaced_reference(const geometry::TriangleMesh& base, const vdm::HeightField& field,
                                           const ReferenceParams& params);

}  // namespace mesotile::render
