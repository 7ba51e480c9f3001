// The procedural meshes of assets/meshes/ (written by mesotile-assets): regenerated here, written
// as glTF, loaded back closed with the expected genus; and the committed files match them.
#include <mesotile/core/paths.h>
#include <mesotile/geometry/procedural.h>
#include <mesotile/scene/gltf.h>

#include <gtest/gtest.h>

using namespace mesotile;

TEST(ProceduralAssets, RegeneratedMeshesLoadClosedWithTheirGenusAndTheCommittedFilesMatch) {
  const auto dir = std::filesystem::path(MESOTILE_TEST_BINARY_DIR) / "scratch" / "assets_test";
  scene::GltfOptions options;
  options.surface.warn = false;
  for (const auto& asset : geometry::procedural_assets()) {
    SCOPED_TRACE(asset.file_name);
    const auto path = dir / asset.file_name;
    scene::write_glb(path, asset.mesh, "assets_test");
    EXPECT_LT(std::filesystem::file_size(path), 1u << 20) << "generated files stay under 1 MB";
    const scene::Scene s = scene::load_gltf(path, options);
    ASSERT_EQ(s.meshes.size(), 1u);
    const auto& m = s.meshes[0];
    EXPECT_TRUE(m.surface.topology.closed()) << m.surface.topology.summary();
    EXPECT_TRUE(m.surface.topology.manifold()) << m.surface.topology.summary();
    EXPECT_EQ(m.surface.topology.components, 1u);
    EXPECT_EQ(m.surface.topology.genus, asset.genus);
    EXPECT_TRUE(m.file_tangents) << "written with tangents";
    EXPECT_TRUE(m.surface.has_uvs);
    for (std::size_t v = 0; v < m.mesh.vertex_count(); ++v) {
      ASSERT_NEAR(glm::length(m.mesh.normals[v]), 1.0f, 1e-4f);
      ASSERT_EQ(std::abs(m.mesh.tangents[v].w), 1.0f);
    }
    // Outward normals: the mesh's normals agree with its winding.
    double agreement = 0;
    for (std::size_t f = 0; f + 2 < m.mesh.indices.size(); f += 3) {
      const auto& p = m.mesh.positions;
      const auto* i = &m.mesh.indices[f];
      agreement += glm::dot(glm::cross(p[i[1]] - p[i[0]], p[i[2]] - p[i[0]]), m.mesh.normals[i[0]]) > 0 ? 1 : 0;
    }
    EXPECT_GT(agreement / double(m.mesh.triangle_count()), 0.999);

    const auto committed = paths::asset_dir() / "meshes" / asset.file_name;
    ASSERT_TRUE(std::filesystem::exists(committed)) << "run mesotile-assets to write " << committed;
    const scene::Scene c = scene::load_gltf(committed, options);
    ASSERT_EQ(c.meshes.size(), 1u);
    EXPECT_EQ(c.meshes[0].mesh.vertex_count(), m.mesh.vertex_count()) << "stale: rerun mesotile-assets";
    EXPECT_EQ(c.meshes[0].mesh.indices, m.mesh.indices) << "stale: rerun mesotile-assets";
    EXPECT_EQ(c.meshes[0].surface.topology.genus, asset.genus);
  }
}
