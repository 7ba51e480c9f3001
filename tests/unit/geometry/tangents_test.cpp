#include <mesotile/core/error.h>
#include <mesotile/geometry/procedural.h>
#include <mesotile/geometry/surface.h>
#include <mesotile/geometry/tangents.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace mesotile;
using namespace mesotile::geometry;

namespace {

// A 2 x 1 strip of quads in the XY plane (normal +Z) whose right quad is a mirrored copy of the
// left one in UV (u runs back from 1 to 0), sharing the two vertices on the mirror line.
TriangleMesh mirrored_strip() {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}};
  m.uvs = {{0, 0}, {1, 0}, {0, 0}, {0, 1}, {1, 1}, {0, 1}};
  m.normals.assign(6, {0, 0, 1});
  m.indices = {0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4};
  return m;
}

}  // namespace

TEST(Tangents, MirroredChartGetsItsOwnHandednessAndSplitsTheSharedVertices) {
  TriangleMesh m = mirrored_strip();
  const std::size_t added = generate_tangents(m);
  EXPECT_EQ(added, 2u) << "the two vertices on the mirror line are split";
  ASSERT_EQ(m.tangents.size(), m.vertex_count());
  for (std::size_t f = 0; f < m.triangle_count(); ++f)
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t v = m.indices[3 * f + j];
      const glm::vec4 t = m.tangents[v];
      const bool right = f >= 2;
      // T along +u: +X on the left quad, -X on the mirrored one. Here v runs up (+Y), so in glTF's
      // terms (v down the image) the left quad is the mirrored one, w = -1, and the right w = +1.
      EXPECT_NEAR(t.x, right ? -1.0f : 1.0f, 1e-6f) << "triangle " << f;
      EXPECT_EQ(t.w, right ? 1.0f : -1.0f) << "triangle " << f;
      // B = cross(N, T) * w is -v = -Y on both sides (glTF convention).
      const glm::vec3 b = glm::cross(m.normals[v], glm::vec3(t)) * t.w;
      EXPECT_NEAR(b.y, -1.0f, 1e-6f);
    }
}

TEST(Tangents, FramesAreOrthonormalAndAlongPlusUOnTheTorus) {
  TriangleMesh torus = make_torus(1.0f, 0.35f, 64, 24, 6, 2);
  generate_tangents(torus);
  for (std::size_t v = 0; v < torus.vertex_count(); ++v) {
    const glm::vec3 n = torus.normals[v], t = glm::vec3(torus.tangents[v]);
    EXPECT_NEAR(glm::length(t), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(t, n), 0.0f, 1e-5f);
    EXPECT_EQ(torus.tangents[v].w, 1.0f);
    // dP/du runs along the ring, from +Z toward +X: (cos theta, 0, -sin theta) = normalize(z, 0, -x).
    const glm::vec3 p = torus.positions[v];
    const glm::vec3 ring = glm::normalize(glm::vec3(p.z, 0.0f, -p.x));
    // Per-triangle gradients are chords: on this grid the angle-weighted mean can lean toward one
    // chord, so the tolerance is half a segment's turn, pi / 64.
    EXPECT_GT(glm::dot(t, ring), std::cos(3.14159265f / 64.0f) - 1e-6f) << v;
  }
}

TEST(Tangents, TileScaleIsTheGeometricMeanOfTheUvDensitiesAndAnisotropyTheirRatio) {
  const float R = 1.0f, r = 0.35f;
  const int u_tiles = 6, v_tiles = 2;
  TriangleMesh torus = make_torus(R, r, 128, 48, u_tiles, v_tiles);
  generate_tangents(torus);
  compute_tile_scales(torus);
  const float pi2 = 6.2831853f;
  for (std::size_t v = 0; v < torus.vertex_count(); ++v) {
    const glm::vec3 p = torus.positions[v];
    const float rho = std::sqrt(p.x * p.x + p.z * p.z);
    const float du = pi2 * rho / float(u_tiles), dv = pi2 * r / float(v_tiles);  // |dP/du|, |dP/dv|
    EXPECT_NEAR(torus.tile_scales[v], std::sqrt(du * dv), 0.01f * std::sqrt(du * dv)) << v;
    EXPECT_NEAR(torus.tile_anisotropy[v], std::max(du, dv) / std::min(du, dv), 0.02f) << v;
  }
}

TEST(Tangents, FileTangentsAreKeptAndMissingUvsGiveAFrameAnyway) {
  TriangleMesh sphere = make_uv_sphere(1.0f, 16, 8);  // analytic tangents, as a file's TANGENT
  const auto original = sphere.tangents;
  SurfaceOptions quiet;
  quiet.warn = false;
  const SurfaceReport report = prepare_surface(sphere, "sphere", quiet);
  EXPECT_FALSE(report.tangents_generated);
  for (std::size_t v = 0; v < original.size(); ++v) EXPECT_NEAR(glm::dot(glm::vec3(original[v]), glm::vec3(sphere.tangents[v])), 1.0f, 1e-5f);

  TriangleMesh no_uv = make_uv_sphere(1.0f, 16, 8);
  no_uv.uvs.clear();
  no_uv.tangents.clear();
  const SurfaceReport r2 = prepare_surface(no_uv, "no uv", quiet);
  EXPECT_FALSE(r2.has_uvs);
  EXPECT_TRUE(r2.tangents_generated);
  for (std::size_t v = 0; v < no_uv.vertex_count(); ++v) {
    EXPECT_NEAR(glm::dot(glm::vec3(no_uv.tangents[v]), no_uv.normals[v]), 0.0f, 1e-5f);
    EXPECT_EQ(no_uv.tile_scales[v], 0.0f);
  }
  EXPECT_THROW(require_vdm_attributes(no_uv, "no uv"), Error);
  EXPECT_NO_THROW(require_vdm_attributes(sphere, "sphere"));
}

TEST(Tangents, FlatNormalsGiveEachTriangleItsOwnVertices) {
  TriangleMesh m = mirrored_strip();
  m.normals.clear();
  make_flat_normals(m);
  EXPECT_EQ(m.vertex_count(), 12u);
  for (const auto& n : m.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
}
