#include <mesotile/core/log.h>
#include <mesotile/geometry/procedural.h>
#include <mesotile/geometry/topology.h>

#include <gtest/gtest.h>

using namespace mesotile;
using namespace mesotile::geometry;

TEST(Topology, UvSphereWeldsAcrossItsSeamToAClosedGenus0Surface) {
  const TriangleMesh sphere = make_uv_sphere(1.0f, 32, 16);
  const Topology t = weld(sphere);
  EXPECT_TRUE(t.closed()) << t.summary();
  EXPECT_TRUE(t.manifold()) << t.summary();
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.euler_characteristic, 2);
  EXPECT_EQ(t.genus, 0);
  // 32 x 17 grid vertices minus the seam column (17) and the pole rows collapse to 1 each: 32 x 15 + 2.
  EXPECT_EQ(t.vertices, 32u * 15u + 2u);
  // Seams: the wrap seam between rings 1..15 (14 edges) and every pole edge (2 x 32), since each
  // pole triangle has its own copy of the pole vertex (with its own u).
  EXPECT_EQ(t.seam_edges, 14u + 64u);
}

TEST(Topology, TorusIsGenus1AndCylinderIsOpenWithTwoLoops) {
  const Topology torus = weld(make_torus(1.0f, 0.3f, 40, 20, 4, 1));
  EXPECT_TRUE(torus.closed());
  EXPECT_TRUE(torus.manifold());
  EXPECT_EQ(torus.euler_characteristic, 0);
  EXPECT_EQ(torus.genus, 1);
  EXPECT_EQ(torus.vertices, 40u * 20u);

  const Topology cylinder = weld(make_cylinder(0.5f, 1.0f, 24, 6, 2));
  EXPECT_FALSE(cylinder.closed());
  EXPECT_EQ(cylinder.boundary_edges, 48u);
  EXPECT_EQ(cylinder.boundary_loops, 2u);
  EXPECT_EQ(cylinder.genus, 0) << cylinder.summary();  // chi = 0 = 2 - 0 - 2
}

TEST(Topology, WithoutWeldingSeamsWouldOpenTheSurface) {
  // A tolerance of zero still welds bit-identical positions; a mesh whose seam copies differ by
  // more than the tolerance stays open: the relative tolerance is what closes it.
  TriangleMesh torus = make_torus(1.0f, 0.3f, 16, 8, 2, 1);
  for (std::size_t i = 0; i < torus.positions.size(); i += 17) torus.positions[i] += glm::vec3(1e-6f, 0, 0);
  EXPECT_TRUE(weld(torus).closed()) << "1e-6 m is within 1e-5 of the 2.6 m diagonal";
  EXPECT_FALSE(weld(torus, WeldOptions{1e-8f}).closed());
}

TEST(Topology, NonManifoldAndInconsistentEdgesAreReportedNotRefused) {
  // Three triangles on one edge (a "book" of three pages).
  TriangleMesh book;
  book.positions = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {-1, 0, 0}, {0, 0, 1}};
  book.indices = {0, 1, 2, 1, 0, 3, 0, 1, 4};
  const Topology t = weld(book);
  EXPECT_EQ(t.non_manifold_edges, 1u);
  EXPECT_FALSE(t.manifold());
  log::Capture capture;
  warn_if_not_closed_manifold(t, "book");
  EXPECT_TRUE(capture.contains("book")) << capture.text();
  EXPECT_TRUE(capture.contains("non-manifold")) << capture.text();

  TriangleMesh flipped;  // two triangles sharing an edge in the same direction
  flipped.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  flipped.indices = {0, 1, 2, 1, 2, 3};
  EXPECT_EQ(weld(flipped).inconsistent_edges, 1u);
}

TEST(Topology, DegenerateTrianglesAreCountedAndDropped) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1e-9f, 0, 0}};
  m.indices = {0, 1, 2, 0, 3, 1};
  const Topology t = weld(m);
  EXPECT_EQ(t.degenerate_triangles, 1u);
  EXPECT_EQ(t.faces, 1u);
}
