// Hard edges (TilingOptions::hard_edges, docs/TILING.md "Hard edges"): a model that splits its
// normals along an edge and turns there by at least kCreaseDegrees, as a box does, gets its
// pattern started again on each side when the tile cannot turn by a quarter (symmetry 1, 2).
// Known answers: on a hard-edged box every face is a flat square, so each face's coordinates must
// be an exact similarity at the tile size, courses level on the walls under align = "up".
#include <mesotile/core/error.h>
#include <mesotile/core/paths.h>
#include <mesotile/geometry/procedural.h>
#include <mesotile/scene/gltf.h>
#include <mesotile/tiling/tiling.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace mesotile;
using namespace mesotile::tiling;

namespace {

// A closed unit cube as a modeller exports it: 4 vertices per face carrying the face's normal
// (24 vertices, the edges hard), 2 triangles per face, counter-clockwise seen from outside.
geometry::TriangleMesh hard_cube(float size) {
  geometry::TriangleMesh m;
  const float h = size / 2;
  const glm::vec3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const glm::vec3& n : normals) {
    // Two axes in the face with u x v = n, so the quad runs counter-clockwise seen from outside.
    const glm::vec3 u = std::abs(n.y) > 0.5f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    const glm::vec3 v = glm::cross(n, u);
    const auto base = std::uint32_t(m.positions.size());
    for (const glm::vec2 q : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
      m.positions.push_back(h * (n + q.x * u + q.y * v));
      m.normals.push_back(n);
    }
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  return m;
}

TilingOptions bricks(HardEdges hard_edges) {
  TilingOptions o;
  o.tile_size = 0.25;
  o.symmetry = 2;
  o.align = Alignment::Up;
  o.hard_edges = hard_edges;
  return o;
}

// The gradient of tile coordinate `axis` over triangle f (tiles per metre, in world space).
glm::dvec3 gradient(const geometry::TriangleMesh& m, const TileParametrization& t, std::size_t f, int axis) {
  const glm::dvec3 p0(m.positions[m.indices[3 * f]]), p1(m.positions[m.indices[3 * f + 1]]), p2(m.positions[m.indices[3 * f + 2]]);
  const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0, n = glm::cross(e1, e2);
  const double s0 = t.corner_tiles[3 * f][axis], s1 = t.corner_tiles[3 * f + 1][axis], s2 = t.corner_tiles[3 * f + 2][axis];
  // grad s = ((s1 - s0) (e2 x n) + (s2 - s0) (n x e1)) / |n|^2.
  return ((s1 - s0) * glm::cross(e2, n) + (s2 - s0) * glm::cross(n, e1)) / glm::dot(n, n);
}

}  // namespace

TEST(TilingHardEdges, BricksOnAHardEdgedBoxAreExactOnEveryFaceWithLevelCourses) {
  const geometry::TriangleMesh m = hard_cube(1.0f);
  const TileParametrization t = parametrize(m, bricks(HardEdges::Auto), "box");
  const TilingStats& s = t.stats;
  EXPECT_EQ(s.crease_edges, 12u) << "the cube's 12 edges; its 6 face diagonals are flat";
  EXPECT_EQ(t.cones.size(), 0u) << "each face is a flat disk: nothing turns inside it";
  EXPECT_EQ(s.defect_edges, 0u);
  EXPECT_EQ(s.flipped_faces, 0u);
  EXPECT_NEAR(s.scale_within_20, 1.0, 1e-9);
  EXPECT_NEAR(s.anisotropy_95, 1.0, 1e-4);
  EXPECT_NEAR(s.tile_width_median, 0.25, 1e-4);
  EXPECT_TRUE(t.warnings.empty()) << t.warnings.front();
  for (std::size_t f = 0; f < m.triangle_count(); ++f) {
    const glm::dvec3 n(m.normals[m.indices[3 * f]]);
    const glm::dvec3 gx = gradient(m, t, f, 0), gy = gradient(m, t, f, 1);
    SCOPED_TRACE(f);
    // A similarity at 4 tiles per metre: both gradients that long, at right angles, in the face.
    EXPECT_NEAR(glm::length(gx), 4.0, 1e-3);
    EXPECT_NEAR(glm::length(gy), 4.0, 1e-3);
    EXPECT_NEAR(glm::dot(gx, gy), 0.0, 1e-3);
    if (std::abs(n.y) < 0.5) {  // a wall: tile y runs along world up, so courses (tile x) are level
      EXPECT_NEAR(std::abs(gy.y), 4.0, 1e-3);
      EXPECT_NEAR(gx.y, 0.0, 1e-3);
    }
  }
}

TEST(TilingHardEdges, ContinuingAcrossThemKeepsPoincareHopfAndTheTieBetweenFacesDoesNotTrip) {
  const geometry::TriangleMesh m = hard_cube(1.0f);
  for (Alignment align : {Alignment::Up, Alignment::Smooth}) {
    SCOPED_TRACE(alignment_name(align));
    TilingOptions o = bricks(HardEdges::Continue);
    o.align = align;
    // Smooth: the start field meets the cube's edges at exactly 90 degrees, half a period of a
    // symmetry-2 field: the combing once kept a period jump on a tree edge there (an assertion).
    const TileParametrization t = parametrize(m, o, "box");
    EXPECT_EQ(t.stats.crease_edges, 0u);
    EXPECT_EQ(t.stats.defect_edges, 0u);
    EXPECT_EQ(t.stats.cone_index_sum_quarters, 4 * t.stats.euler_characteristic);
    for (const Cone& c : t.cones) EXPECT_EQ(c.index_quarters % 2, 0) << "symmetry 2: cones of half turns";
  }
}

TEST(TilingHardEdges, OnlySplitNormalsAtASharpTurnCount) {
  // Symmetry 4 (auto continues): the cube's 8 quarter cones, no cut.
  TilingOptions square = bricks(HardEdges::Auto);
  square.symmetry = 4;
  const TileParametrization q = parametrize(hard_cube(1.0f), square, "box");
  EXPECT_EQ(q.stats.crease_edges, 0u);
  EXPECT_EQ(q.cones.size(), 8u);
  // The same box with shared, smoothed normals: no hard edge, whatever is asked.
  geometry::TriangleMesh smooth = hard_cube(1.0f);
  for (std::size_t v = 0; v < smooth.positions.size(); ++v) smooth.normals[v] = glm::normalize(smooth.positions[v]);
  EXPECT_EQ(parametrize(smooth, bricks(HardEdges::Cut), "smooth box").stats.crease_edges, 0u);
  // A flat-shaded sphere splits every normal, but its faces turn by under kCreaseDegrees: it is
  // one smooth surface to the tiling, not 960 pieces.
  const geometry::TriangleMesh sphere = geometry::make_uv_sphere(1.0f, 32, 16);
  geometry::TriangleMesh flat;
  for (std::size_t f = 0; f < sphere.triangle_count(); ++f) {
    const glm::vec3 a = sphere.positions[sphere.indices[3 * f]], b = sphere.positions[sphere.indices[3 * f + 1]],
                    c = sphere.positions[sphere.indices[3 * f + 2]];
    const glm::vec3 cr = glm::cross(b - a, c - a);
    if (glm::length(cr) < 1e-9f) continue;  // the poles' collapsed triangles
    const glm::vec3 n = glm::normalize(cr);
    for (const glm::vec3& p : {a, b, c}) {
      flat.indices.push_back(std::uint32_t(flat.positions.size()));
      flat.positions.push_back(p);
      flat.normals.push_back(n);
    }
  }
  TilingOptions o = bricks(HardEdges::Cut);
  o.tile_size = 0.3;
  const TileParametrization s = parametrize(flat, o, "flat-shaded sphere");
  EXPECT_EQ(s.stats.crease_edges, 0u);
  EXPECT_EQ(s.stats.cone_index_sum_quarters, 4 * s.stats.euler_characteristic);
}

TEST(TilingHardEdges, MeasureJudgesContinuityOverTheSameEdges) {
  // measure() with the options that cut must not count the cut edges as defects, and with the
  // options that continue it must: the pattern really does start again there.
  const geometry::TriangleMesh m = hard_cube(1.0f);
  const TileParametrization t = parametrize(m, bricks(HardEdges::Cut), "box");
  EXPECT_EQ(measure(m, t.corner_tiles, bricks(HardEdges::Cut)).defect_edges, 0u);
  EXPECT_GT(measure(m, t.corner_tiles, bricks(HardEdges::Continue)).defect_edges, 0u);
}

TEST(TilingHardEdges, TheSharedBoxWithBricksIsExactOnEveryFace) {
  // Khronos' Box.glb as materials/bricks.toml tiles it (symmetry 2, align up), at the tile size
  // docs/TILING.md shows it with. Before hard edges were cut: 33% of the area within 20% of the
  // tile size, anisotropy p95 3.4, courses running diagonally across the faces.
  const auto dir = paths::shared_asset_dir();
  if (!dir) GTEST_SKIP() << "../shared/assets is absent (fresh clone): third-party models not available";
  scene::GltfOptions go;
  go.load_images = false;
  go.surface.warn = false;
  const scene::Scene s = scene::load_gltf(*dir / "models/Box.glb", go);
  ASSERT_EQ(s.meshes.size(), 1u);
  const TileParametrization t = parametrize(s.meshes[0].mesh, bricks(HardEdges::Auto), "Box.glb");
  EXPECT_EQ(t.stats.crease_edges, 12u);
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_EQ(t.stats.flipped_faces, 0u);
  EXPECT_NEAR(t.stats.scale_within_20, 1.0, 1e-9);
  EXPECT_NEAR(t.stats.anisotropy_95, 1.0, 1e-4);
  EXPECT_TRUE(t.warnings.empty()) << t.warnings.front();
}
