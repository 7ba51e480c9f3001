// Fold removal and stretch relaxation of finished tile coordinates (docs/TILING.md, "Injective
// post-process"), with every transition and every cone kept exactly.
//
// The coordinates parametrize() makes are seamless, but the rounding of the translations pulls
// cones onto lattice points and can fold the triangles next to them. This pass:
//   1. recovers the structure from the mesh and the per-corner coordinates alone: for each
//      interior edge the lattice symmetry t_f1 = R(q) t_f0 + m (q quarter turns, m whole tiles)
//      relating its two faces' corners, and from those, per vertex, its nodes: the corners that
//      the uncut edges and the transitions tie together, each corner being R(q_c) p + s_c of its
//      node's one position p (s_c whole tiles). Moving p moves every corner of the node by
//      R(q_c) dp, so every transition is kept exactly. A node whose corners' transitions compose
//      to a rotation around it (a cone), and every listed cone, is fixed.
//   2. untangles: the folded triangles' one-ring (widened to 2 and 4 rings while a fold stays)
//      minimises the foldover-free energy of Garanzha, Kaporin, Kudryavtseva, Protais, Ray,
//      Sokolov, "Foldover-free maps in 50 lines of code" (ACM TOG 2021), sum_f A_f ((1 - theta)
//      |J|^2 + theta (det^2 + 1)) / chi(det, eps), by L-BFGS with eps driven to 0; what is left,
//      fan by fan, Gauss-Seidel: with the other corners fixed each face's determinant is affine in
//      the vertex's position, so the vertex goes to the nearest point of its one-ring's kernel
//      where every determinant is at least a fifth of the right area (a 2D linear programme);
//   3. optionally (InjectiveOptions::relax, off in parametrize(): measured no better on the
//      issue's measures, docs/TILING.md) minimises the symmetric Dirichlet energy
//      sum_f A_f (|J|^2 + |J^-1|^2) at the tile size (J in tiles per tile_size metres, so the
//      target is a rotation at tile_size) around stretched triangles, by SLIM (Rabinovich,
//      Poranne, Panozzo, Sorkine-Hornung, "Scalable Locally Injective Mappings", ACM TOG 2017:
//      the reweighted proxy sum_f A_f |W_f (J_f - R_f)|^2), each step followed by the
//      flip-preventing line search of Smith and Schaefer, "Bijective Parameterization with Free
//      Boundaries" (SIGGRAPH 2015, section 4: the largest step before a determinant reaches 0),
//      then backtracking on the energy; kept only where it lowers the anisotropy p95.
// The result is kept only with fewer folds and an anisotropy p95 at most 12% worse than the input
// (kWorstAnisotropyGrowth); where the whole result is not, its moved vertices are taken cluster by
// cluster (those that share a triangle), least harm per fold removed first, each kept where the
// whole map still meets that rule (docs/TILING.md, "Folds", step 4).
// A fold whose triangle has no free vertex (every corner a cone) cannot be removed by moving
// vertices: it is reported with the cones' vertices and tile positions.
#pragma once

#include "surface_graph.h"

#include <mesotile/tiling/tiling.h>

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mesotile::tiling::detail {

// How much worse the anisotropy p95 may get for fewer folds: the post-process's do-no-harm rule
// (step 4), and the cone merge's (parametrization.cpp), which stretches at most as this pass may.
// 1.12 since 2026-12-25b (1.1 before): with 1.1 Spot with the shipped bricks kept one flipped
// triangle, whose cluster's unfolding took the map's p95 from 2.473 to 2.500, 1.106x its input's
// 2.26 (docs/TILING.md, "Folds", step 4). A flipped triangle is a mirrored patch of bricks at any
// distance; 1% more p95 is not seen.
constexpr double kWorstAnisotropyGrowth = 1.12;

// Per-corner structure recovered from coordinates (step 1).
struct TileStructure {
  std::vector<std::int32_t> corner_node;   // per corner (3 per mesh triangle), -1 for degenerate triangles
  std::vector<std::uint8_t> corner_turn;   // quarter turns q_c: corner = R(q_c) node + shift
  std::vector<glm::dvec2> corner_shift;    // whole tiles
  std::vector<glm::dvec2> node_position;   // tiles, in the node's own chart
  std::vector<std::uint32_t> node_vertex;  // welded vertex
  std::vector<char> node_fixed;            // cones, nodes whose transitions turn around them, defect ends
  std::size_t defect_edges = 0;            // interior edges whose sides agree up to no lattice symmetry
};

TileStructure recover_structure(const SurfaceGraph& g, const std::vector<glm::dvec2>& corners, int symmetry,
                                const std::vector<std::uint32_t>& cone_vertices);

struct InjectiveReport {
  std::size_t folded_before = 0, folded_after = 0;  // triangles with det J <= 0 (or no area in tile space)
  std::size_t moved_nodes = 0;
  std::size_t untangle_rounds = 0, relax_iterations = 0, relaxed_faces = 0;
  double energy_before = 0, energy_after = 0;
  double anisotropy_before = 0, anisotropy_after = 0;  // area 95th percentile of sigma_max / sigma_min, whole mesh
  bool reverted = false;        // nothing of the untangling was kept: the input stays
  std::size_t clusters_tried = 0, clusters_kept = 0;  // where the whole result broke the rule: its clusters, one at a time
  bool relax_kept = false;  // the relaxation lowered the anisotropy p95 (else its result was dropped)  // the result was no better than the input (folds, anisotropy): the input is kept  // area-mean symmetric Dirichlet on the relaxed faces (4 = isometry)
  std::vector<std::string> unresolved;         // folds no free vertex could remove, each described
  std::vector<std::string> pinned;             // free vertices between two cones rounded to one lattice point
  double seconds = 0, seconds_untangle = 0, seconds_relax = 0;  // the whole pass; structure and untangling; relaxation
};

struct InjectiveOptions {
  bool relax = false;            // step 3; off in parametrize(): measured, it lowers the energy but not the measures
  bool relax_stretched = true;   // relax the neighbourhoods of stretched triangles (align = smooth only)
  bool relax_folds = false;      // and of the triangles the untangler moved
  int max_relax_iterations = 8;
};

// Steps 1-3 on double-precision corner coordinates (3 per mesh triangle, in tiles), in place.
InjectiveReport make_injective(const SurfaceGraph& g, const std::vector<FaceFrame>& frames,
                               std::vector<glm::dvec2>& corners, const std::vector<std::uint32_t>& cone_vertices,
                               const TilingOptions& options, const InjectiveOptions& how = {});

// What parametrize() calls on its finished result (before degenerate triangles copy their
// neighbours' corners): the corners in place, unresolved folds as warnings naming `what`.
void make_injective(const SurfaceGraph& g, const std::vector<FaceFrame>& frames, TileParametrization& result,
                    const std::string& what);

}  // namespace mesotile::tiling::detail
