// Engine-made tile coordinates (engine/tiling, docs/TILING.md) on meshes with known answers:
// a cube (8 cones of +1/4 at its corners, every face a flat grid), tori (no cones when aligned to
// their curvature), spheres (indices adding up to 2), open and multi-component meshes, broken
// input, the cache and the vertex stream the renderer draws.
#include <mesotile/core/error.h>
#include <mesotile/core/file.h>
#include <mesotile/geometry/procedural.h>
#include <mesotile/tiling/tiling.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <unistd.h>

using namespace mesotile;
using namespace mesotile::tiling;

namespace {

// A closed cube of edge `size` centred at the origin, 2 triangles per face, 8 shared vertices.
geometry::TriangleMesh cube(float size) {
  geometry::TriangleMesh m;
  const float h = size / 2;
  for (int i = 0; i < 8; ++i) m.positions.push_back({(i & 1) ? h : -h, (i & 2) ? h : -h, (i & 4) ? h : -h});
  // Counter-clockwise seen from outside.
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.indices.insert(m.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
  }
  for (const auto& p : m.positions) m.normals.push_back(glm::normalize(p));
  return m;
}

TilingOptions with(double tile_size, int symmetry, Alignment align) {
  TilingOptions o;
  o.tile_size = tile_size;
  o.symmetry = symmetry;
  o.align = align;
  return o;
}

// Tiling options the tests below use unless they say otherwise.
const TilingOptions kSquare = with(0.1, 4, Alignment::Smooth);

}  // namespace

TEST(Tiling, CubeHasEightQuarterConesAndExactGrids) {
  const auto m = cube(1.0f);
  const auto t = parametrize(m, with(0.25, 4, Alignment::Smooth), "cube");
  ASSERT_EQ(t.cones.size(), 8u);
  for (const Cone& c : t.cones) {
    EXPECT_EQ(c.index_quarters, 1);
    EXPECT_NEAR(std::abs(c.position.x), 0.5f, 1e-6f);
  }
  EXPECT_EQ(t.stats.cone_index_sum_quarters, 4 * t.stats.euler_characteristic);
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_EQ(t.stats.flipped_faces, 0u);
  // Every face is flat and every corner a cone: the solve is exact, 4 tiles per edge.
  EXPECT_DOUBLE_EQ(t.stats.scale_within_20, 1.0);
  EXPECT_NEAR(t.stats.anisotropy_95, 1.0, 1e-6);
  EXPECT_NEAR(t.stats.tile_width_median, 0.25, 1e-6);
  EXPECT_LT(t.stats.max_transition_error, 1e-5);
  EXPECT_GT(t.stats.rotation_seams, 0u);  // a cube cannot be combed: some seams turn the lattice
}

TEST(Tiling, TorusAlignedToCurvatureHasNoCones) {
  const auto m = geometry::make_torus(1.0f, 0.35f, 96, 48, 8, 3);
  const auto t = parametrize(m, with(0.1, 4, Alignment::Curvature), "torus");
  EXPECT_TRUE(t.cones.empty());
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_EQ(t.stats.flipped_faces, 0u);
  EXPECT_EQ(t.stats.rotation_seams, 0u);  // principal directions comb around both loops
  EXPECT_GT(t.stats.cut_edges, 0u);      // the two loops of a torus still need their translations
  // Ring and tube directions: the tube's circumference is fixed, the ring's varies from 0.65 to
  // 1.35 m of radius, so a cone-free tiling of this torus must stretch: that is the trade.
  EXPECT_GE(t.stats.scale_within_20, 0.8);
  EXPECT_LE(t.stats.anisotropy_95, 1.6);
}

TEST(Tiling, SphereConesAddUpToTheEulerCharacteristic) {
  const auto m = geometry::make_uv_sphere(1.0f, 64, 32);
  for (int n : {2, 4}) {
    const auto t = parametrize(m, with(0.1, n, Alignment::Smooth), "sphere");
    EXPECT_EQ(t.stats.cone_index_sum_quarters, 8) << "N = " << n;  // chi = 2, in quarter turns
    for (const Cone& c : t.cones) EXPECT_EQ(c.index_quarters % (4 / n), 0) << "N = " << n << ": an index that is not k/N";
    EXPECT_EQ(t.stats.defect_edges, 0u) << "N = " << n;
  }
  const auto t = parametrize(m, kSquare, "sphere");
  EXPECT_EQ(t.cones.size(), 8u);  // the smoothest 4-field on a sphere: a cube's corners
  EXPECT_GE(t.stats.scale_within_20, 0.95);
  EXPECT_EQ(t.stats.flipped_faces, 0u);
}

TEST(Tiling, MergedPoleSingularitiesAreSplit) {
  // A capsule's linear field concentrates the cap's whole index (+1) on the pole vertex, where a
  // seamless parametrization collapses; the split turns it into cones of +1/4.
  const auto m = geometry::make_capsule(0.3f, 0.8f, 48, 12, 16, 4);
  const auto t = parametrize(m, kSquare, "capsule");
  for (const Cone& c : t.cones) EXPECT_LT(c.index_quarters, 4);
  EXPECT_EQ(t.stats.cone_index_sum_quarters, 8);
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_EQ(t.stats.degenerate_faces, 0u);
}

TEST(Tiling, ConeSmoothingTradesConesForStretch) {
  // The genus-2 frame's smoothest field has cones at its many corners; spreading the curvature
  // over two tiles gathers them: fewer cones, the same index sum, still seamless.
  const auto m = geometry::make_genus2(3, 0.4f);
  TilingOptions sharp = kSquare, smoothed = kSquare;
  smoothed.cone_smoothing = 2.0;
  const auto a = parametrize(m, sharp, "genus2"), b = parametrize(m, smoothed, "genus2");
  EXPECT_LT(b.cones.size(), a.cones.size());
  EXPECT_EQ(b.stats.cone_index_sum_quarters, -8);  // chi = -2
  EXPECT_EQ(b.stats.defect_edges, 0u);
  // Whether the scale gains or loses depends on the model (here it gains: the corners' cones
  // sat a tile apart); docs/TILING.md has the trade on every shared model.
  std::printf("genus2: %zu cones, within20 %.3f; smoothed: %zu cones, within20 %.3f\n", a.cones.size(),
              a.stats.scale_within_20, b.cones.size(), b.stats.scale_within_20);
}

TEST(Tiling, UpAlignmentKeepsCoursesLevelOnWalls) {
  // An open cylinder (a round tower): tile x must run horizontally everywhere.
  const auto m = geometry::make_cylinder(1.0f, 2.0f, 64, 16, 4);
  const auto t = parametrize(m, with(0.1, 2, Alignment::Up), "tower");
  EXPECT_TRUE(t.cones.empty());
  EXPECT_EQ(t.stats.defect_edges, 0u);
  ASSERT_FALSE(t.warnings.empty());  // open surface: said so
  double worst = 0;
  for (std::size_t f = 0; f < m.triangle_count(); ++f) {
    const glm::vec3 p0 = m.positions[m.indices[3 * f]], p1 = m.positions[m.indices[3 * f + 1]], p2 = m.positions[m.indices[3 * f + 2]];
    const glm::vec2 t0 = t.corner_tiles[3 * f], t1 = t.corner_tiles[3 * f + 1], t2 = t.corner_tiles[3 * f + 2];
    // World direction of +tile x: solve [p1-p0 p2-p0] = X [t1-t0 t2-t0] for X's first column.
    const glm::mat2 tm(t1 - t0, t2 - t0);
    const glm::mat2 inv = glm::inverse(tm);
    const glm::vec3 dx = (p1 - p0) * inv[0][0] + (p2 - p0) * inv[0][1];
    worst = std::max(worst, double(std::abs(glm::normalize(dx).y)));
  }
  EXPECT_LT(worst, 0.05);  // sin of the worst tilt of a course
}

TEST(Tiling, OpenAndSeveralComponentsAreTiledWithWarnings) {
  auto m = geometry::make_uv_sphere(0.5f, 32, 16);
  auto other = geometry::make_torus(1.0f, 0.3f, 48, 24, 4, 2);
  const std::uint32_t base = std::uint32_t(m.positions.size());
  for (auto& p : other.positions) m.positions.push_back(p + glm::vec3(3, 0, 0));
  m.normals.insert(m.normals.end(), other.normals.begin(), other.normals.end());
  for (auto i : other.indices) m.indices.push_back(base + i);
  const auto t = parametrize(m, kSquare, "pair");
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_EQ(t.stats.cone_index_sum_quarters, 4 * t.stats.euler_characteristic);  // 2 + 0
  bool said = false;
  for (const auto& w : t.warnings) said |= w.find("2 separate components") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(Tiling, HolesAndPinchedVerticesTile) {
  // A torus with scattered triangles removed: holes, some of which share a vertex, so that two
  // fans of the open surface meet at one vertex (each fan gets its own root in the solve).
  auto m = geometry::make_torus(1.0f, 0.35f, 24, 12, 4, 2);
  std::vector<std::uint32_t> kept;
  for (std::size_t f = 0; f < m.triangle_count(); ++f)
    if (f % 7 != 3 && f % 13 != 5) kept.insert(kept.end(), m.indices.begin() + std::ptrdiff_t(3 * f), m.indices.begin() + std::ptrdiff_t(3 * f + 3));
  m.indices = kept;
  for (int n : {1, 2, 4}) {
    const auto t = parametrize(m, with(0.1, n, Alignment::Smooth), "holes");
    EXPECT_EQ(t.stats.defect_edges, 0u) << "N = " << n;
    for (const glm::vec2& c : t.corner_tiles) ASSERT_TRUE(std::isfinite(c.x) && std::isfinite(c.y));
  }
}

TEST(Tiling, RandomHolesNoiseAndOptionsNeverTripTheSolver) {
  // 60 meshes drawn with a fixed seed: procedural shapes of random resolution, jittered vertices,
  // random triangles removed (holes, pinches, islands), every symmetry, alignment and smoothing.
  // Each must tile without an assertion, an exception or a defect edge.
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<float> jitter(-1.0f, 1.0f);
  for (int i = 0; i < 60; ++i) {
    geometry::TriangleMesh m;
    switch (rng() % 4) {
      case 0: m = geometry::make_uv_sphere(1.0f, 8 + int(rng() % 24), 4 + int(rng() % 12)); break;
      case 1: m = geometry::make_torus(1.0f, 0.3f, 8 + int(rng() % 24), 4 + int(rng() % 12), 2, 1); break;
      case 2: m = geometry::make_capsule(0.3f, 0.5f, 8 + int(rng() % 16), 2 + int(rng() % 6), 2 + int(rng() % 4), 2); break;
      default: m = geometry::make_cylinder(0.5f, 1.0f, 6 + int(rng() % 20), 1 + int(rng() % 8), 2); break;
    }
    const float amount = float(rng() % 3) * 0.02f;
    for (auto& p : m.positions) p += amount * glm::vec3(jitter(rng), jitter(rng), jitter(rng));
    if (rng() % 5 != 0) {
      std::vector<std::uint32_t> kept;
      for (std::size_t f = 0; f < m.triangle_count(); ++f)
        if (rng() % 40 != 0) kept.insert(kept.end(), m.indices.begin() + std::ptrdiff_t(3 * f), m.indices.begin() + std::ptrdiff_t(3 * f + 3));
      m.indices = kept;
    }
    const int symmetries[3] = {1, 2, 4};
    TilingOptions o = with(0.05 + double(rng() % 10) * 0.05, symmetries[rng() % 3], Alignment(rng() % 3));
    o.cone_smoothing = double(rng() % 3) * 0.5;
    const auto t = parametrize(m, o, "random mesh " + std::to_string(i));
    EXPECT_EQ(t.stats.defect_edges, 0u) << "mesh " << i;
  }
}

TEST(Tiling, DegenerateTrianglesAreSkippedAndCovered) {
  auto m = cube(1.0f);
  m.indices.insert(m.indices.end(), {0, 1, 1});        // two corners on one vertex
  m.positions.push_back(glm::vec3(0.5f, -0.5f, -0.5f));  // a copy of vertex 1: welds onto it
  m.normals.push_back(glm::vec3(1, 0, 0));
  m.indices.insert(m.indices.end(), {1, 8, 0});
  const auto t = parametrize(m, with(0.25, 4, Alignment::Smooth), "cube+slivers");
  EXPECT_EQ(t.stats.faces, 12u);
  EXPECT_EQ(t.stats.defect_edges, 0u);
  ASSERT_FALSE(t.warnings.empty());
  EXPECT_NE(t.warnings.front().find("2 degenerate triangles"), std::string::npos);
  for (std::size_t c = 36; c < 42; ++c) EXPECT_TRUE(std::isfinite(t.corner_tiles[c].x));
}

TEST(Tiling, BadInputIsRefusedNamingTheElement) {
  auto m = cube(1.0f);
  // A third triangle on the edge between vertices 0 and 1 (a fin): non-manifold.
  m.positions.push_back(glm::vec3(0.0f, -1.5f, -0.5f));
  m.normals.push_back(glm::vec3(0, -1, 0));
  m.indices.insert(m.indices.end(), {0, 1, 8});
  try {
    parametrize(m, kSquare, "fin.glb");
    FAIL() << "a non-manifold edge was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::MeshInvalid);
    EXPECT_EQ(e.file(), "fin.glb");
    EXPECT_NE(e.message().find("non-manifold"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("(-0.5, -0.5, -0.5)"), std::string::npos) << e.message();
    EXPECT_NE(e.expected().find("tiling.mode = \"uv\""), std::string::npos);
  }
  geometry::TriangleMesh empty;
  EXPECT_THROW(parametrize(empty, kSquare, "empty"), Error);
  auto nan = cube(1.0f);
  nan.positions[3].y = std::nanf("");
  try {
    parametrize(nan, kSquare, "nan.glb");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("vertex 3"), std::string::npos);
  }
  for (int n : {0, 3, 6})
    EXPECT_THROW(parametrize(cube(1.0f), with(0.1, n, Alignment::Smooth), "cube"), Error) << n;
  EXPECT_THROW(parametrize(cube(1.0f), with(0.0, 4, Alignment::Smooth), "cube"), Error);
  auto flipped = cube(1.0f);
  std::swap(flipped.indices[1], flipped.indices[2]);  // one triangle wound the other way
  try {
    parametrize(flipped, kSquare, "flipped.glb");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("run the same way"), std::string::npos) << e.message();
  }
}

TEST(Tiling, MeasureFindsADefect) {
  const auto m = geometry::make_uv_sphere(1.0f, 32, 16);
  auto t = parametrize(m, kSquare, "sphere");
  ASSERT_EQ(measure(m, t.corner_tiles, kSquare).defect_edges, 0u);
  // Move one corner by a fifth of a tile: the edges of that corner's face to its neighbours
  // across which it is shared no longer agree up to a lattice symmetry.
  t.corner_tiles[300].x += 0.2f;
  const TilingStats s = measure(m, t.corner_tiles, kSquare);
  EXPECT_GE(s.defect_edges, 1u);
  EXPECT_LE(s.defect_edges, 2u);
  // A whole-tile shift of a whole face is a translation symmetry, not a defect... but only if
  // every corner moves: one corner alone is a defect.
  t.corner_tiles[300].x += 0.8f;
  EXPECT_GE(measure(m, t.corner_tiles, kSquare).defect_edges, 1u);
}

TEST(Tiling, IsDeterministic) {
  const auto m = geometry::make_torus_knot(2, 3, 1.0f, 0.4f, 0.25f, 256, 24, 3);
  const auto a = parametrize(m, kSquare, "knot"), b = parametrize(m, kSquare, "knot");
  ASSERT_EQ(a.corner_tiles.size(), b.corner_tiles.size());
  EXPECT_EQ(std::memcmp(a.corner_tiles.data(), b.corner_tiles.data(), a.corner_tiles.size() * sizeof(glm::vec2)), 0);
}

TEST(TilingCache, RoundTripsRebuildsDamagedFilesAndKeysOnOptions) {
  const fs::path dir = fs::temp_directory_path() / ("mesotile-tiling-cache-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto m = geometry::make_uv_sphere(1.0f, 32, 16);
  const auto first = parametrize_cached(m, kSquare, "sphere", dir);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].extension(), ".tiling");
  const auto again = parametrize_cached(m, kSquare, "sphere", dir);
  ASSERT_EQ(again.corner_tiles.size(), first.corner_tiles.size());
  EXPECT_EQ(std::memcmp(again.corner_tiles.data(), first.corner_tiles.data(), first.corner_tiles.size() * sizeof(glm::vec2)), 0);
  EXPECT_EQ(again.cones.size(), first.cones.size());
  EXPECT_EQ(again.stats.faces, first.stats.faces);
  // A truncated file is rebuilt (and rewritten whole), never half-read.
  fs::resize_file(files[0], fs::file_size(files[0]) / 2);
  const auto rebuilt = parametrize_cached(m, kSquare, "sphere", dir);
  EXPECT_EQ(std::memcmp(rebuilt.corner_tiles.data(), first.corner_tiles.data(), first.corner_tiles.size() * sizeof(glm::vec2)), 0);
  EXPECT_EQ(read_binary_file(files[0]).size() * 2 / 2, fs::file_size(files[0]));
  EXPECT_GT(fs::file_size(files[0]), first.corner_tiles.size() * sizeof(glm::vec2));
  // Other options: another key, another file.
  parametrize_cached(m, with(0.2, 4, Alignment::Smooth), "sphere", dir);
  std::size_t count = 0;
  for (const auto& e : fs::directory_iterator(dir)) count += e.path().extension() == ".tiling";
  EXPECT_EQ(count, 2u);
  fs::remove_all(dir);
}

TEST(TilingApply, GivesTheRendererTileCoordinatesAndMatchingFrames) {
  const auto m = geometry::make_uv_sphere(1.0f, 48, 24);
  const auto t = parametrize(m, kSquare, "sphere");
  const double repeat = 2.0;
  const auto out = apply(m, t, repeat);
  EXPECT_GE(out.vertex_count(), m.vertex_count() / 2);  // welded where the mesh split only for its UVs
  ASSERT_EQ(out.triangle_count(), m.triangle_count());
  for (std::size_t c = 0; c < out.indices.size(); ++c) {
    const glm::vec2 tile = out.uvs[out.indices[c]] * float(repeat);
    EXPECT_NEAR(tile.x, t.corner_tiles[c].x, 1e-4f);
    EXPECT_NEAR(tile.y, -t.corner_tiles[c].y, 1e-4f);
  }
  // One handedness everywhere (no mirrored chart), and the tile scale the renderer reads is the
  // local tile width in metres (DESIGN 6): tile_scales / repeat ~ tile_size.
  std::size_t mirrored = 0;
  std::vector<float> widths;
  for (std::size_t v = 0; v < out.vertex_count(); ++v) {
    mirrored += out.tangents[v].w < 0;
    widths.push_back(out.tile_scales[v] / float(repeat));
  }
  EXPECT_EQ(mirrored, 0u);
  std::nth_element(widths.begin(), widths.begin() + std::ptrdiff_t(widths.size() / 2), widths.end());
  EXPECT_NEAR(widths[widths.size() / 2], 0.1f, 0.015f);  // per-vertex means over fans: within 15%
}

TEST(TilingNames, ParseAndPrint) {
  EXPECT_EQ(parse_tiling_mode("auto"), TilingMode::Auto);
  EXPECT_EQ(parse_tiling_mode("uv"), TilingMode::Uv);
  EXPECT_FALSE(parse_tiling_mode("UV"));
  for (Alignment a : {Alignment::Smooth, Alignment::Curvature, Alignment::Up}) EXPECT_EQ(parse_alignment(alignment_name(a)), a);
  EXPECT_FALSE(parse_alignment("level"));
}
