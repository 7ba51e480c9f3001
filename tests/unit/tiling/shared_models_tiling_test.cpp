// The tiling on every model a user might bring (../shared/assets/models, skipped with a message
// when absent) and on every generated mesh, measured as docs/TILING.md states it:
//   continuity: no defect edge (every interior edge agrees up to a lattice symmetry within 1e-4
//   tiles); cones: Poincare-Hopf (indices add up to the Euler characteristic); scale, anisotropy
//   and folds: at least the values measured (2026-12-15; folds and anisotropy 2026-12-21, after the
//   injective post-process of injective.h; Spot, the torus knot and genus2 2026-12-21b, with the
//   rounding that keeps neighbouring cones on distinct lattice points; every row 2026-12-21d, with
//   the smooth scale of the Poisson target, parametrization.cpp's ScaleSmoother), which are
//   what docs/TILING.md reports against the targets (scale within 20% of tile_size on 95%
//   of the area, anisotropy <= 1.3 on 95%, no fold). A change that makes a model worse fails here.
#include <mesotile/core/paths.h>
#include <mesotile/geometry/procedural.h>
#include <mesotile/geometry/subdivision.h>
#include <mesotile/scene/gltf.h>
#include <mesotile/tiling/tiling.h>

#include "injective.h"
#include "cone_structure.h"
#include "tiling_options.h"
#include "surface_graph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <vector>

using namespace mesotile;
using namespace mesotile::tiling;

namespace {

struct Expectation {
  const char* name;
  double tile_size;
  double min_scale_within_20;  // area fraction
  double max_anisotropy_95;
  std::size_t max_folds;
};

void check(const geometry::TriangleMesh& mesh, const Expectation& e, bool closed) {
  TilingOptions o;
  o.tile_size = e.tile_size;
  const TileParametrization t = parametrize(mesh, o, e.name);
  const TilingStats& s = t.stats;
  std::printf("%-16s %6zu faces %3zu cones  cut %4zu (%4zu turning)  within20 %.3f  aniso95 %.3f  folds %zu  %.2f s\n", e.name,
              s.faces, t.cones.size(), s.cut_edges, s.rotation_seams, s.scale_within_20, s.anisotropy_95, s.flipped_faces,
              s.seconds);
  EXPECT_EQ(s.defect_edges, 0u) << e.name;
  EXPECT_LT(s.max_transition_error, 1e-4) << e.name;
  if (closed) {
    EXPECT_EQ(s.cone_index_sum_quarters, 4 * s.euler_characteristic) << e.name;
  }
  for (const Cone& c : t.cones) EXPECT_LT(c.index_quarters, 4) << e.name << ": an unsplit cone of index >= 1";
  EXPECT_GE(s.scale_within_20, e.min_scale_within_20) << e.name;
  EXPECT_LE(s.anisotropy_95, e.max_anisotropy_95) << e.name;
  EXPECT_LE(s.flipped_faces, e.max_folds) << e.name;
}

// The first mesh of a shared model (`file` under ../shared/assets), without its images; nullopt on
// a fresh clone.
std::optional<geometry::TriangleMesh> shared_mesh(const char* file) {
  const auto dir = paths::shared_asset_dir();
  if (!dir) return std::nullopt;
  scene::GltfOptions go;
  go.load_images = false;
  go.surface.warn = false;
  return scene::load_gltf(*dir / file, go).meshes.at(0).mesh;
}

// A generated mesh of assets/meshes/ by its file name (geometry::procedural_assets).
geometry::TriangleMesh generated_mesh(const std::string& file_name) {
  for (auto& asset : geometry::procedural_assets())
    if (asset.file_name == file_name) return std::move(asset.mesh);
  ADD_FAILURE() << "no generated mesh " << file_name;
  return {};
}

// Spot's mesh (../shared/assets/models/spot).
std::optional<geometry::TriangleMesh> shared_spot() { return shared_mesh("models/spot/spot_triangulated.gltf"); }

}  // namespace

TEST(TilingSharedModels, EveryModelTilesSeamlessly) {
  const auto dir = paths::shared_asset_dir();
  if (!dir) GTEST_SKIP() << "../shared/assets is absent (fresh clone): third-party models not available";
  // Tile sizes about 1/15 of each model's size, so that every model carries a comparable number
  // of tiles; thresholds: the measured values with a small margin (see the file comment).
  const struct {
    const char* file;
    Expectation e;
  } cases[] = {
      // Spot's area within 20% went from 0.986 to 0.980 when the rounding began to keep neighbouring
      // cones apart (2026-12-21b: 2 folds to 0, anisotropy p95 1.477 unchanged): docs/TILING.md.
      // The smooth scale (2026-12-21d): Spot p95 1.477 -> 1.442, the geosphere 1.344 -> 1.281 (within
      // 20% 0.986 -> 0.974), the torus knot 1.380 -> 1.397 (the one shared model it raises),
      // ClearcoatWicker 1.269 -> 1.247; docs/TILING.md, "The smooth scale". The smooth field's
      // renormalised rounds (2026-12-25, docs/TILING.md "The field's renormalised rounds"): Spot
      // within 20% 0.981 -> 0.984, p95 1.442 -> 1.452; the geosphere 0.974 -> 0.998. The smooth
      // field's second start, the world's cube (2026-12-25, docs/TILING.md "Two starts for the
      // smooth field"): ClearcoatWicker within 20% 0.986 -> 0.988, p95 1.247 -> 1.212; the rest
      // keep the field from the x axis.
      {"models/spot/spot_triangulated.gltf", {"spot", 0.1, 0.975, 1.46, 0}},
      {"models/geosphere.gltf", {"geosphere", 2.5, 0.99, 1.29, 0}},
      {"models/torusknot.gltf", {"torusknot", 3.0, 0.98, 1.41, 0}},
      {"models/ClearcoatWicker.glb", {"wicker", 0.06, 0.98, 1.22, 0}},
      // Fox: 6 folds to 5 when the post-process began to unfold cluster by cluster (2026-12-21c; within
      // 20% 0.903 -> 0.902, anisotropy p95 2.983 -> 2.994), 5 to 4 with the smooth scale (2026-12-21d;
      // within 20% 0.902 -> 0.879, p95 2.994 -> 2.621), 4 to 0 (and 24 of no area to 2) with its cones
      // merged within 0.7 tiles near the folds (2026-12-25: 55 cones to 37, within 20% 0.879 ->
      // 0.854, p95 2.621 -> 2.335): docs/TILING.md, "Cones a fraction of a tile apart". With the
      // smooth field's renormalised rounds (2026-12-25) 51 cones merged to 35, within 20% 0.878,
      // p95 2.276, and no triangle of no area left (2 before).
      {"models/Fox.glb", {"fox", 10.0, 0.875, 2.30, 0}  /* 576 triangles for 51 cones: docs/TILING.md */},
      {"models/Box.glb", {"box", 0.1, 1.0, 1.001, 0}},
  };
  scene::GltfOptions go;
  go.load_images = false;
  go.surface.warn = false;
  for (const auto& c : cases) {
    const scene::Scene s = scene::load_gltf(*dir / c.file, go);
    ASSERT_FALSE(s.meshes.empty()) << c.file;
    // Every primitive of the model (ClearcoatWicker has several): each must tile.
    for (const auto& m : s.meshes) check(m.mesh, c.e, m.surface.topology.closed());
  }
}

// Spot with the shipped bricks' settings (materials/bricks.toml: 0.30 m, symmetry 2, up; the
// bricks-spot frame test): 28 triangles folded next to single cones, none stuck, and unfolding
// them all raised the anisotropy p95 from 2.42 to 2.74, past the post-process's 10%, so all 28
// stayed. Taken cluster by cluster (docs/TILING.md, "Folds", step 4) 9 of the 10 clusters are
// kept within the same 10%: 3 flipped, p95 2.632, within 20% 0.827 (measured 2026-12-21c). With the
// smooth scale (2026-12-21d) 23 fold before the post-process, and 10 of its 11 clusters are kept:
// 1 flipped, p95 2.473, within 20% 0.811. Merging its cones (2026-12-25) cancels four pairs and
// removes the fold, but stretches past its rule (p95 2.79, within 20% 0.74) and is not kept. Since
// the rule allows 12% (2026-12-25b, injective.h's kWorstAnisotropyGrowth) the whole untangled map
// is kept: unfolding all 23 takes the p95 from 2.26 to 2.500 (1.106x): no fold, within 20% 0.811.
// Bounds: no fold; p95 the rule's own limit (1.12 x 2.26 = 2.53); within 20% 0.005 below the
// measured value. With the 10% rule it fails (1 flipped).
TEST(TilingSharedModels, SpotWithShippedBricksSettingsDoesNotFold) {
  const auto spot = shared_spot();
  if (!spot) GTEST_SKIP() << "../shared/assets is absent (fresh clone): third-party models not available";
  const TileParametrization t = parametrize(*spot, test::with(0.30, 2, Alignment::Up), "spot-bricks");
  std::printf("spot-bricks      %6zu faces %3zu cones  within20 %.3f  aniso95 %.3f  folds %zu\n", t.stats.faces, t.cones.size(),
              t.stats.scale_within_20, t.stats.anisotropy_95, t.stats.flipped_faces);
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_EQ(t.stats.cone_index_sum_quarters, 4 * t.stats.euler_characteristic);
  EXPECT_EQ(t.stats.flipped_faces, 0u);  // 28 with the whole-map rule at 10% (and without the smooth scale), 1 cluster by cluster
  EXPECT_EQ(t.stats.degenerate_faces, 0u);
  EXPECT_LE(t.stats.anisotropy_95, 2.53);
  EXPECT_GE(t.stats.scale_within_20, 0.806);
}

// Spot with the shipped pebbles' settings (materials/pebbles.toml: 0.30 m, symmetry 4, smooth):
// five tiles across the cow, whose horns, ears and hooves each gather two or three quarter cones
// within a tenth of a tile. With the field's own cones the rounding stuck pairs of them on one
// lattice point: 110 flipped and 4 of no area (measured 2026-12-25 with the field's renormalised
// rounds, within 20% 0.935, p95 2.409; 15 and 6 before them). Merged where they fold
// (docs/TILING.md, "Cones a fraction of a tile apart"): the clusters within 0.5 tiles near the
// folds, 45 cones, none folded, within 20% 0.935, p95 2.285 (with the post-process's 10% rule it
// took every cluster within 0.35 tiles: 42 cones, 0.926, 2.102; before the renormalised rounds
// 0.35 near the folds: 42, 0.934, 2.447). Bounds: no fold, the measured values with a margin.
TEST(TilingSharedModels, SpotWithShippedPebblesSettingsMergesItsNearestCones) {
  const auto spot = shared_spot();
  if (!spot) GTEST_SKIP() << "../shared/assets is absent (fresh clone): third-party models not available";
  const TileParametrization t = parametrize(*spot, test::with(0.30, 4, Alignment::Smooth), "spot-pebbles");
  std::printf("spot-pebbles     %6zu faces %3zu cones  within20 %.3f  aniso95 %.3f  folds %zu + %zu of no area\n", t.stats.faces,
              t.cones.size(), t.stats.scale_within_20, t.stats.anisotropy_95, t.stats.flipped_faces, t.stats.degenerate_faces);
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_EQ(t.stats.cone_index_sum_quarters, 4 * t.stats.euler_characteristic);
  EXPECT_EQ(t.stats.field_cones, 52u);
  EXPECT_EQ(t.stats.field_cones - t.cones.size(), 7u) << "pairs merged into half cones, three-cone clusters into quarter ones";
  EXPECT_DOUBLE_EQ(t.stats.cones_merged_within, 0.5);
  EXPECT_FALSE(t.stats.cones_merged_everywhere) << "the clusters near the folds suffice";
  EXPECT_EQ(t.stats.flipped_faces, 0u);     // 110 with the field's own cones
  EXPECT_EQ(t.stats.degenerate_faces, 0u);  // 4
  EXPECT_LE(t.stats.anisotropy_95, 2.30);
  EXPECT_GE(t.stats.scale_within_20, 0.93);
}

// The shared photographic materials on Spot at their own settings (materials/shared/crate.toml:
// 0.8 m, symmetry 2, up; ground054.toml: 1.0 m, symmetry 4, smooth): a tile about as large as
// the cow's body, so every horn, ear and hoof holds cones a fraction of a tile apart. With the
// field's own cones 88 and 547 triangles folded (measured 2026-12-25, the smooth field with its
// renormalised rounds: p95 5.27 and 14.07, within 20% 0.616 and 0.558); merged where they fold
// (docs/TILING.md, "Cones a fraction of a tile apart"), none: 32 and 9 cones, p95 4.52 and 3.57,
// within 20% 0.687 and 0.512; since the 12% rule (2026-12-25b) the crate's 36 cones (its up field
// refits them), 0.699 and 4.51. Bounds: no fold, what the merge's rule allows (p95 at most 1.12x
// the field's own, within 20% at most 0.05 below it). 5 s here, 95 s
// under AddressSanitizer: skipped there, where the same code runs in the pebbles' test above and
// in tiling_test.cpp's ConesAFractionOfATileApartAreMergedWhereTheyFold.
TEST(TilingSharedModels, SpotWithTheSharedCrateAndGroundAtTheirOwnTileSizesDoesNotFold) {
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
  GTEST_SKIP() << "95 s under AddressSanitizer; the cone merge runs under it in the pebbles' and genus2's tests";
#endif
#endif
  const auto spot = shared_spot();
  if (!spot) GTEST_SKIP() << "../shared/assets is absent (fresh clone): third-party models not available";
  const struct {
    const char* name;
    TilingOptions options;
    double max_anisotropy_95, min_scale_within_20;
  } cases[] = {{"spot-crate", test::with(0.8, 2, Alignment::Up), 1.12 * 5.27, 0.616},
               {"spot-ground054", test::with(1.0, 4, Alignment::Smooth), 1.12 * 14.07, 0.558 - 0.05}};
  for (const auto& c : cases) {
    const TileParametrization t = parametrize(*spot, c.options, c.name);
    std::printf("%-16s %6zu faces %3zu cones (the field's %zu)  within20 %.3f  aniso95 %.3f  folds %zu + %zu of no area\n", c.name,
                t.stats.faces, t.cones.size(), t.stats.field_cones, t.stats.scale_within_20, t.stats.anisotropy_95,
                t.stats.flipped_faces, t.stats.degenerate_faces);
    EXPECT_EQ(t.stats.defect_edges, 0u) << c.name;
    EXPECT_EQ(t.stats.flipped_faces + t.stats.degenerate_faces, 0u) << c.name;  // 88 and 547 with the field's own cones
    EXPECT_GT(t.stats.cones_merged_within, 0.0) << c.name;
    EXPECT_LE(t.stats.anisotropy_95, c.max_anisotropy_95) << c.name;
    EXPECT_GE(t.stats.scale_within_20, c.min_scale_within_20) << c.name;
  }
}

// Spot Loop-subdivided twice (93696 triangles: mesotile-bench tiling's Spot row) at 0.1 m tiles.
// The greedy rounding put three pairs of cones 0.18-0.30 tiles apart (10-15 faces) on one lattice
// point; the one-ring test of separate_cones (a triangle with two cones, a free vertex that sees
// two) does not reach that far, and the triangles between them collapse onto the point: 10
// flipped before 2026-12-24 (docs/TILING.md, "Cones kept apart"). Checked from the coordinates
// alone, as the post-process reads them: every pair of cones within a third of a tile of each
// other (3D), developed into one chart over the faces near the first one, on distinct points; no
// fold. With the one-ring test alone it fails: 10 flipped, and cones 9618 and 34894 on one point.
TEST(TilingSharedModels, SubdividedSpotKeepsConesFacesApartOnDistinctLatticePoints) {
  const auto spot = shared_spot();
  if (!spot) GTEST_SKIP() << "../shared/assets is absent (fresh clone): third-party models not available";
  const geometry::TriangleMesh mesh = geometry::subdivide(*spot, 2);
  TilingOptions o;
  o.tile_size = 0.1;
  const TileParametrization t = parametrize(mesh, o, "spot-loop2");
  std::printf("spot-loop2      %6zu faces %3zu cones  within20 %.3f  aniso95 %.3f  folds %zu (%zu of no area)  %.2f s\n", t.stats.faces,
              t.cones.size(), t.stats.scale_within_20, t.stats.anisotropy_95, t.stats.flipped_faces, t.stats.degenerate_faces,
              t.stats.seconds);
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_EQ(t.stats.cone_index_sum_quarters, 4 * t.stats.euler_characteristic);
  EXPECT_EQ(t.stats.flipped_faces, 0u);
  EXPECT_EQ(t.stats.degenerate_faces, 0u);
  EXPECT_GE(t.stats.scale_within_20, 0.975);  // 0.980 with the one-ring test alone, 0.982 now
  EXPECT_LE(t.stats.anisotropy_95, 1.36);     // 1.354 and 1.350

  const test::ConeStructure structure = test::cone_structure(mesh, t, 4);
  const auto& g = structure.g;  // (not a structured binding: clang 14 cannot capture one in a lambda)
  const auto& corners = structure.corners;
  const auto& cones = structure.cones;
  const auto& is_cone = structure.is_cone;
  const auto& st = structure.st;
  ASSERT_EQ(st.defect_edges, 0u);
  auto turn = [](int q, glm::dvec2 v) {  // by q quarter turns, counter-clockwise
    for (int i = 0; i < ((q % 4) + 4) % 4; ++i) v = glm::dvec2(-v.y, v.x);
    return v;
  };
  std::vector<std::vector<std::uint32_t>> vertex_faces(g.positions.size());
  for (std::size_t f = 0; f < g.faces.size(); ++f)
    if (!g.degenerate[f])
      for (int k = 0; k < 3; ++k) vertex_faces[g.faces[f][std::size_t(k)]].push_back(std::uint32_t(f));
  auto corner_of = [&](std::size_t f, std::uint32_t v) {
    for (int k = 0; k < 3; ++k)
      if (g.faces[f][std::size_t(k)] == v) return 3 * f + std::size_t(k);
    return std::size_t(-1);
  };
  const double reach = o.tile_size / 3.0;
  std::size_t checked = 0;
  // Per face reached: x in its coordinates is R(q) x + off in the chart of the cone's first face.
  std::vector<int> face_q(g.faces.size(), -1);
  std::vector<glm::dvec2> face_off(g.faces.size());
  for (std::uint32_t a : cones) {
    ASSERT_FALSE(vertex_faces[a].empty());
    const std::size_t f0 = vertex_faces[a][0];
    const glm::dvec2 at = corners[corner_of(f0, a)];
    std::vector<std::size_t> queue{f0};
    face_q[f0] = 0;
    face_off[f0] = glm::dvec2(0.0);
    std::vector<char> checked_cone(g.positions.size(), 0);
    for (std::size_t h = 0; h < queue.size(); ++h) {
      const std::size_t f = queue[h];
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t b = g.faces[f][std::size_t(k)];
        if (b != a && is_cone[b] && !checked_cone[b] && glm::length(g.positions[b] - g.positions[a]) <= reach) {
          checked_cone[b] = 1;
          ++checked;
          const glm::dvec2 there = turn(face_q[f], corners[3 * f + std::size_t(k)]) + face_off[f];
          EXPECT_GT(glm::length(there - at), 1e-6) << "cones " << a << " and " << b << " on one lattice point ("
                                                    << glm::length(g.positions[b] - g.positions[a]) / o.tile_size << " tiles apart)";
        }
        const std::int32_t e = g.face_edges[f][std::size_t(k)];
        if (e < 0 || !g.edges[std::size_t(e)].interior()) continue;
        const auto& ed = g.edges[std::size_t(e)];
        const std::size_t n = std::size_t(ed.f0) == f ? std::size_t(ed.f1) : std::size_t(ed.f0);
        if (g.degenerate[n] || face_q[n] >= 0) continue;
        const glm::dvec3 centroid = (g.positions[g.faces[n][0]] + g.positions[g.faces[n][1]] + g.positions[g.faces[n][2]]) / 3.0;
        if (glm::length(centroid - g.positions[a]) > reach) continue;
        // The shared vertex's corners: R(q_f) p + s_f and R(q_n) p + s_n, so x in n's coordinates is
        // R(q_f - q_n) (x - s_n) + s_f in f's.
        const std::size_t cf = corner_of(f, ed.a), cn = corner_of(n, ed.a);
        ASSERT_EQ(st.corner_node[cf], st.corner_node[cn]);
        const int d = int(st.corner_turn[cf]) - int(st.corner_turn[cn]);
        face_q[n] = ((face_q[f] + d) % 4 + 4) % 4;
        face_off[n] = turn(face_q[f], st.corner_shift[cf] - turn(d, st.corner_shift[cn])) + face_off[f];
        queue.push_back(n);
      }
    }
    for (std::size_t f : queue) face_q[f] = -1;
  }
  // The check saw pairs of cones within reach (else it could not fail).
  EXPECT_GE(checked, 10u);
  std::printf("spot-loop2: %zu pairs of cones within a third of a tile checked\n", checked);
}

TEST(TilingSharedModels, TorusKnotAlignedToCurvatureHasNoCones) {
  const auto knot = shared_mesh("models/torusknot.gltf");
  if (!knot) GTEST_SKIP() << "../shared/assets is absent (fresh clone): third-party models not available";
  TilingOptions o;
  o.tile_size = 3.0;
  o.align = Alignment::Curvature;
  const TileParametrization t = parametrize(*knot, o, "torusknot");
  EXPECT_TRUE(t.cones.empty());
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_EQ(t.stats.flipped_faces, 0u);
}

TEST(TilingGeneratedMeshes, EveryGeneratedMeshTilesSeamlessly) {
  const Expectation expectations[] = {
      // With the smooth scale (2026-12-21d): p95 uv_sphere 1.534 -> 1.462, torus 1.278 -> 1.276,
      // torus_knot 1.223 -> 1.192, genus2 1.281 -> 1.288 (within 20% 0.974 -> 0.965), rounded_box
      // 1.107 -> 1.102, capsule 1.846 -> 1.817; the gallery meshes and the pedestal unchanged.
      // The smooth field's renormalised rounds (2026-12-25): the capsule's cones off its poles
      // (within 20% 0.146 -> 0.989, p95 1.817 -> 1.223), torus p95 1.276 -> 1.238, genus2 within
      // 20% 0.965 -> 0.973 (p95 1.288 -> 1.280), torus_knot 1.192 -> 1.196; the rest unchanged.
      // The cube's start for smooth quarter-turn fields on closed genus-0 components (2026-12-25,
      // docs/TILING.md "Two starts for the smooth field"): the uv sphere's cones off its equator
      // (within 20% 0.979 -> 0.984, p95 1.462 -> 1.234); the capsule's cones at a cube's corners,
      // which need less conformal scale but stretch a little more (0.989 -> 0.991, p95 1.223 ->
      // 1.284); the other genus-0 meshes keep the field from the x axis.
      {"uv_sphere.glb", 0.1, 0.975, 1.25, 0},     {"torus.glb", 0.1, 0.99, 1.25, 0},
      {"torus_knot.glb", 0.1, 0.99, 1.21, 0},     {"genus2.glb", 0.1, 0.97, 1.30, 0},
      {"rounded_box.glb", 0.1, 0.99, 1.11, 0},    {"capsule.glb", 0.1, 0.98, 1.29, 0},
      {"gallery_floor.glb", 0.1, 0.99, 1.01, 0},  {"gallery_wall.glb", 0.1, 0.99, 1.03, 0},
      {"pedestal.glb", 0.1, 0.99, 1.10, 0},
  };
  for (const auto& asset : geometry::procedural_assets()) {
    const Expectation* e = nullptr;
    for (const auto& x : expectations)
      if (asset.file_name == x.name) e = &x;
    ASSERT_NE(e, nullptr) << asset.file_name << ": a generated mesh without an expectation here";
    check(asset.mesh, *e, true);
  }
}

// The smooth field's renormalised rounds (parametrization.cpp, solve_field_for_transport;
// docs/TILING.md, "The field's renormalised rounds"). On the generated capsule the smallest
// eigenvalues of the field's system are nearly equal, and inverse iteration alone put the eight
// cones within 0.06 of the poles (four at each, 0.09 apart): no tile size fits such a cap, and
// 14.6% of the area was within 20% of the tile size, anisotropy p95 1.817. Renormalised face by
// face for three rounds, the cones stand at 0.8 of the poles' height, 0.5 apart (measured
// 2026-12-25): 98.9%, p95 1.223. Bounds: cones at least 0.3 apart (3D), the scale and
// anisotropy targets; without the rounds every bound fails.
TEST(TilingGeneratedMeshes, RenormalisedFieldKeepsTheCapsulesConesApart) {
  const geometry::TriangleMesh capsule = generated_mesh("capsule.glb");
  const TileParametrization t = parametrize(capsule, test::with(0.1, 4, Alignment::Smooth), "capsule");
  double closest = 1e9;
  for (const Cone& a : t.cones)
    for (const Cone& b : t.cones)
      if (a.vertex < b.vertex) closest = std::min(closest, double(glm::length(a.position - b.position)));
  std::printf("capsule: %zu cones, closest pair %.3f apart, within20 %.3f, aniso95 %.3f\n", t.cones.size(), closest,
              t.stats.scale_within_20, t.stats.anisotropy_95);
  EXPECT_EQ(t.cones.size(), 8u);
  EXPECT_GE(closest, 0.3);
  EXPECT_GE(t.stats.scale_within_20, 0.95);
  EXPECT_LE(t.stats.anisotropy_95, 1.3);
  EXPECT_EQ(t.stats.flipped_faces + t.stats.degenerate_faces, 0u);
}

// tiling.refine (tiling_mesh; docs/TILING.md, "Coarse models") on the generated capsule at 0.1 m
// tiles (median edge 0.65 tiles): one level of midpoint subdivision, 4992 -> 19968 triangles of
// the same shape, takes the anisotropy p95 from 1.284 to 1.178 (within 20% 0.991 -> 0.992; measured
// 2026-12-25). Bounds: four times the triangles and the same bounding box, every transition a
// lattice symmetry, p95 at most 1.2 and at least 0.05 below the unrefined one's, the scale
// target, no fold; level 0 is the mesh itself.
TEST(TilingGeneratedMeshes, RefinementGivesACoarseModelsCoordinatesRoom) {
  const geometry::TriangleMesh capsule = generated_mesh("capsule.glb");
  TilingOptions o = test::with(0.1, 4, Alignment::Smooth);
  EXPECT_EQ(tiling_mesh(capsule, o).indices, capsule.indices);
  const TileParametrization coarse = parametrize(capsule, o, "capsule");
  o.refine = 1;
  const geometry::TriangleMesh fine_mesh = tiling_mesh(capsule, o);
  ASSERT_EQ(fine_mesh.triangle_count(), 4 * capsule.triangle_count());
  EXPECT_EQ(fine_mesh.bounds().min, capsule.bounds().min);
  EXPECT_EQ(fine_mesh.bounds().max, capsule.bounds().max);
  const TileParametrization fine = parametrize(fine_mesh, o, "capsule refined");
  std::printf("capsule: p95 %.3f -> %.3f refined, within20 %.3f -> %.3f, median edge %.2f tiles\n", coarse.stats.anisotropy_95,
              fine.stats.anisotropy_95, coarse.stats.scale_within_20, fine.stats.scale_within_20, median_edge_tiles(capsule, o));
  EXPECT_EQ(fine.stats.defect_edges, 0u);
  EXPECT_LE(fine.stats.anisotropy_95, 1.2);
  EXPECT_LE(fine.stats.anisotropy_95, coarse.stats.anisotropy_95 - 0.05);
  EXPECT_GE(fine.stats.scale_within_20, 0.95);
  EXPECT_EQ(fine.stats.flipped_faces + fine.stats.degenerate_faces, 0u);
  EXPECT_EQ(apply(fine_mesh, fine, 1.0).triangle_count(), fine_mesh.triangle_count());
}

// The same on Fox at 10-unit tiles, the table's row that misses both the scale and the anisotropy
// bound: 576 triangles for 51 cones, a median edge of 0.82 tiles. One level (2304 triangles): within
// 20% 0.878 -> 0.920, p95 2.276 -> 1.885; two (9216): 0.937 and 1.883 (measured 2026-12-25, "Coarse
// models"). Bounds: within 20% at least 0.91, p95 at most 1.95, no fold.
TEST(TilingSharedModels, RefinementLowersFoxsStretch) {
  const auto fox = shared_mesh("models/Fox.glb");
  if (!fox) GTEST_SKIP() << "../shared/assets is absent (fresh clone): third-party models not available";
  TilingOptions o = test::with(10.0, 4, Alignment::Smooth);
  o.refine = 1;
  const TileParametrization t = parametrize(tiling_mesh(*fox, o), o, "fox refined");
  std::printf("fox refined: %zu faces, %zu cones, within20 %.3f, aniso95 %.3f\n", t.stats.faces, t.cones.size(), t.stats.scale_within_20,
              t.stats.anisotropy_95);
  EXPECT_GE(t.stats.scale_within_20, 0.91);
  EXPECT_LE(t.stats.anisotropy_95, 1.95);
  EXPECT_EQ(t.stats.flipped_faces + t.stats.degenerate_faces, 0u);
  EXPECT_EQ(t.stats.defect_edges, 0u);
}

// tiling.refine = "auto", the materials' default (parametrize_refined; docs/TILING.md, "Coarse
// models: the level by measurement"). Measured 2026-12-25: the shared torus knot at 3 m tiles misses
// the anisotropy bound as it is (p95 1.398) and with one level (1.301), and meets it with two
// (1.243, 46080 triangles); Fox at 10 units gains with each level (within 20% 0.878, 0.920, 0.937;
// p95 2.276, 1.885, 1.883: the second kept for its +0.017 of area) and stops at kRefineAutoMax.
// Bounds: the level, the levels measured, the knot's p95 1.26 and Fox's 0.93 / 1.9 (the measured
// values' margins), and the chosen level's coordinates bit for bit those of the level given by
// number (the choice adds no other change).
TEST(TilingSharedModels, AutoRefinementRefinesCoarseModelsWhileItHelps) {
  const auto knot = shared_mesh("models/torusknot.gltf");
  const auto fox = shared_mesh("models/Fox.glb");
  if (!knot || !fox) GTEST_SKIP() << "../shared/assets is absent (fresh clone): third-party models not available";
  TilingOptions o = test::with(3.0, 4, Alignment::Smooth);
  o.refine = kRefineAuto;
  const RefinedTiling k = parametrize_refined(*knot, o, "knot", nullptr);
  std::printf("knot auto: %d levels, %zu faces, p95", k.tiling.options.refine, k.tiling.stats.faces);
  for (const TilingStats& m : k.tiling.refine_measured) std::printf(" %.3f", m.anisotropy_95);
  std::printf("\n");
  EXPECT_EQ(k.tiling.options.refine, 2);
  ASSERT_EQ(k.tiling.refine_measured.size(), 3u);
  EXPECT_GT(k.tiling.refine_measured[0].anisotropy_95, 1.3) << "level 0 misses: the reason to refine";
  EXPECT_EQ(k.mesh.triangle_count(), 16 * knot->triangle_count());
  EXPECT_LE(k.tiling.stats.anisotropy_95, 1.26);
  EXPECT_TRUE(meets_tiling_bounds(k.tiling.stats));
  TilingOptions two = o;
  two.refine = 2;
  const TileParametrization given = parametrize(tiling_mesh(*knot, two), two, "knot refined 2");
  EXPECT_EQ(given.corner_tiles, k.tiling.corner_tiles) << "auto's level 2 is refine = 2";

  o = test::with(10.0, 4, Alignment::Smooth);
  o.refine = kRefineAuto;
  const RefinedTiling f = parametrize_refined(*fox, o, "fox", nullptr);
  std::printf("fox auto: %d levels, within20 %.3f, p95 %.3f\n", f.tiling.options.refine, f.tiling.stats.scale_within_20,
              f.tiling.stats.anisotropy_95);
  EXPECT_EQ(f.tiling.options.refine, kRefineAutoMax);
  EXPECT_EQ(f.tiling.refine_measured.size(), std::size_t(kRefineAutoMax) + 1) << "no level past kRefineAutoMax is tried";
  EXPECT_GE(f.tiling.stats.scale_within_20, 0.93);
  EXPECT_LE(f.tiling.stats.anisotropy_95, 1.9);
  EXPECT_EQ(f.tiling.stats.flipped_faces + f.tiling.stats.degenerate_faces, 0u);
}

// Where refining does not help, auto keeps the model as it is. Measured 2026-12-25: Spot with the
// bricks of materials/model-look (0.15 m, symmetry 2, up) misses the scale bound (0.853 within
// 20%) and one level lowers it to 0.806: tried and refused. Spot at 0.8 m tiles (the crate's) has a
// median edge of 0.06 tiles, tiles larger than its features: not tried at all (a level there
// measured 129 folded triangles and 22 s). The geosphere at 2.5 m meets the bounds as it is: not
// tried. Bounds: the level and the count of levels measured, and the coordinates those of
// parametrize() on the mesh itself.
TEST(TilingSharedModels, AutoRefinementKeepsTheModelWhereRefiningDoesNotHelp) {
  const auto spot = shared_spot();
  const auto geosphere = shared_mesh("models/geosphere.gltf");
  if (!spot || !geosphere) GTEST_SKIP() << "../shared/assets is absent (fresh clone): third-party models not available";
  struct Case {
    const geometry::TriangleMesh* mesh;
    TilingOptions options;
    std::size_t measured;
  };
  for (Case c : {Case{&*spot, test::with(0.15, 2, Alignment::Up), 2}, Case{&*spot, test::with(0.8, 2, Alignment::Up), 1},
                 Case{&*geosphere, test::with(2.5, 4, Alignment::Smooth), 1}}) {
    SCOPED_TRACE(c.options.tile_size);
    const TilingOptions as_is = c.options;
    c.options.refine = kRefineAuto;
    const RefinedTiling r = parametrize_refined(*c.mesh, c.options, "auto", nullptr);
    EXPECT_EQ(r.tiling.options.refine, 0);
    EXPECT_EQ(r.tiling.refine_measured.size(), c.measured);
    EXPECT_EQ(r.mesh.indices, c.mesh->indices);
    EXPECT_EQ(r.tiling.corner_tiles, parametrize(*c.mesh, as_is, "as is").corner_tiles);
  }
}

// The smooth scale of the Poisson target (parametrization.cpp, ScaleSmoother; docs/TILING.md, "The
// smooth scale") on a mesh that needs no shared asset: the generated uv sphere, 8 cones at 0.1 m
// tiles. With a fixed tile size its target is far from integrable around the cones: anisotropy p95
// 1.534 with its cones on the equator (2026-12-21c); the scale, which may vary by -2% to +12% of
// the density, brought it to 1.462 at 0.979 of the area within 20% of the tile size (0.983
// before). With its cones at a cube's corners (2026-12-25, the field's start from the cube) p95 is
// 1.275 without the scale (0.990 within 20%) and 1.234 with it (0.984). Bounds: p95 1.255, between
// the two (fails without the scale), and the area within 20% no lower than 0.975 (the scale must
// not buy the anisotropy with the scale target: 0.95 is the bound, 0.975 what it keeps).
TEST(TilingScale, SmoothScaleLowersTheUvSpheresAnisotropyAndKeepsItsScale) {
  const geometry::ProceduralAsset* sphere = nullptr;
  const auto assets = geometry::procedural_assets();
  for (const auto& a : assets)
    if (a.file_name == "uv_sphere.glb") sphere = &a;
  ASSERT_NE(sphere, nullptr);
  TilingOptions o;
  o.tile_size = 0.1;
  const TileParametrization t = parametrize(sphere->mesh, o, "uv_sphere");
  std::printf("uv_sphere: within20 %.3f aniso95 %.3f median width %.4f m folds %zu\n", t.stats.scale_within_20,
              t.stats.anisotropy_95, t.stats.tile_width_median, t.stats.flipped_faces);
  EXPECT_LE(t.stats.anisotropy_95, 1.255);
  EXPECT_GE(t.stats.scale_within_20, 0.975);
  EXPECT_EQ(t.stats.flipped_faces, 0u);
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_EQ(t.cones.size(), 8u);
}
