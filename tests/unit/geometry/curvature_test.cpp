// Curvature against analytic values (DESIGN 8): sphere 1/r, cylinder (1/r, 0), torus (1/r along
// the tube, cos(phi) / (R + r cos(phi)) along the ring, with their directions). Tolerances are on
// the median and 95th percentile over the vertices, relative to the largest principal curvature
// of the shape (so that near-zero curvatures are not divided by zero).
#include "test_stats.h"

#include <mesotile/geometry/curvature.h>
#include <mesotile/geometry/procedural.h>
#include <mesotile/geometry/surface.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace mesotile;
using namespace mesotile::geometry;
using test::ErrorStats;
using test::error_stats;

namespace {

struct CurvatureErrors {
  ErrorStats k1, k2, direction_degrees;
};

SurfaceOptions quiet(CurvatureOptions::Normals normals = CurvatureOptions::Normals::Mesh) {
  SurfaceOptions o;
  o.warn = false;
  o.curvature.normals = normals;
  return o;
}

// Torus of radius R, r with about `target` vertices (aspect R : r of the grid).
struct TorusCase {
  float R = 1.0f, r = 0.35f;
  TriangleMesh mesh;
};

TorusCase torus_case(int segments, CurvatureOptions::Normals normals = CurvatureOptions::Normals::Mesh) {
  TorusCase c;
  const int sides = std::max(3, int(std::lround(segments * c.r / c.R * 1.5f)));
  c.mesh = make_torus(c.R, c.r, segments, sides, 6, 2);
  prepare_surface(c.mesh, "torus", quiet(normals));
  return c;
}

CurvatureErrors torus_errors(const TorusCase& c) {
  std::vector<double> e1, e2, ed;
  const double kmax = 1.0 / c.r;
  for (std::size_t v = 0; v < c.mesh.vertex_count(); ++v) {
    const glm::vec3 p = c.mesh.positions[v];
    const double rho = std::sqrt(double(p.x) * p.x + double(p.z) * p.z);  // distance from the axis
    const double cos_phi = (rho - c.R) / c.r;
    const double k_tube = 1.0 / c.r, k_ring = cos_phi / rho;
    const PrincipalCurvatures pc = principal_curvatures(c.mesh.curvatures[v]);
    e1.push_back((pc.k1 - k_tube) / kmax);
    e2.push_back((pc.k2 - k_ring) / kmax);
    // k1 (the tube's) runs around the tube: perpendicular to the ring direction (-z, 0, x) / rho.
    glm::vec3 t, b;
    tangent_frame(c.mesh.normals[v], c.mesh.tangents[v], t, b);
    const glm::vec3 d1 = pc.direction1.x * t + pc.direction1.y * b;
    const glm::vec3 ring = glm::normalize(glm::vec3(p.z, 0.0f, -p.x));
    ed.push_back(glm::degrees(std::asin(std::min(1.0, double(std::abs(glm::dot(d1, ring)))))));
  }
  return {error_stats(e1), error_stats(e2), error_stats(ed)};
}

}  // namespace

TEST(Curvature, SphereIsUmbilicWithCurvatureOneOverR) {
  const float r = 2.0f;
  TriangleMesh sphere = make_uv_sphere(r, 128, 80);  // 10.4k vertices
  prepare_surface(sphere, "sphere", quiet());
  std::vector<double> e1, e2;
  for (std::size_t v = 0; v < sphere.vertex_count(); ++v) {
    const PrincipalCurvatures pc = principal_curvatures(sphere.curvatures[v]);
    e1.push_back((pc.k1 - 1.0 / r) * r);
    e2.push_back((pc.k2 - 1.0 / r) * r);
  }
  const ErrorStats s1 = error_stats(e1), s2 = error_stats(e2);
  // Tolerance: 0.5% median, 2% at the 95th percentile (relative); measured in docs/GEOMETRY.md.
  EXPECT_LT(s1.median, 0.005) << s1.p95;
  EXPECT_LT(s1.p95, 0.02);
  EXPECT_LT(s2.median, 0.005) << s2.p95;
  EXPECT_LT(s2.p95, 0.02);
}

TEST(Curvature, CylinderHasOneOverRAroundAndZeroAlong) {
  const float r = 0.5f;
  TriangleMesh cylinder = make_cylinder(r, 2.0f, 128, 80, 4);
  prepare_surface(cylinder, "cylinder", quiet());
  std::vector<double> e1, e2, ed;
  for (std::size_t v = 0; v < cylinder.vertex_count(); ++v) {
    const glm::vec3 p = cylinder.positions[v];
    if (p.y < 0.1f || p.y > 1.9f) continue;  // the open ends have one-sided estimates
    const PrincipalCurvatures pc = principal_curvatures(cylinder.curvatures[v]);
    e1.push_back((pc.k1 - 1.0 / r) * r);
    e2.push_back(pc.k2 * r);
    glm::vec3 t, b;
    tangent_frame(cylinder.normals[v], cylinder.tangents[v], t, b);
    const glm::vec3 d1 = pc.direction1.x * t + pc.direction1.y * b;  // around: perpendicular to +Y
    ed.push_back(glm::degrees(std::asin(std::min(1.0f, std::abs(d1.y)))));
  }
  const ErrorStats s1 = error_stats(e1), s2 = error_stats(e2), sd = error_stats(ed);
  EXPECT_LT(s1.median, 0.005);
  EXPECT_LT(s1.p95, 0.02);
  EXPECT_LT(s2.median, 0.005);
  EXPECT_LT(s2.p95, 0.02);
  EXPECT_LT(sd.median, 1.0) << "degrees";
  EXPECT_LT(sd.p95, 2.0) << "degrees";
}

TEST(Curvature, TorusMatchesItsPrincipalCurvaturesAndDirectionsAt10kVertices) {
  const TorusCase c = torus_case(160);  // 160 x 84 = 13.4k vertices
  const CurvatureErrors e = torus_errors(c);
  // Relative to 1/r; directions in degrees.
  EXPECT_LT(e.k1.median, 0.005) << "p95 " << e.k1.p95;
  EXPECT_LT(e.k1.p95, 0.02);
  EXPECT_LT(e.k2.median, 0.005) << "p95 " << e.k2.p95;
  EXPECT_LT(e.k2.p95, 0.02);
  EXPECT_LT(e.direction_degrees.median, 1.0);
  EXPECT_LT(e.direction_degrees.p95, 2.0);
}

TEST(Curvature, ErrorShrinksAsTheTorusIsRefined) {
  // With geometric normals (from positions only) the error is second order on this regular grid:
  // halving the edge length quarters it (measured 0.0118, 0.0030, 0.00075). Each step must gain 3x.
  double previous = 1e9;
  for (int segments : {40, 80, 160}) {
    const CurvatureErrors e = torus_errors(torus_case(segments, CurvatureOptions::Normals::Geometric));
    const double err = std::max(e.k1.p95, e.k2.p95);
    EXPECT_LT(err * 3.0, previous) << segments << " segments: p95 " << err;
    previous = err;
  }
  EXPECT_LT(previous, 0.002) << "geometric normals at 160 segments";
}

TEST(Curvature, TensorsAndNormalsAgreeAcrossTheUvSeam) {
  for (int shape = 0; shape < 2; ++shape) {
    TriangleMesh mesh = shape == 0 ? make_torus(1.0f, 0.35f, 64, 32, 6, 2) : make_uv_sphere(1.0f, 64, 32, 2.0f, 1.0f);
    const SurfaceReport report = prepare_surface(mesh, "seam", quiet());
    const auto& welded = report.topology.welded_index;
    std::vector<std::int64_t> first(report.topology.welded_positions.size(), -1);
    int pairs = 0;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      const std::uint32_t w = welded[v];
      if (first[w] < 0) {
        first[w] = std::int64_t(v);
        continue;
      }
      const auto u = std::size_t(first[w]);
      ++pairs;
      EXPECT_GT(glm::dot(mesh.normals[u], mesh.normals[v]), 0.99999f);
      glm::vec3 tu, bu, tv, bv;
      tangent_frame(mesh.normals[u], mesh.tangents[u], tu, bu);
      tangent_frame(mesh.normals[v], mesh.tangents[v], tv, bv);
      const glm::mat3 su = tensor_from_frame(mesh.curvatures[u], tu, bu), sv = tensor_from_frame(mesh.curvatures[v], tv, bv);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(su[i][j], sv[i][j], 1e-4f) << "shape " << shape << " vertex " << v;
      // On a whole-tile wrap the frames agree too, so the stored (k11, k12, k22) are equal.
      if (glm::dot(tu, tv) > 0.9999f && mesh.tangents[u].w == mesh.tangents[v].w) {
        EXPECT_NEAR(mesh.curvatures[u].x, mesh.curvatures[v].x, 1e-4f);
        EXPECT_NEAR(mesh.curvatures[u].y, mesh.curvatures[v].y, 1e-4f);
        EXPECT_NEAR(mesh.curvatures[u].z, mesh.curvatures[v].z, 1e-4f);
      }
    }
    EXPECT_GT(pairs, 30) << "the seam has copies";
  }
}

TEST(Curvature, EulerFormulaAndPrincipalDecomposition) {
  const glm::vec3 k(2.0f, 0.5f, -1.0f);
  const PrincipalCurvatures p = principal_curvatures(k);
  const float a = std::atan2(p.direction1.y, p.direction1.x);
  EXPECT_NEAR(normal_curvature(k, a), p.k1, 1e-5f);
  EXPECT_NEAR(normal_curvature(k, a + 1.5707963f), p.k2, 1e-5f);
  EXPECT_NEAR(p.k1 + p.k2, k.x + k.z, 1e-5f);
  EXPECT_NEAR(p.k1 * p.k2, k.x * k.z - k.y * k.y, 1e-5f);
}

// The derivative of the tensor (store_curvature_rates, Rusinkiewicz 2004 section 5) on a torus,
// whose lines of curvature are its ring and tube circles: with u along the ring and v around the
// tube (phi up from the outer equator), k_ring = cos(phi) / (R + r cos(phi)) changes along the
// tube by C(v, u, u) = C(u, u, v) = d k_ring / (r d phi) = -R sin(phi) / (r (R + r cos(phi))^2),
// and nothing else changes (C(u, u, u) = C(u, v, v) = C(v, v, v) = 0: the tube's 1/r is constant,
// the ring's curvature does not change along the ring). Errors relative to the largest |C| over
// the torus.
TEST(Curvature, TorusCurvatureRatesMatchTheDerivativeOfItsRingCurvature) {
  const TorusCase c = torus_case(200);
  ASSERT_EQ(c.mesh.curvature_rates.size(), c.mesh.vertex_count());
  double largest = 0.0;
  for (int i = 0; i <= 360; ++i) {
    const double phi = glm::radians(double(i));
    largest = std::max(largest, std::abs(c.R * std::sin(phi) / (c.r * std::pow(c.R + c.r * std::cos(phi), 2.0))));
  }
  std::vector<double> e_uuv, e_uuu, e_uvv, e_vvv;
  for (std::size_t v = 0; v < c.mesh.vertex_count(); ++v) {
    const glm::dvec3 p = c.mesh.positions[v];
    const double rho = std::sqrt(p.x * p.x + p.z * p.z);
    const double phi = std::atan2(p.y, rho - c.R);
    const glm::dvec3 radial(p.x / rho, 0.0, p.z / rho);
    const glm::dvec3 ring(p.z / rho, 0.0, -p.x / rho), tube = -std::sin(phi) * radial + glm::dvec3(0.0, std::cos(phi), 0.0);
    glm::vec3 t, b;
    tangent_frame(c.mesh.normals[v], c.mesh.tangents[v], t, b);
    const glm::vec2 u(float(glm::dot(ring, glm::dvec3(t))), float(glm::dot(ring, glm::dvec3(b))));
    const glm::vec2 w(float(glm::dot(tube, glm::dvec3(t))), float(glm::dot(tube, glm::dvec3(b))));
    const glm::vec4 rate = c.mesh.curvature_rates[v];
    const double expected = -c.R * std::sin(phi) / (c.r * std::pow(c.R + c.r * std::cos(phi), 2.0));
    e_uuv.push_back((cubic_form(rate, u, u, w) - expected) / largest);
    e_uuu.push_back(cubic_form(rate, u, u, u) / largest);
    e_uvv.push_back(cubic_form(rate, u, w, w) / largest);
    e_vvv.push_back(cubic_form(rate, w, w, w) / largest);
  }
  const ErrorStats uuv = error_stats(e_uuv), uuu = error_stats(e_uuu), uvv = error_stats(e_uvv), vvv = error_stats(e_vvv);
  std::printf("curvature rates on a %zu-vertex torus, |error| / %.2f per m^2, median / p95: C(u,u,v) %.4f / %.4f, "
              "C(u,u,u) %.4f / %.4f, C(u,v,v) %.4f / %.4f, C(v,v,v) %.4f / %.4f\n",
              c.mesh.vertex_count(), largest, uuv.median, uuv.p95, uuu.median, uuu.p95, uvv.median, uvv.p95, vvv.median, vvv.p95);
  // Measured 0.0013-0.0028 (median) and 0.0021-0.0045 (p95).
  for (const ErrorStats& e : {uuv, uuu, uvv, vvv}) {
    EXPECT_LT(e.median, 0.01);
    EXPECT_LT(e.p95, 0.02);
  }
}
