// Engine-made tile coordinates (engine/tiling, docs/TILING.md) on meshes with known answers:
// a cube (8 cones of +1/4 at its corners, every face a flat grid), tori (no cones when aligned to
// their curvature), spheres (indices adding up to 2), open and multi-component meshes, broken
// input, the cache and the vertex stream the renderer draws.
#include <mesotile/core/error.h>
#include <mesotile/core/file.h>
#include <mesotile/geometry/procedural.h>
#include <mesotile/tiling/tiling.h>

#include "injective.h"
#include "cone_structure.h"
#include "tiling_options.h"
#include "surface_graph.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <thread>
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

using test::with;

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

// The smooth quarter-turn field's second start, the world's cube (parametrization.cpp,
// solve_field_for_transport; docs/TILING.md, "Two starts for the smooth field"). A uv sphere is
// symmetric about its axis, and its field's smallest eigenvector is the regular octagon of eight
// cones on the equator (45 degrees apart), from any start that iterates: the caps are two flat
// squares, anisotropy p95 1.44-1.55 on these spheres (1.462 on the generated 64 x 32 until
// 2026-12-25). The cube's field starts with its cones at a cube's corners (70.5 degrees apart, 53
// to 68 after its round), and is kept where it needs less conformal scale: p95 1.22-1.34. Bounds, on the spheres a modelling
// tool makes (Blender's default is 32 x 16), upright and turned by an odd rotation: no two cones
// nearer than 50 degrees, the scale target, no fold, and p95 at most 1.3 from 48
// segments (1.35 at 32, where a triangle is two tiles wide and the cones' one-rings stretch).
TEST(Tiling, UvSpheresSmoothFieldKeepsItsConesApart) {
  const glm::mat4 turned = glm::rotate(glm::mat4(1.0f), glm::radians(37.0f), glm::normalize(glm::vec3(1, 2, 3)));
  for (const auto& [segments, rings] : {std::pair{32, 16}, {48, 24}, {64, 32}, {96, 48}}) {
    for (const bool turn : {false, true}) {
      auto m = geometry::make_uv_sphere(1.0f, segments, rings);
      if (turn) m.transform(turned);
      const auto t = parametrize(m, with(0.1, 4, Alignment::Smooth), "sphere");
      double closest = 180;
      for (const Cone& a : t.cones)
        for (const Cone& b : t.cones)
          if (a.vertex < b.vertex)
            closest = std::min(closest, glm::degrees(std::acos(std::clamp(double(glm::dot(glm::normalize(a.position), glm::normalize(b.position))), -1.0, 1.0))));
      const std::string what = std::to_string(segments) + " x " + std::to_string(rings) + (turn ? ", turned" : "");
      std::printf("uv sphere %s: %zu cones, the closest two %.1f degrees apart, within20 %.3f, aniso95 %.3f\n", what.c_str(),
                  t.cones.size(), closest, t.stats.scale_within_20, t.stats.anisotropy_95);
      EXPECT_EQ(t.cones.size(), 8u) << what;
      EXPECT_GE(closest, 50.0) << what;
      EXPECT_GE(t.stats.scale_within_20, 0.95) << what;
      EXPECT_LE(t.stats.anisotropy_95, segments < 48 ? 1.35 : 1.3) << what;
      EXPECT_EQ(t.stats.flipped_faces + t.stats.degenerate_faces, 0u) << what;
    }
  }
}

// The same trap for half-turn tiles (symmetry 2, smooth) and its second start, the regular
// tetrahedron's parallel line field, at alternate corners of the world's cube or at the other four
// (parametrization.cpp, tetrahedron_line_field; docs/TILING.md, "Two starts for the smooth
// field"). From the x axis alone the four half cones of a uv sphere end on a great circle, a
// square (on the generated 64 x 32: 79% of the area within 20% of the tile size, anisotropy p95
// 1.77, measured 2026-12-25); from a tetrahedron they keep near its corners (0.97, 1.56).
// Measured on the spheres of the test above: the tetrahedron spanned by the four cones'
// directions 0.85-0.97 of the regular one's volume (a great circle's square: 0), within 20% 0.91
// to 0.97, p95 1.54-1.78. Bounds: four cones, at least 0.8 of the regular volume, within 20% at
// least 0.9, p95 at most 1.8, no fold; the generated capsule (four half cones within 0.07 of its
// axis, 15% of its area within 20%) at least 0.95 within 20%.
TEST(Tiling, HalfTurnSmoothFieldPutsASpheresFourConesAtATetrahedron) {
  const glm::mat4 turned = glm::rotate(glm::mat4(1.0f), glm::radians(37.0f), glm::normalize(glm::vec3(1, 2, 3)));
  const double regular = 8.0 / (9.0 * std::sqrt(3.0));  // the volume of the regular tetrahedron in the unit sphere
  for (const auto& [segments, rings] : {std::pair{32, 16}, {48, 24}, {64, 32}, {96, 48}}) {
    for (const bool turn : {false, true}) {
      auto m = geometry::make_uv_sphere(1.0f, segments, rings);
      if (turn) m.transform(turned);
      const auto t = parametrize(m, with(0.1, 2, Alignment::Smooth), "sphere");
      const std::string what = std::to_string(segments) + " x " + std::to_string(rings) + (turn ? ", turned" : "");
      ASSERT_EQ(t.cones.size(), 4u) << what;
      std::array<glm::dvec3, 4> d;
      for (std::size_t i = 0; i < 4; ++i) d[i] = glm::normalize(glm::dvec3(t.cones[i].position));
      const double volume = std::abs(glm::dot(d[1] - d[0], glm::cross(d[2] - d[0], d[3] - d[0]))) / 6.0;
      std::printf("uv sphere %s, symmetry 2: the cones' tetrahedron %.2f of the regular one, within20 %.3f, aniso95 %.3f\n", what.c_str(),
                  volume / regular, t.stats.scale_within_20, t.stats.anisotropy_95);
      EXPECT_GE(volume / regular, 0.8) << what;
      EXPECT_GE(t.stats.scale_within_20, 0.9) << what;
      EXPECT_LE(t.stats.anisotropy_95, 1.8) << what;
      EXPECT_EQ(t.stats.flipped_faces + t.stats.degenerate_faces, 0u) << what;
    }
  }
  const auto capsule = geometry::make_capsule(0.3f, 0.8f, 48, 12, 16, 4);
  const auto c = parametrize(capsule, with(0.1, 2, Alignment::Smooth), "capsule");
  std::printf("capsule, symmetry 2: %zu cones, within20 %.3f, aniso95 %.3f\n", c.cones.size(), c.stats.scale_within_20,
              c.stats.anisotropy_95);
  EXPECT_EQ(c.cones.size(), 4u);
  EXPECT_GE(c.stats.scale_within_20, 0.95);
  EXPECT_EQ(c.stats.flipped_faces + c.stats.degenerate_faces, 0u);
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

// The two rules of tiling.refine = "auto" (tiling.h), on stats made by hand: the bounds, and when
// a finer level counts as better (fewer folds; or p95 3% lower; or 0.01 more area within 20% at a p95
// at most 1% higher; never more folds or 0.005 less area).
TEST(TilingRefineAuto, BoundsAndTheRuleForABetterLevel) {
  TilingStats good;
  good.scale_within_20 = 0.95;
  good.anisotropy_95 = 1.3;
  EXPECT_TRUE(meets_tiling_bounds(good));
  TilingStats s = good;
  s.scale_within_20 = 0.949;
  EXPECT_FALSE(meets_tiling_bounds(s));
  s = good;
  s.anisotropy_95 = 1.301;
  EXPECT_FALSE(meets_tiling_bounds(s));
  s = good;
  s.degenerate_faces = 1;
  EXPECT_FALSE(meets_tiling_bounds(s));

  TilingStats coarse;
  coarse.scale_within_20 = 0.90;
  coarse.anisotropy_95 = 2.0;
  coarse.flipped_faces = 4;
  const auto finer = [&](double w20, double p95, std::size_t folds) {
    TilingStats f;
    f.scale_within_20 = w20;
    f.anisotropy_95 = p95;
    f.flipped_faces = folds;
    return refinement_helps(coarse, f);
  };
  EXPECT_TRUE(finer(0.90, 2.5, 3)) << "fewer folds";
  EXPECT_FALSE(finer(0.99, 1.0, 5)) << "more folds";
  EXPECT_TRUE(finer(0.90, 1.94, 4)) << "p95 3% lower";
  EXPECT_FALSE(finer(0.90, 1.95, 4)) << "p95 2.5% lower";
  EXPECT_TRUE(finer(0.91, 2.02, 4)) << "+0.01 within 20% at p95 +1%";
  EXPECT_FALSE(finer(0.91, 2.03, 4)) << "+0.01 within 20% at p95 +1.5%";
  EXPECT_FALSE(finer(0.894, 1.5, 4)) << "0.006 less area within 20%";
  EXPECT_TRUE(finer(0.896, 1.5, 4)) << "0.004 less, p95 25% lower";
}

TEST(TilingNames, ParseAndPrint) {
  EXPECT_EQ(parse_tiling_mode("auto"), TilingMode::Auto);
  EXPECT_EQ(parse_tiling_mode("uv"), TilingMode::Uv);
  EXPECT_FALSE(parse_tiling_mode("UV"));
  for (Alignment a : {Alignment::Smooth, Alignment::Curvature, Alignment::Up}) EXPECT_EQ(parse_alignment(alignment_name(a)), a);
  EXPECT_FALSE(parse_alignment("level"));
}

namespace {

glm::dvec2 quarter(int q, glm::dvec2 v) {
  for (int i = 0; i < ((q % 4) + 4) % 4; ++i) v = glm::dvec2(-v.y, v.x);
  return v;
}

double determinant(const detail::FaceFrame& fr, glm::dvec2 t0, glm::dvec2 t1, glm::dvec2 t2) {
  const glm::dmat2 q(fr.corners[1] - fr.corners[0], fr.corners[2] - fr.corners[0]);
  return glm::determinant(glm::dmat2(t1 - t0, t2 - t0) * glm::inverse(q));
}

// Per interior edge: the lattice symmetry (q, m) from f0's corners to f1's, and its residual.
struct EdgeTransition {
  int q = 0;
  glm::dvec2 m{0.0};
  double residual = 0;
};
std::vector<EdgeTransition> transitions(const detail::SurfaceGraph& g, const std::vector<glm::dvec2>& t) {
  std::vector<EdgeTransition> out(g.edges.size());
  for (std::size_t e = 0; e < g.edges.size(); ++e) {
    const auto& ed = g.edges[e];
    if (!ed.interior()) continue;
    const std::size_t f0 = std::size_t(ed.f0), f1 = std::size_t(ed.f1);
    const glm::dvec2 a0 = t[3 * f0 + std::size_t(ed.c0)], b0 = t[3 * f0 + std::size_t((ed.c0 + 1) % 3)];
    const glm::dvec2 b1 = t[3 * f1 + std::size_t(ed.c1)], a1 = t[3 * f1 + std::size_t((ed.c1 + 1) % 3)];
    out[e].residual = 1e300;
    for (int q = 0; q < 4; ++q) {
      const glm::dvec2 m = glm::round(a1 - quarter(q, a0));
      const glm::dvec2 ea = a1 - quarter(q, a0) - m, eb = b1 - quarter(q, b0) - m;
      const double r = std::max({std::abs(ea.x), std::abs(ea.y), std::abs(eb.x), std::abs(eb.y)});
      if (r < out[e].residual) out[e] = {q, m, r};
    }
  }
  return out;
}

// One of the project's generated meshes (assets/meshes), by file name.
std::optional<geometry::TriangleMesh> procedural_mesh(const std::string& file_name) {
  for (auto& a : geometry::procedural_assets())
    if (a.file_name == file_name) return std::move(a.mesh);
  return std::nullopt;
}

// A sphere's tiling (8 cones, turning seams) with its corner coordinates made exact in double:
// each corner R(q) p + s of its node, as recovered from the float coordinates.
struct ExactSphereTiling {
  geometry::TriangleMesh m;
  detail::SurfaceGraph g;
  std::vector<detail::FaceFrame> frames;
  std::vector<std::uint32_t> cones;
  detail::TileStructure st;
  std::vector<glm::dvec2> corners;
};
ExactSphereTiling exact_sphere_tiling() {
  ExactSphereTiling x;
  x.m = geometry::make_uv_sphere(1.0f, 48, 24);
  const auto t = parametrize(x.m, kSquare, "sphere");
  x.g = detail::build_surface_graph(x.m);
  x.frames = detail::face_frames(x.g);
  for (const Cone& c : t.cones) x.cones.push_back(c.vertex);
  x.corners.assign(t.corner_tiles.begin(), t.corner_tiles.end());
  x.st = detail::recover_structure(x.g, x.corners, 4, x.cones);
  for (std::size_t c = 0; c < x.corners.size(); ++c)
    x.corners[c] = quarter(x.st.corner_turn[c], x.st.node_position[std::size_t(x.st.corner_node[c])]) + x.st.corner_shift[c];
  return x;
}

}  // namespace

// The greedy rounding of the cut paths' translations (MIQ, section 4.2) put two cones of the
// generated genus-2 mesh on one lattice point with free vertices between them, whose one-rings
// then pass twice through that point: a fold no move of the free vertices undoes (docs/TILING.md,
// "Folds"; 1 fold left before 2026-12-21b). The rounding now keeps neighbouring cones on distinct
// lattice points. Checked from the coordinates alone, as the post-process reads them: no two cones
// of one triangle on one point, and no free vertex with two different cones on one point of its
// one-ring's chart; and no fold.
TEST(Tiling, RoundingKeepsNeighbouringConesOnDistinctLatticePoints) {
  const std::optional<geometry::TriangleMesh> genus2 = procedural_mesh("genus2.glb");
  ASSERT_TRUE(genus2);
  const geometry::TriangleMesh* mesh = &*genus2;
  const auto t = parametrize(*mesh, kSquare, "genus2");
  EXPECT_EQ(t.stats.flipped_faces, 0u);
  EXPECT_EQ(t.stats.degenerate_faces, 0u);
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_EQ(t.stats.cone_index_sum_quarters, 4 * t.stats.euler_characteristic);
  ASSERT_GE(t.cones.size(), 2u);
  const test::ConeStructure structure = test::cone_structure(*mesh, t, 4);
  const auto& g = structure.g;  // (not a structured binding: clang 14 cannot capture one in a lambda)
  const auto& corners = structure.corners;
  const auto& is_cone = structure.is_cone;
  const auto& st = structure.st;
  auto turn_back = [](int q, glm::dvec2 v) {  // by -q quarter turns
    for (int i = 0; i < ((q % 4) + 4) % 4; ++i) v = glm::dvec2(v.y, -v.x);
    return v;
  };
  // Per free vertex, each cone of its one-ring relative to it in the vertex's own chart.
  std::vector<std::vector<std::pair<std::uint32_t, glm::dvec2>>> ring(g.positions.size());
  std::size_t cone_edges = 0, near_cones = 0;
  for (std::size_t f = 0; f < g.faces.size(); ++f) {
    if (g.degenerate[f]) continue;
    for (int k = 0; k < 3; ++k) {
      const std::size_t c = 3 * f + std::size_t(k);
      const std::uint32_t v = g.faces[f][std::size_t(k)];
      for (int o = 1; o < 3; ++o) {
        const std::size_t c2 = 3 * f + std::size_t((k + o) % 3);
        const std::uint32_t n = g.faces[f][std::size_t((k + o) % 3)];
        if (!is_cone[n]) continue;
        if (is_cone[v]) {
          ++cone_edges;
          EXPECT_GT(glm::length(corners[c2] - corners[c]), 1e-6) << "cones " << v << " and " << n << " on one point";
        } else {
          ring[v].emplace_back(n, turn_back(int(st.corner_turn[c]), corners[c2] - corners[c]));
        }
      }
    }
  }
  for (std::size_t v = 0; v < ring.size(); ++v)
    for (std::size_t a = 0; a < ring[v].size(); ++a)
      for (std::size_t b = a + 1; b < ring[v].size(); ++b)
        if (ring[v][a].first != ring[v][b].first) {
          ++near_cones;
          EXPECT_GT(glm::length(ring[v][a].second - ring[v][b].second), 1e-6)
              << "vertex " << v << " lies between cones " << ring[v][a].first << " and " << ring[v][b].first << ", on one point";
        }
  // The check saw cones a vertex apart (else it could not fail).
  EXPECT_GT(near_cones, 0u);
  std::printf("genus2: %zu cones, %zu cone-cone triangle edges, %zu cone pairs around a free vertex checked\n", t.cones.size(),
              cone_edges / 2, near_cones);
}

// genus2's rounding leaves stuck triangles, so separate_cones makes its tries on every core and
// both roundings go through the post-process, one on a second thread (MESOTILE_LOG=debug shows
// "16 trials" and "cones separated"): which thread finishes first must not change a bit.
TEST(Tiling, ConcurrentTriesAndPostProcessesAreDeterministic) {
  const std::optional<geometry::TriangleMesh> genus2 = procedural_mesh("genus2.glb");
  ASSERT_TRUE(genus2);
  const auto a = parametrize(*genus2, kSquare, "genus2");
  for (int run = 0; run < 2; ++run) {
    const auto b = parametrize(*genus2, kSquare, "genus2");
    ASSERT_EQ(a.corner_tiles.size(), b.corner_tiles.size());
    EXPECT_EQ(std::memcmp(a.corner_tiles.data(), b.corner_tiles.data(), a.corner_tiles.size() * sizeof(glm::vec2)), 0) << "run " << run;
  }
}

// OpenBLAS's second thread doubled the tiling's CPU time for no wall time at 100k triangles
// (docs/TILING.md "Time"), so parametrize pins it to one thread unless the user set a count.
extern "C" int openblas_get_num_threads() __attribute__((weak));
TEST(Tiling, PinsOpenBlasToOneThreadUnlessTheUserChoseACount) {
  if (!openblas_get_num_threads) GTEST_SKIP() << "the BLAS CHOLMOD runs on is not OpenBLAS";
  if (std::getenv("OPENBLAS_NUM_THREADS") || std::getenv("OMP_NUM_THREADS")) GTEST_SKIP() << "the environment sets the BLAS thread count";
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "one core: OpenBLAS starts one thread anyway";
  const auto sphere = parametrize(geometry::make_uv_sphere(1.0f, 16, 8), kSquare, "sphere");
  ASSERT_GT(sphere.stats.faces, 0u);
  EXPECT_EQ(openblas_get_num_threads(), 1);
}

// A parametrize() alone in the process factors on two BLAS threads (parametrization.cpp,
// FactorizationThreads), and OpenBLAS's count is process-wide: two at once must keep one thread
// each and still give every bit they give one after the other (the game tiles several objects on
// worker threads). The 40k-triangle torus's top supernodes are large enough for OpenBLAS to thread.
TEST(Tiling, ConcurrentParametrizationsGiveTheBitsTheyGiveAlone) {
  const auto torus = geometry::make_torus(1.0f, 0.35f, 200, 100, 8, 3);
  const auto knot = geometry::make_torus(1.0f, 0.3f, 120, 60, 6, 2);
  const TileParametrization torus_alone = parametrize(torus, kSquare, "torus");
  const TileParametrization knot_alone = parametrize(knot, kSquare, "knot");
  std::optional<TileParametrization> torus_beside, knot_beside;
  std::thread other([&] { knot_beside = parametrize(knot, kSquare, "knot"); });
  torus_beside = parametrize(torus, kSquare, "torus");
  other.join();
  const auto same = [](const TileParametrization& a, const TileParametrization& b) {
    return a.corner_tiles.size() == b.corner_tiles.size() &&
           std::memcmp(a.corner_tiles.data(), b.corner_tiles.data(), a.corner_tiles.size() * sizeof(glm::vec2)) == 0;
  };
  EXPECT_TRUE(same(torus_alone, *torus_beside));
  EXPECT_TRUE(same(knot_alone, *knot_beside));
  if (openblas_get_num_threads && !std::getenv("OPENBLAS_NUM_THREADS") && !std::getenv("OMP_NUM_THREADS")) {
    EXPECT_EQ(openblas_get_num_threads(), 1);  // back to the pin once both are done
  }
}

TEST(TilingInjective, DeliberateFoldsComeOutFoldFreeWithTransitionsAndConesKept) {
  // A sphere's tiling (8 cones, turning seams). Its coordinates are made exact in double (each
  // corner R(q) p + s of its node), then free vertices, some on turning seams, are thrown across
  // a neighbour, which folds their fans without touching any transition. The untangler must
  // remove every fold, keep every edge's (q, m) with a residual below 1e-9 tiles, and leave the
  // cones where they were.
  ExactSphereTiling x = exact_sphere_tiling();
  const geometry::TriangleMesh& m = x.m;
  const detail::SurfaceGraph& g = x.g;
  const auto& frames = x.frames;
  const auto& cones = x.cones;
  const detail::TileStructure& st = x.st;
  std::vector<glm::dvec2>& corners = x.corners;
  EXPECT_EQ(st.defect_edges, 0u);
  const std::vector<EdgeTransition> before = transitions(g, corners);
  for (const auto& e : before) ASSERT_LT(e.residual, 1e-9);

  // Nodes to fold: every 37th free node, and every free node whose corners turn (on a seam).
  std::vector<std::size_t> fold;
  for (std::size_t n = 0; n < st.node_position.size(); ++n) {
    if (st.node_fixed[n]) continue;
    bool turns = false;
    for (std::size_t c = 0; c < corners.size(); ++c) turns |= st.corner_node[c] == int(n) && st.corner_turn[c] != 0;
    if (n % 37 == 0 || (turns && fold.size() < 40 && n % 3 == 0)) fold.push_back(n);
  }
  ASSERT_GE(fold.size(), 10u);
  std::vector<glm::dvec2> node = st.node_position;
  for (std::size_t n : fold) {
    // A neighbour's corner in this node's chart, and the node thrown 1.6 times across it.
    for (std::size_t c = 0; c < corners.size(); ++c) {
      if (st.corner_node[c] != int(n)) continue;
      const glm::dvec2 other = corners[3 * (c / 3) + (c % 3 + 1) % 3];
      const glm::dvec2 in_chart = quarter(-st.corner_turn[c], other - st.corner_shift[c]);
      node[n] = node[n] + 1.6 * (in_chart - node[n]);
      break;
    }
  }
  for (std::size_t c = 0; c < corners.size(); ++c)
    corners[c] = quarter(st.corner_turn[c], node[std::size_t(st.corner_node[c])]) + st.corner_shift[c];
  std::size_t folded = 0;
  for (std::size_t f = 0; f < g.faces.size(); ++f) folded += determinant(frames[f], corners[3 * f], corners[3 * f + 1], corners[3 * f + 2]) <= 0;
  ASSERT_GE(folded, 20u);  // the test folds something
  const std::vector<glm::dvec2> folded_corners = corners;

  const detail::InjectiveReport r = detail::make_injective(g, frames, corners, cones, kSquare);
  EXPECT_EQ(r.folded_before, folded);
  EXPECT_EQ(r.folded_after, 0u);
  EXPECT_TRUE(r.unresolved.empty());
  std::size_t left = 0;
  for (std::size_t f = 0; f < g.faces.size(); ++f) left += determinant(frames[f], corners[3 * f], corners[3 * f + 1], corners[3 * f + 2]) <= 0;
  EXPECT_EQ(left, 0u);
  const std::vector<EdgeTransition> after = transitions(g, corners);
  for (std::size_t e = 0; e < g.edges.size(); ++e) {
    if (!g.edges[e].interior()) continue;
    EXPECT_EQ(after[e].q, before[e].q) << "edge " << e;
    EXPECT_EQ(after[e].m, before[e].m) << "edge " << e;
    EXPECT_LT(after[e].residual, 1e-9) << "edge " << e;
  }
  for (std::size_t c = 0; c < corners.size(); ++c)
    if (std::find(cones.begin(), cones.end(), g.faces[c / 3][c % 3]) != cones.end()) {
      EXPECT_EQ(corners[c], folded_corners[c]) << "cone corner " << c;
    }
  // And the float coordinates a TileParametrization holds: no fold, no defect, no lost scale.
  std::vector<glm::vec2> stored(corners.begin(), corners.end());
  const TilingStats s = measure(m, stored, kSquare);
  EXPECT_EQ(s.flipped_faces, 0u);
  EXPECT_EQ(s.degenerate_faces, 0u);
  EXPECT_EQ(s.defect_edges, 0u);
  EXPECT_GE(s.scale_within_20, 0.9);
}

// The post-process's do-no-harm rule judged cluster by cluster (docs/TILING.md, "Folds", step 4).
// The generated genus-2 mesh at a coarse tile (0.45 m, about three tiles across) folds 44
// triangles next to its cones; unfolding them all at once raises the anisotropy p95 from 2.42 to
// 3.06, past the rule's 12% (injective.h), so with the whole-map rule alone all 44 would stay.
// Taken cluster by cluster, 11 of 12 clusters are kept and 18 folds stay (measured 2026-12-25, the
// smooth field with its renormalised rounds: within 20% 0.901, p95 2.494, inside the rule; the
// case was 0.3 m before them, where 3 folds are now left and no cluster is refused). Bounds: the
// folds as measured; the warning must say why the rest stay. The cones are left as the field has
// them (cone_merge 0): merged, the mesh has no fold left for the post-process to judge
// (ConesAFractionOfATileApartAreMergedWhereTheyFold, below).
TEST(TilingInjective, FoldsAreUnfoldedClusterByClusterWhereAllAtOnceStretchesTooMuch) {
  const std::optional<geometry::TriangleMesh> genus2 = procedural_mesh("genus2.glb");
  ASSERT_TRUE(genus2);
  const geometry::TriangleMesh* mesh = &*genus2;
  TilingOptions o = with(0.45, 4, Alignment::Smooth);
  o.cone_merge = 0.0;
  const auto t = parametrize(*mesh, o, "genus2");
  std::printf("genus2 at 0.45 m: %zu flipped, within20 %.3f, aniso95 %.3f\n", t.stats.flipped_faces, t.stats.scale_within_20,
              t.stats.anisotropy_95);
  EXPECT_EQ(t.stats.defect_edges, 0u);
  EXPECT_LE(t.stats.flipped_faces, 18u);  // 44 with the whole-map rule alone
  EXPECT_GE(t.stats.scale_within_20, 0.895);
  EXPECT_LE(t.stats.anisotropy_95, detail::kWorstAnisotropyGrowth * 2.42);  // the rule's own limit on the input's p95 (2.42)
  bool said = false;
  for (const auto& w : t.warnings) said |= w.find("cluster by cluster") != std::string::npos;
  EXPECT_TRUE(said) << "the folds left must be reported with why they stay";
}

// Cones a fraction of a tile apart, merged where the coordinates fold (docs/TILING.md, "Cones a
// fraction of a tile apart"). The generated genus-2 mesh at 0.5 m (about three tiles across its
// handles) has 24 cones, several pairs of them closer than a quarter of a tile; with the field's
// own cones the rounding folds 19 triangles the post-process cannot all unfold (measured
// 2026-12-25 with the smooth field's renormalised rounds: 19 flipped, within 20% 0.921,
// anisotropy p95 3.155). Merging the clusters near the folds leaves 3 at best (15 cones, 0.35
// tiles); merging every cluster within a quarter tile: 18 cones, no fold, within 20% 0.920, p95
// 2.723, and within 0.35 tiles, the same round's other try: 12 cones, no fold, 0.945, 1.509, kept
// (both tries of a round are judged; before those rounds: 3 and 12 cones, no fold, 0.941, 1.549).
// Bounds: the folds
// as measured, the stretch the rule allows (p95 at most 1.12x the unmerged, scale at most 0.05
// below), Poincare-Hopf and no cone past +-1/2 (the merge's own limit). Where nothing folds
// (genus2 at 0.1 m) the coordinates must be the field's own, bit for bit.
TEST(TilingConeMerge, ConesAFractionOfATileApartAreMergedWhereTheyFold) {
  const std::optional<geometry::TriangleMesh> genus2 = procedural_mesh("genus2.glb");
  ASSERT_TRUE(genus2);
  TilingOptions own = with(0.5, 4, Alignment::Smooth);
  own.cone_merge = 0.0;
  const auto before = parametrize(*genus2, own, "genus2");
  const auto after = parametrize(*genus2, with(0.5, 4, Alignment::Smooth), "genus2");
  std::printf("genus2 at 0.5 m: own cones %zu, %zu flipped, %zu of no area, within20 %.3f, aniso95 %.3f; merged %zu, %zu, %zu, %.3f, %.3f\n",
              before.cones.size(), before.stats.flipped_faces, before.stats.degenerate_faces, before.stats.scale_within_20,
              before.stats.anisotropy_95, after.cones.size(), after.stats.flipped_faces, after.stats.degenerate_faces,
              after.stats.scale_within_20, after.stats.anisotropy_95);
  EXPECT_GE(before.stats.flipped_faces, 10u) << "the case must fold with the field's own cones";
  EXPECT_EQ(before.stats.cones_merged_within, 0.0);
  EXPECT_EQ(before.stats.field_cones, before.cones.size());
  EXPECT_DOUBLE_EQ(after.stats.cones_merged_within, 0.35);
  EXPECT_TRUE(after.stats.cones_merged_everywhere) << "near the folds alone leaves 3";
  EXPECT_EQ(after.stats.flipped_faces, 0u);
  EXPECT_EQ(after.stats.degenerate_faces, 0u);
  EXPECT_LT(after.cones.size(), before.cones.size());
  EXPECT_EQ(after.stats.defect_edges, 0u);
  EXPECT_EQ(after.stats.cone_index_sum_quarters, 4 * after.stats.euler_characteristic);
  for (const Cone& c : after.cones) EXPECT_LE(std::abs(c.index_quarters), 2) << "cone at vertex " << c.vertex;
  EXPECT_LE(after.stats.anisotropy_95, detail::kWorstAnisotropyGrowth * before.stats.anisotropy_95);
  EXPECT_GE(after.stats.scale_within_20, before.stats.scale_within_20 - 0.05);
  EXPECT_LE(after.stats.anisotropy_95, 1.55);
  // The tries run two at a time (everywhere, 0.25 and 0.35 both end the folds; the second is
  // kept): the result, and the radius it names, must not depend on which finished first.
  const auto again = parametrize(*genus2, with(0.5, 4, Alignment::Smooth), "genus2");
  EXPECT_TRUE(again.corner_tiles == after.corner_tiles);
  EXPECT_EQ(again.stats.cones_merged_within, after.stats.cones_merged_within);
  TilingOptions fine = with(0.1, 4, Alignment::Smooth);
  const auto merged_fine = parametrize(*genus2, fine, "genus2");
  fine.cone_merge = 0.0;
  const auto own_fine = parametrize(*genus2, fine, "genus2");
  ASSERT_EQ(own_fine.stats.flipped_faces + own_fine.stats.degenerate_faces, 0u);
  EXPECT_TRUE(merged_fine.corner_tiles == own_fine.corner_tiles) << "nothing folds: nothing may be merged";
}

TEST(TilingInjective, AFoldWithNoFreeVertexIsReportedNamingItsCones) {
  // A flat open grid whose coordinates are its positions (one tile per unit): every transition is
  // the identity. One triangle's three vertices are declared cones (fixed) and one of them is
  // thrown across the opposite edge: that triangle cannot be unfolded by moving vertices, and must
  // be reported with its cones; every other fold must go.
  constexpr int kSide = 8;
  geometry::TriangleMesh m;
  for (int y = 0; y <= kSide; ++y)
    for (int x = 0; x <= kSide; ++x) {
      m.positions.push_back(glm::vec3(float(x), float(y), 0.0f));
      m.normals.push_back(glm::vec3(0, 0, 1));
    }
  auto id = [](int x, int y) { return std::uint32_t(y * (kSide + 1) + x); };
  for (int y = 0; y < kSide; ++y)
    for (int x = 0; x < kSide; ++x)
      m.indices.insert(m.indices.end(), {id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y), id(x + 1, y + 1), id(x, y + 1)});
  const detail::SurfaceGraph g = detail::build_surface_graph(m);
  const auto frames = detail::face_frames(g);
  std::vector<glm::dvec2> corners(m.indices.size());
  for (std::size_t c = 0; c < corners.size(); ++c) corners[c] = glm::dvec2(m.positions[m.indices[c]]);
  // The triangle (4,4) (5,4) (5,5); (5,5) goes to (4.6, 3.4), beyond the edge (4,4)-(5,4).
  const std::vector<std::uint32_t> cones = {g.faces[2 * (4 * kSide + 4)][0], g.faces[2 * (4 * kSide + 4)][1], g.faces[2 * (4 * kSide + 4)][2]};
  const std::uint32_t thrown = cones[2];
  for (std::size_t c = 0; c < corners.size(); ++c)
    if (g.faces[c / 3][c % 3] == thrown) corners[c] = glm::dvec2(4.6, 3.4);
  TilingOptions o = with(1.0, 4, Alignment::Smooth);
  const detail::InjectiveReport r = detail::make_injective(g, frames, corners, cones, o);
  EXPECT_GE(r.folded_before, 2u);
  ASSERT_GE(r.folded_after, 1u);
  ASSERT_EQ(r.unresolved.size(), r.folded_after);
  // The thrown triangle is named with its cones and where they sit; every fold left has at least
  // two cone corners (the thrown cone leaves its neighbour (6, 5) a kernel too thin to reach).
  bool named = false;
  for (const auto& why : r.unresolved) {
    std::printf("%s\n", why.c_str());
    if (why.find("triangle " + std::to_string(2 * (4 * kSide + 4)) + " ") != std::string::npos) {
      named = true;
      EXPECT_NE(why.find("vertex " + std::to_string(thrown) + " (cone) at (4.6, 3.4)"), std::string::npos) << why;
    }
    std::size_t cones_named = 0;
    for (std::size_t at = why.find("(cone)"); at != std::string::npos; at = why.find("(cone)", at + 1)) ++cones_named;
    EXPECT_GE(cones_named, 2u) << why;
  }
  EXPECT_TRUE(named);
  EXPECT_LE(r.folded_after, 2u);
  for (std::size_t c = 0; c < corners.size(); ++c)
    if (std::find(cones.begin(), cones.end(), g.faces[c / 3][c % 3]) != cones.end()) {
      EXPECT_EQ(corners[c], g.faces[c / 3][c % 3] == thrown ? glm::dvec2(4.6, 3.4) : glm::dvec2(m.positions[m.indices[c]]));
    }
}

TEST(TilingInjective, RelaxationLowersTheEnergyWithoutAFoldOrATransitionChange) {
  // The optional SLIM relaxation (off in parametrize: docs/TILING.md has why) on a sphere's
  // tiling: the symmetric Dirichlet energy of the relaxed faces goes down, no triangle folds on
  // the way (the flip-preventing line search), every transition stays within 1e-9 tiles.
  ExactSphereTiling x = exact_sphere_tiling();
  const detail::SurfaceGraph& g = x.g;
  const auto& frames = x.frames;
  const auto& cones = x.cones;
  std::vector<glm::dvec2>& corners = x.corners;
  const std::vector<EdgeTransition> before = transitions(g, corners);
  detail::InjectiveOptions how;
  how.relax = true;
  how.relax_stretched = true;
  how.max_relax_iterations = 6;
  const detail::InjectiveReport r = detail::make_injective(g, frames, corners, cones, kSquare, how);
  EXPECT_GT(r.relaxed_faces, 100u);
  EXPECT_GE(r.relax_iterations, 1u);
  EXPECT_LT(r.energy_after, r.energy_before);
  EXPECT_GT(r.energy_after, 4.0);  // 4 is an isometry everywhere, which a sphere cannot have
  EXPECT_EQ(r.folded_after, 0u);
  const std::vector<EdgeTransition> after = transitions(g, corners);
  for (std::size_t e = 0; e < g.edges.size(); ++e) {
    if (!g.edges[e].interior()) continue;
    EXPECT_EQ(after[e].q, before[e].q) << "edge " << e;
    EXPECT_EQ(after[e].m, before[e].m) << "edge " << e;
    EXPECT_LT(after[e].residual, 1e-9) << "edge " << e;
  }
}
