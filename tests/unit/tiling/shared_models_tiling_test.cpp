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
#include <mesotile/scene/gltf.h>
#include <mesotile/tiling/tiling.h>

#include <gtest/gtest.h>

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
      // ClearcoatWicker 1.269 -> 1.247; docs/TILING.md, "The smooth scale".
      {"models/spot/spot_triangulated.gltf", {"spot", 0.1, 0.975, 1.46, 0}},
      {"models/geosphere.gltf", {"geosphere", 2.5, 0.97, 1.30, 0}},
      {"models/torusknot.gltf", {"torusknot", 3.0, 0.98, 1.41, 0}},
      {"models/ClearcoatWicker.glb", {"wicker", 0.06, 0.98, 1.26, 0}},
      // Fox: 6 folds to 5 when the post-process began to unfold cluster by cluster (2026-12-21c; within
      // 20% 0.903 -> 0.902, anisotropy p95 2.983 -> 2.994), 5 to 4 with the smooth scale (2026-12-21d;
      // within 20% 0.902 -> 0.879, p95 2.994 -> 2.621): docs/TILING.md.
      {"models/Fox.glb", {"fox", 10.0, 0.875, 3.0, 4}  /* 576 triangles for 55 cones, cones on one lattice point: docs/TILING.md */},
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
// 1 flipped, p95 2.473, within 20% 0.811. Bounds: the folds as measured; p95 the rule's own limit
// (1.1 x 2.27 = 2.497), rounded up; within 20% 0.005 below the measured value.
TEST(TilingSharedModels, SpotWithShippedBricksSettingsUnfoldsClusterByCluster) {
  const auto dir = paths::shared_asset_dir();
  if (!dir) GTEST_SKIP() << "../shared/assets is absent (fresh clone): third-party models not available";
  scene::GltfOptions go;
  go.load_images = false;
  go.surface.warn = false;
  const scene::Scene s = scene::load_gltf(*dir / "models/spot/spot_triangulated.gltf", go);
  TilingOptions o;
  o.tile_size = 0.30;
  o.symmetry = 2;
  o.align = Alignment::Up;
  const TileParametrization t = parametrize(s.meshes.at(0).mesh, o, "spot-bricks");
  std::printf("spot-bricks      %6zu faces %3zu cones  within20 %.3f  aniso95 %.3f  folds %zu\n", t.stats.faces, t.cones.size(),
              t.stats.scale_within_20, t.stats.anisotropy_95, t.stats.flipped_faces);
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_EQ(t.stats.cone_index_sum_quarters, 4 * t.stats.euler_characteristic);
  EXPECT_LE(t.stats.flipped_faces, 1u);  // 28 with the whole-map rule alone (and without the smooth scale)
  EXPECT_LE(t.stats.anisotropy_95, 2.50);
  EXPECT_GE(t.stats.scale_within_20, 0.806);
}

TEST(TilingSharedModels, TorusKnotAlignedToCurvatureHasNoCones) {
  const auto dir = paths::shared_asset_dir();
  if (!dir) GTEST_SKIP() << "../shared/assets is absent (fresh clone): third-party models not available";
  scene::GltfOptions go;
  go.load_images = false;
  go.surface.warn = false;
  const scene::Scene s = scene::load_gltf(*dir / "models/torusknot.gltf", go);
  TilingOptions o;
  o.tile_size = 3.0;
  o.align = Alignment::Curvature;
  const TileParametrization t = parametrize(s.meshes.at(0).mesh, o, "torusknot");
  EXPECT_TRUE(t.cones.empty());
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_EQ(t.stats.flipped_faces, 0u);
}

TEST(TilingGeneratedMeshes, EveryGeneratedMeshTilesSeamlessly) {
  const Expectation expectations[] = {
      // With the smooth scale (2026-12-21d): p95 uv_sphere 1.534 -> 1.462, torus 1.278 -> 1.276,
      // torus_knot 1.223 -> 1.192, genus2 1.281 -> 1.288 (within 20% 0.974 -> 0.965), rounded_box
      // 1.107 -> 1.102, capsule 1.846 -> 1.817; the gallery meshes and the pedestal unchanged.
      {"uv_sphere.glb", 0.1, 0.975, 1.48, 0},     {"torus.glb", 0.1, 0.99, 1.29, 0},
      {"torus_knot.glb", 0.1, 0.99, 1.21, 0},     {"genus2.glb", 0.1, 0.96, 1.30, 0},
      {"rounded_box.glb", 0.1, 0.99, 1.11, 0},    {"capsule.glb", 0.1, 0.14, 1.83, 0},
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

// The smooth scale of the Poisson target (parametrization.cpp, ScaleSmoother; docs/TILING.md, "The
// smooth scale") on a mesh that needs no shared asset: the generated uv sphere, 8 cones at 0.1 m
// tiles. With a fixed tile size its target is far from integrable around the cones: anisotropy p95
// 1.534 (2026-12-21c); the scale, which may vary by -2% to +12% of the density, brings it to 1.462
// at 0.979 of the area within 20% of the tile size (0.983 before). Bounds: p95 1.48, between the two
// (fails without the scale), and the area within 20% no lower than 0.975 (the scale must not buy
// the anisotropy with the scale target: 0.95 is the bound, 0.975 what it keeps here).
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
  EXPECT_LE(t.stats.anisotropy_95, 1.48);
  EXPECT_GE(t.stats.scale_within_20, 0.975);
  EXPECT_EQ(t.stats.flipped_faces, 0u);
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_EQ(t.cones.size(), 8u);
}
