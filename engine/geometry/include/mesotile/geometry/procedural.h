// Procedural closed meshes with UVs and tangents.
#pragma once

#include <mesotile/geometry/mesh.h>

namespace mesotile::geometry {

// UV sphere centred at the origin: u = longitude / 2pi (from +X toward -Z... see procedural.cpp),
// v = latitude from the south pole (0) to the north pole (1). Smooth analytic normals.
// u spans [0, u_tiles], v spans [0, v_tiles] (whole numbers make the wrap seam tiling-compatible;
// u_tiles = 2 v_tiles makes the tiles square at the equator).
TriangleMesh make_uv_sphere(float radius, int segments, int rings, float u_tiles = 1.0f, float v_tiles = 1.0f);

// A square in the XZ plane centred at the origin, normal +Y, UVs over [0, size] x [0, size] (one
// UV unit per metre).
TriangleMesh make_ground_plane(float size);

// Torus around +Y: major radius R (ring), minor radius r (tube). u runs along the ring (angle
// theta from +Z toward +X) over [0, u_tiles], v around the tube (angle phi from the outer equator
// toward +Y) over [0, v_tiles]; both wrap. Whole tile counts make both seams tiling-compatible.
// Analytic curvature (outward normal): 1/r along the tube, cos(phi) / (R + r cos(phi)) along the ring.
TriangleMesh make_torus(float major_radius, float minor_radius, int segments, int sides, int u_tiles, int v_tiles);

// Open cylinder of radius r around +Y from y = 0 to y = height (for curvature tests: 1/r around, 0
// along). u around over [0, u_tiles], v = y / (2 pi r / u_tiles) (square tiles).
TriangleMesh make_cylinder(float radius, float height, int segments, int rows, int u_tiles);

// (p, q) torus knot: a tube of radius `tube_radius` around the curve
// ((R + a cos(q t)) cos(p t), a sin(q t), (R + a cos(q t)) sin(p t)), framed by a
// rotation-minimizing frame (Wang et al. 2008, double reflection) with its closing twist spread
// evenly. u along the curve (whole tiles, about square), v around the tube over [0, v_tiles].
TriangleMesh make_torus_knot(int p, int q, float radius, float curve_amplitude, float tube_radius, int segments,
                             int sides, int v_tiles);

// Capsule along +Y: a cylinder of radius r and length `length` between two hemispheres. u around
// over [0, u_tiles], v along the profile's arc length at the same density (square tiles).
TriangleMesh make_capsule(float radius, float length, int segments, int rings_per_hemisphere, int rows, int u_tiles);

// Box with half extents `half_extents` (of its outer surface) whose edges and corners are rounded
// with `radius`. Six UV charts, one per face, UVs along arc length in tiles of about `tile_size`
// metres (whole tiles per face). `resolution`: samples per metre.
TriangleMesh make_rounded_box(const glm::vec3& half_extents, float radius, float resolution, float tile_size);

// A closed genus-2 surface: the two-hole frame of unit cubes (5 x 1 x 3 cells, holes at cells (1,1)
// and (3,1)), Catmull-Clark subdivided `level` times (OpenSubdiv) and scaled by `scale`. Each base
// face is one UV tile (face-varying UVs).
TriangleMesh make_genus2(int level, float scale);

// The meshes that mesotile-assets writes into assets/meshes/, with their expected genus.
struct ProceduralAsset {
  std::string file_name;  // e.g. "torus.glb"
  TriangleMesh mesh;
  int genus = 0;
  // Its UVs measure better for tiling than engine-made coordinates by issue 12's measures
  // (anisotropy p95, area within 20% of the tile width; docs/TILING.md "Using it"): only the
  // rounded box, whose six charts are whole tiles with no pole. The others are stretched in uv
  // (the caps' and the sphere's poles, the torus's rings, the knot's tube, the gallery's thin
  // sides), so mesotile-assets marks them for auto tiling.
  bool uv_for_tiling = false;
};
std::vector<ProceduralAsset> procedural_assets();

}  // namespace mesotile::geometry
