// Engine-made tile coordinates (DESIGN 6, docs/TILING.md): a seamless tile parametrization of a
// triangle mesh built on its welded topology, using none of its UVs.
//
// A model's own UVs are an atlas for painted textures: charts of every size and direction. For a
// tiling material the engine makes its own coordinates t (units of tiles), by the global route of
// mixed-integer quadrangulation (Bommes, Zimmer, Kobbelt, "Mixed-Integer Quadrangulation",
// SIGGRAPH 2009):
//   1. an N-RoSy orientation field per face (N = the tile's rotational symmetry, 1, 2 or 4),
//      smoothest, or aligned to principal curvature directions or to a world axis;
//   2. its cones (vertices whose field index is not 0) and a cut graph through them that makes the
//      surface a disk; the field is combed (period jumps 0) across every uncut edge;
//   3. a Poisson solve for t whose gradient follows the field at 1 / tile_size tiles per metre,
//      with each cut edge's transition t' = R(2 pi k / N) t + m;
//   4. the translations m rounded to whole tiles (and re-solved), so the lattice, and the tile's
//      pattern with it, continues across every edge: only the cones are irregular points.
#pragma once

#include <mesotile/core/file.h>
#include <mesotile/geometry/mesh.h>

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mesotile::tiling {

// How a tiled object gets its tile coordinates (material and scene key `tiling.mode`).
enum class TilingMode { Auto, Uv };
// What the orientation field follows (`tiling.align`).
enum class Alignment { Smooth, Curvature, Up };
// What the tiling does at the model's hard edges (`tiling.hard_edges`): edges where the model
// splits its normals and turns by at least kCreaseDegrees, as a box's edges. Cut: the pattern
// starts again on each side, as on a brick wall's corner, and each side keeps its own direction
// (a field of symmetry 1 or 2 cannot turn by the quarter a box's corner needs, so without the cut
// it shears whole faces). Continue: the pattern runs on across them, with cones at the corners.
// Auto: cut for symmetry 1 and 2, continue for 4.
enum class HardEdges { Auto, Cut, Continue };
inline constexpr double kCreaseDegrees = 30.0;

const char* tiling_mode_name(TilingMode mode);
const char* alignment_name(Alignment align);
const char* hard_edges_name(HardEdges hard_edges);
std::optional<TilingMode> parse_tiling_mode(std::string_view name);
std::optional<Alignment> parse_alignment(std::string_view name);
std::optional<HardEdges> parse_hard_edges(std::string_view name);

// TilingOptions::refine = kRefineAuto: refine while the tiling misses the scale or anisotropy bound
// and one more level measurably helps, within a triangle budget (parametrize_refined).
inline constexpr int kRefineAuto = -1;
inline constexpr int kRefineMax = 3;
// The automatic choice makes at most kRefineAutoMax levels, none with more triangles than
// kRefineAutoTriangles (each level is 4x the triangles to tile and to draw; 50k keeps the refined
// tiling near a second and a half; a third level measured slower by 5-10x and no better).
inline constexpr int kRefineAutoMax = 2;
inline constexpr std::size_t kRefineAutoTriangles = 50000;
// ...and does not refine models whose median edge is under this many tiles: their tiles are
// larger than the model's features, which no resolution fixes (docs/TILING.md, "Coarse models").
inline constexpr double kRefineAutoMinEdgeTiles = 0.2;

struct TilingOptions {
  double tile_size = 0.25;  // metres: the world width of one tile
  int symmetry = 4;         // N: the tile looks the same turned by 360/N degrees (1, 2 or 4)
  Alignment align = Alignment::Smooth;
  glm::vec3 up{0.0f, 1.0f, 0.0f};  // the world axis for Alignment::Up (tile y follows it where it can)
  // Tiles over which the surface's curvature is spread before the field is solved: 0 keeps a cone
  // wherever the mesh concentrates curvature (the best scale); 1-4 gather them into fewer cones
  // at the price of stretch (docs/TILING.md has the trade measured).
  double cone_smoothing = 0.0;
  // Tiles: where the coordinates fold, the field's cones nearer each other than a radius are
  // merged into their sum (a pair of opposite indices cancels), radii 0.25, 0.35, 0.5, ... up to
  // this one, first near the folds, then everywhere, until nothing folds; the result with the
  // fewest folds that stretches no more than the unfolding may is kept. 0: never
  // (docs/TILING.md, "Cones a fraction of a tile apart").
  double cone_merge = 0.7;
  HardEdges hard_edges = HardEdges::Auto;
  // Levels of midpoint subdivision of the model before its tile coordinates are made (0 to 3,
  // each 4x the triangles; the shape does not change): on a coarse model whose triangles are
  // about a tile wide, each cone's one-ring is a large share of the area and stretched by
  // construction, and a finer mesh gives the coordinates room (docs/TILING.md, "Coarse models").
  // kRefineAuto: the level is chosen by measuring the tiling (parametrize_refined; materials'
  // default). Callers parametrize and apply to tiling_mesh(mesh, options), or through
  // parametrize_refined / tile_cached, which resolve kRefineAuto.
  int refine = 0;
  // Whether hard edges are cut with these options (Auto resolved by the symmetry).
  bool cuts_hard_edges() const { return hard_edges == HardEdges::Cut || (hard_edges == HardEdges::Auto && symmetry < 4); }
};

// A singular vertex of the field: the lattice turns by index * 360 degrees around it.
struct Cone {
  std::uint32_t vertex = 0;  // welded vertex (geometry::Topology numbering)
  glm::vec3 position{0.0f};
  int index_quarters = 0;    // index * 4 (so 1 = +1/4, -1 = -1/4, 2 = +1/2)
  double index() const { return index_quarters / 4.0; }
};

// What the tiling measured on its own result (docs/TILING.md: what must hold).
struct TilingStats {
  std::size_t faces = 0, vertices = 0, edges = 0;
  std::size_t cut_edges = 0;         // edges where the two faces' coordinates differ by a transition
  std::size_t rotation_seams = 0;    // cut edges whose transition has a rotation
  std::size_t defect_edges = 0;      // interior edges whose two sides do not agree up to a lattice symmetry (1e-4 tiles)
  std::size_t crease_edges = 0;      // hard edges cut (TilingOptions::hard_edges): the pattern starts again there
  std::size_t flipped_faces = 0;     // faces whose map reverses orientation
  std::size_t degenerate_faces = 0;  // faces whose map has (almost) zero area
  double max_transition_error = 0;   // tiles: worst disagreement across a non-defect edge
  double scale_within_20 = 0;        // area fraction whose tile width is within 20% of tile_size
  double anisotropy_95 = 0;          // the 95th area percentile of sigma_max / sigma_min
  double tile_width_median = 0;      // metres
  int euler_characteristic = 0;
  int cone_index_sum_quarters = 0;   // Poincare-Hopf: equals 4 * chi on closed meshes
  std::size_t field_cones = 0;       // the orientation field's own cones, before any merge
  double cones_merged_within = 0;    // tiles: where the coordinates folded, the merge radius kept (0: none kept)
  bool cones_merged_everywhere = false;  // that merge took every cluster within it, not only those near the folds
  double seconds = 0;                // wall time of parametrize()
};

struct TileParametrization {
  TilingOptions options;  // as made: with tiling.refine = "auto", the level chosen
  // Tile coordinates of every triangle corner, three per triangle in the mesh's index order.
  std::vector<glm::vec2> corner_tiles;
  std::vector<Cone> cones;
  std::vector<std::uint32_t> defect_edges;  // as welded vertex pairs, two entries per edge
  TilingStats stats;
  std::vector<std::string> warnings;        // fallbacks taken (open boundary, components, ...)
  // With tiling.refine = "auto" (parametrize_refined): the stats of every level measured, from 0;
  // options.refine says which was kept. Empty for a level given by number.
  std::vector<TilingStats> refine_measured;
};

// Builds tile coordinates for `mesh` (positions and indices; normals only to find hard edges;
// UVs and tangents are not read). `what` names the mesh in errors and warnings. Works on open meshes (the field and the
// coordinates are free at the boundary) and on several components (each its own solve). Throws
// Error(MeshInvalid) naming the element for non-manifold edges, an empty mesh, or non-finite
// positions; degenerate triangles are skipped (their corners get their neighbours' coordinates)
// with a warning.
TileParametrization parametrize(const geometry::TriangleMesh& mesh, const TilingOptions& options,
                                const std::string& what);

// The same through the tiling cache: `cache_dir`/<hash>.tiling, keyed by a content hash of the
// positions, the indices, the options and the tiling version; written atomically. A corrupt or
// stale file is rebuilt, never half-read. Empty `cache_dir`: paths::atlas_dir().
TileParametrization parametrize_cached(const geometry::TriangleMesh& mesh, const TilingOptions& options,
                                       const std::string& what, const fs::path& cache_dir = {});

// Measures continuity, scale, anisotropy and flips of given corner coordinates (what
// parametrize() stores in stats; tests call it on any coordinates).
TilingStats measure(const geometry::TriangleMesh& mesh, const std::vector<glm::vec2>& corner_tiles,
                    const TilingOptions& options);

// The mesh the tile coordinates are made for and drawn on: `mesh` itself, or its midpoint
// subdivision with options.refine levels (geometry::subdivide_linear; 0 to 3, not kRefineAuto).
// What parametrize() and apply() take.
geometry::TriangleMesh tiling_mesh(const geometry::TriangleMesh& mesh, const TilingOptions& options);

// Whether a tiling meets the bounds docs/TILING.md holds every model to: tile width within 20% on
// 95% of the area, anisotropy p95 at most 1.3, nothing flipped or of zero area.
bool meets_tiling_bounds(const TilingStats& stats);

// Whether level `finer`'s tiling is measurably better than `coarser`'s: no more folded faces, no
// less area within 20% (0.005), and fewer folds, or a p95 at least 3% lower, or 0.01 more area
// within 20% at a p95 no more than 1% higher.
bool refinement_helps(const TilingStats& coarser, const TilingStats& finer);

// The mesh the coordinates were made for and the coordinates. With options.refine 0 to 3, the
// tiling of tiling_mesh(mesh, options). With kRefineAuto, the level chosen by measurement: from
// 0, the next level is made while the last one misses the bounds (meets_tiling_bounds), the model's
// median edge is at least kRefineAutoMinEdgeTiles, the next level has at most kRefineAutoTriangles
// and kRefineAutoMax is not reached; it is kept where refinement_helps, else the choice stops.
// `cache_dir` null: every level parametrized anew; else through parametrize_cached (empty: the
// atlas directory), each level under its own key.
struct RefinedTiling {
  geometry::TriangleMesh mesh;  // tiling_mesh at the level made
  TileParametrization tiling;
};
RefinedTiling parametrize_refined(const geometry::TriangleMesh& mesh, const TilingOptions& options, const std::string& what,
                                  const fs::path* cache_dir);

// The median length of the mesh's triangle edges, in units of options.tile_size: about 1 on a
// model whose triangles are a tile wide, where tiling.refine helps (docs/TILING.md).
double median_edge_tiles(const geometry::TriangleMesh& mesh, const TilingOptions& options);

// The mesh the renderer draws: vertices split wherever the corner coordinates differ, uvs set to
// t / repeat (so that the material's `repeat` gives back t, with tile y along the image's down
// direction as DESIGN 5 reads it), tangents, curvatures and tile scales recomputed from them
// (geometry::prepare_surface). Every mode and the shadow pass then read the same vertex stream.
geometry::TriangleMesh apply(const geometry::TriangleMesh& mesh, const TileParametrization& tiling, double repeat);

// A model in auto mode as the renderer draws it: parametrize_refined through the cache, applied
// with `repeat`. The scene loader and the game's rebuilds tile through it.
struct TiledMesh {
  geometry::TriangleMesh mesh;  // apply()'s vertex stream
  TileParametrization tiling;   // of the refined mesh (parametrize_refined)
};
TiledMesh tile_cached(const geometry::TriangleMesh& mesh, const TilingOptions& options, double repeat, const std::string& what,
                      const fs::path& cache_dir = {});

}  // namespace mesotile::tiling
