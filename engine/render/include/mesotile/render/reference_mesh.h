// The true-displacement reference of DESIGN 7, the ground truth VDM approximates, in two parts:
// - here, on the CPU and view-independent (no GL): the base mesh refined with OpenSubdiv (Loop)
//   to a moderate level, with what the displacement needs per vertex, welded so that no seam
//   cracks (build_reference);
// - on the GPU (gpu_reference_mesh.h, shaders/surface/reference.tesc/.tese): screen-adaptive
//   tessellation of every refined triangle, each edge split until it spans at most
//   `edge_pixels` on screen (or `edge_texels` height-map texels, whichever is coarser), every
//   generated vertex moved along the interpolated normal by -delta(uv) s, with delta =
//   depth (1 - H) in tile units sampled from the full-resolution height map in the evaluation
//   shader and s the tile's world length there.
#pragma once

#include <mesotile/geometry/mesh.h>

#include <cstddef>
#include <vector>

namespace mesotile::vdm {
class HeightField;
}

namespace mesotile::render {

struct ReferenceParams {
  double depth = 0.05;   // tile units
  double repeat = 1.0;   // tiles per UV unit
  // The surface that is displaced. Limit: the Loop limit surface of the mesh (OpenSubdiv), the
  // smooth surface the mesh stands for, whose curvature vdm's tensors estimate. Drawn: the mesh
  // as every other mode draws it, flat triangles with interpolated normals, refined at midpoints
  // (geometry::subdivide_linear): what a game's tessellation displacement of the same model gives,
  // and at depth 0 exactly the surface the other modes show (docs/FIDELITY.md, "The base surface").
  enum class Base { Limit, Drawn };
  Base base = Base::Limit;
  // The base (CPU): refinement level; -1: reference_level() picks it.
  int level = -1;
  double texels_per_edge = 16.0;          // auto level: refine until a mean edge spans at most this many texels
  std::size_t max_triangles = 1'000'000;  // auto level: never more than this
  // The tessellation (GPU, per frame): an edge is split until each piece spans at most
  // `edge_pixels` pixels (its length seen at its distance) or `edge_texels` height-map texels,
  // whichever piece is longer, into at most `max_tessellation` pieces (GL's limit is 64).
  // Half a pixel: the fidelity table's 4 samples a pixel resolve finer geometry than 1-pixel
  // pieces (at 1 px the finer reference changed 7 of 26 cases by 0.50-0.64 levels, at 0.5 px every
  // case by 0.13-0.48; docs/FIDELITY.md, 2026-12-21).
  float edge_pixels = 0.5f;
  float edge_texels = 0.5f;
  int max_tessellation = 64;
  // The displacement reads the height map prefiltered over this many pixels (the mip level
  // whose texels are that wide where the point is seen): the surface a pixel can resolve, so that
  // finer tessellation converges instead of aliasing texels smaller than a pixel; 0: the
  // full-resolution map everywhere.
  float filter_pixels = 1.0f;
  // Patches off screen or facing away (beyond 30 degrees, room for the displacement to show
  // through) are skipped in the colour pass; the shadow pass draws them all.
  bool cull = true;
  // The finer reference of a convergence check: one more base level, half the target edges.
  ReferenceParams finer() const;
};

// The level at which the refined mesh's mean edge spans at most `texels_per_edge` height-map
// texels, capped so the triangle count stays under `max_triangles` (each Loop level x4).
int reference_level(const geometry::TriangleMesh& base, const vdm::HeightField& field, const ReferenceParams& params);

// The refined base, ready for the tessellation stages. `mesh` is the limit surface at `level`
// (OpenSubdiv: Loop, hard edges as infinitely sharp creases), with its shading normals, tangents,
// UVs and tile scales per corner. Per vertex, welded over the copies a seam splits (so both sides
// of a seam compute the same points):
// - `directions`: the displacement direction, the mean normal of the copies;
// - `scales`: s, metres per tile (the tile scale refined with the mesh, divided by repeat);
// - `offsets`: the mean of the copies' displacement delta(uv) s, metres;
// - `seam`: 1 where the copies' tile coordinates differ by more than a whole tile (a chart
//   seam), 0 elsewhere (a periodic wrap is no seam: the height map repeats). An edge between two
//   seam vertices takes the linear interpolation of `offsets`, so the two sides never crack.
struct ReferenceMesh {
  geometry::TriangleMesh mesh;
  std::vector<glm::vec3> directions;
  std::vector<float> scales, offsets, seam;
  int level = 0;
  std::size_t seam_vertices = 0;
};

// Builds the refined base (the reference's CPU cost; what "reference build time" measures).
ReferenceMesh build_reference(const geometry::TriangleMesh& base, const vdm::HeightField& field, const ReferenceParams& params);

}  // namespace mesotile::render
