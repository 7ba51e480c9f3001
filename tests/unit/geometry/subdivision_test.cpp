// OpenSubdiv: uniform refinement with face-varying UVs, and the limit surface's exact curvature
// against the Rusinkiewicz estimate on a tessellation of that same limit surface.
#include "test_stats.h"

#include <mesotile/geometry/procedural.h>
#include <mesotile/geometry/subdivision.h>
#include <mesotile/geometry/surface.h>

#include <gtest/gtest.h>

using namespace mesotile;
using namespace mesotile::geometry;

namespace {

// An n x m quad torus (all vertices regular, valence 4): its Catmull-Clark limit is a bicubic
// B-spline surface everywhere, so the limit patches are exact.
PolygonMesh quad_torus(int n, int m, float R, float r) {
  PolygonMesh p;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const float t = 6.2831853f * float(i) / float(n), f = 6.2831853f * float(j) / float(m);
      p.positions.push_back({(R + r * std::cos(f)) * std::sin(t), r * std::sin(f), (R + r * std::cos(f)) * std::cos(t)});
    }
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * n + i, b = j * n + (i + 1) % n, c = ((j + 1) % m) * n + (i + 1) % n, d = ((j + 1) % m) * n + i;
      p.face_sizes.push_back(4);
      p.face_vertices.insert(p.face_vertices.end(), {a, b, c, d});
    }
  return p;
}

}  // namespace

TEST(Subdivision, LoopRefinementQuadruplesTrianglesAndKeepsTopologyAndUvs) {
  const TriangleMesh torus = make_torus(1.0f, 0.3f, 24, 12, 4, 2);
  const TriangleMesh refined = subdivide(torus, 2);
  EXPECT_EQ(refined.triangle_count(), torus.triangle_count() * 16);
  const Topology t = weld(refined);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.genus, 1);
  // Face-varying UVs, linear inside each face: the ranges stay [0, 4] x [0, 2] (whole tiles).
  glm::vec2 lo(1e9f), hi(-1e9f);
  for (const auto& uv : refined.uvs) {
    lo = glm::min(lo, uv);
    hi = glm::max(hi, uv);
  }
  EXPECT_NEAR(lo.x, 0.0f, 1e-5f);
  EXPECT_NEAR(hi.x, 4.0f, 1e-5f);
  EXPECT_NEAR(hi.y, 2.0f, 1e-5f);
  // Limit normals are unit and outward.
  for (std::size_t v = 0; v < refined.vertex_count(); ++v) {
    const glm::vec3 p = refined.positions[v];
    const glm::vec3 axis_point = glm::normalize(glm::vec3(p.x, 0, p.z));
    EXPECT_GT(glm::dot(refined.normals[v], p - axis_point), 0.0f);
  }
}

TEST(Subdivision, LinearRefinementKeepsTheDrawnSurfaceExactly) {
  // Every refined vertex lies on its base triangle, at the barycentric point its UV says, with the
  // normal interpolated as a rasteriser interpolates it (up to length): the surface the other
  // modes draw, only finer.
  const TriangleMesh torus = make_torus(1.0f, 0.3f, 24, 12, 4, 2);
  const int level = 2;
  const TriangleMesh refined = subdivide_linear(torus, level);
  ASSERT_EQ(refined.triangle_count(), torus.triangle_count() * 16);
  ASSERT_EQ(refined.normals.size(), refined.vertex_count());
  ASSERT_EQ(refined.uvs.size(), refined.vertex_count());
  ASSERT_EQ(refined.tangents.size(), refined.vertex_count());
  EXPECT_TRUE(refined.curvatures.empty());
  const Topology t = weld(refined);
  EXPECT_TRUE(t.closed()) << "split copies at the UV wrap get midpoints at the same place: no crack";
  EXPECT_EQ(t.genus, 1);
  // Refined triangle r came from base triangle r / 16 (each level replaces triangle i by 4i..4i+3).
  double worst_position = 0, worst_normal = 0;
  for (std::size_t r = 0; r < refined.triangle_count(); ++r) {
    const std::size_t b = r / 16;
    const glm::dvec3 p0(torus.positions[torus.indices[3 * b]]), p1(torus.positions[torus.indices[3 * b + 1]]),
        p2(torus.positions[torus.indices[3 * b + 2]]);
    const glm::dvec2 u0(torus.uvs[torus.indices[3 * b]]), u1(torus.uvs[torus.indices[3 * b + 1]]), u2(torus.uvs[torus.indices[3 * b + 2]]);
    const glm::dvec3 n0(torus.normals[torus.indices[3 * b]]), n1(torus.normals[torus.indices[3 * b + 1]]),
        n2(torus.normals[torus.indices[3 * b + 2]]);
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = refined.indices[3 * r + std::size_t(c)];
      // Barycentric coordinates from the UV (the base triangle's UVs are affine in it).
      const glm::dvec2 d1 = u1 - u0, d2 = u2 - u0, q = glm::dvec2(refined.uvs[v]) - u0;
      const double det = d1.x * d2.y - d1.y * d2.x;
      const double l1 = (q.x * d2.y - q.y * d2.x) / det, l2 = (d1.x * q.y - d1.y * q.x) / det, l0 = 1 - l1 - l2;
      EXPECT_GE(std::min({l0, l1, l2}), -1e-5) << "inside its base triangle";
      worst_position = std::max(worst_position, glm::length(glm::dvec3(refined.positions[v]) - (l0 * p0 + l1 * p1 + l2 * p2)));
      const glm::dvec3 n = glm::normalize(l0 * n0 + l1 * n1 + l2 * n2);
      worst_normal = std::max(worst_normal, 1.0 - glm::dot(n, glm::dvec3(refined.normals[v])));
    }
  }
  EXPECT_LT(worst_position, 1e-6);
  // Renormalizing at each level is not interpolating once and normalizing: the difference is
  // second order in the angle across a base triangle (15 degrees here): well under a degree.
  EXPECT_LT(worst_normal, 1.0 - std::cos(glm::radians(0.5)));
  EXPECT_EQ(subdivide_linear(torus, 0).triangle_count(), torus.triangle_count());
}

TEST(Subdivision, CatmullClarkGenus2SurfaceIsClosed) {
  const TriangleMesh g = make_genus2(2, 1.0f);
  const Topology t = weld(g);
  EXPECT_TRUE(t.closed());
  EXPECT_TRUE(t.manifold());
  EXPECT_EQ(t.genus, 2);
}

TEST(Subdivision, LimitCurvatureAgreesWithTheRusinkiewiczEstimateOnTheLimitSurface) {
  const LimitSurface limit(quad_torus(16, 8, 1.0f, 0.4f), SubdivisionScheme::CatmullClark);
  std::vector<LimitSurface::Sample> samples;
  TriangleMesh mesh = limit.tessellate(10, &samples);  // 128 faces x 121 samples
  SurfaceOptions options;
  options.warn = false;
  const SurfaceReport report = prepare_surface(mesh, "limit torus", options);
  ASSERT_TRUE(report.topology.closed());
  ASSERT_EQ(samples.size(), mesh.vertex_count());
  double kmax = 0;
  for (const auto& s : samples) kmax = std::max({kmax, std::abs(s.k1), std::abs(s.k2)});
  std::vector<double> e1, e2;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const PrincipalCurvatures pc = principal_curvatures(mesh.curvatures[v]);
    e1.push_back((pc.k1 - samples[v].k1) / kmax);
    e2.push_back((pc.k2 - samples[v].k2) / kmax);
  }
  const auto s1 = test::error_stats(e1), s2 = test::error_stats(e2);
  // Tolerance, relative to the largest |k|: 1% median, 3% at the 95th percentile.
  EXPECT_LT(s1.median, 0.01) << "p95 " << s1.p95;
  EXPECT_LT(s1.p95, 0.03);
  EXPECT_LT(s2.median, 0.01) << "p95 " << s2.p95;
  EXPECT_LT(s2.p95, 0.03);
  // The limit of this control torus is close to (not exactly) a torus of tube radius ~0.4: k1 ~ 1/r.
  EXPECT_NEAR(report.k1.median, 1.0f / 0.4f, 0.5f);
}
