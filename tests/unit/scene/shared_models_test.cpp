// Every third-party model in ../shared/assets/models loads with the counts LICENSES.md states and
// is closed after welding; skipped (saying why) when the shared assets are absent.
#include <mesotile/core/error.h>
#include <mesotile/core/file.h>
#include <mesotile/core/paths.h>
#include <mesotile/geometry/curvature.h>
#include <mesotile/scene/gltf.h>

#include <gtest/gtest.h>

using namespace mesotile;
using namespace mesotile::scene;

namespace {

struct ModelCase {
  const char* file;
  std::size_t triangles;  // from LICENSES.md
  int genus;
  bool has_uvs;
};

std::optional<fs::path> shared(const std::string& relative) {
  const auto dir = paths::shared_asset_dir();
  if (!dir) return std::nullopt;
  return *dir / relative;
}

#define SKIP_WITHOUT_SHARED_ASSETS(var, relative)                                                        \
  const auto var = shared(relative);                                                                     \
  if (!var) GTEST_SKIP() << "../shared/assets is absent (fresh clone): third-party models not available"

GltfOptions quiet() {
  GltfOptions o;
  o.surface.warn = false;
  return o;
}

}  // namespace

TEST(SharedModels, EveryModelLoadsClosedWithTheDocumentedTriangleCount) {
  const ModelCase cases[] = {
      {"models/Box.glb", 12, 0, false},
      {"models/textured_unit_cube.gltf", 12, 0, true},
      {"models/geosphere.gltf", 1280, 0, true},
      {"models/torusknot.gltf", 2880, 1, true},
      {"models/Fox.glb", 576, 0, true},
      {"models/ClearcoatWicker.glb", 0, 0, true},  // count not documented: checked > 0
      {"models/spot/spot_triangulated.gltf", 5856, 0, true},
  };
  for (const ModelCase& c : cases) {
    SKIP_WITHOUT_SHARED_ASSETS(path, c.file);
    SCOPED_TRACE(c.file);
    const Scene s = load_gltf(*path, quiet());
    ASSERT_FALSE(s.meshes.empty());
    std::size_t triangles = 0;
    geometry::Topology total;
    for (const MeshInstance& m : s.meshes) {
      triangles += m.mesh.triangle_count();
      EXPECT_EQ(m.surface.has_uvs, c.has_uvs) << m.name;
      EXPECT_TRUE(m.surface.topology.closed()) << m.name << ": " << m.surface.topology.summary();
      EXPECT_TRUE(m.surface.topology.manifold()) << m.name << ": " << m.surface.topology.summary();
      total.genus += m.surface.topology.genus;
      ASSERT_EQ(m.mesh.curvatures.size(), m.mesh.vertex_count());
      ASSERT_EQ(m.mesh.tangents.size(), m.mesh.vertex_count());
      for (std::size_t v = 0; v < m.mesh.vertex_count(); ++v)
        ASSERT_NEAR(glm::dot(glm::vec3(m.mesh.tangents[v]), m.mesh.normals[v]), 0.0f, 1e-4f) << m.name << " vertex " << v;
    }
    if (c.triangles > 0) EXPECT_EQ(triangles, c.triangles);
    else EXPECT_GT(triangles, 0u);
    EXPECT_EQ(total.genus, c.genus);
  }
}

TEST(SharedModels, FoxGetsFlatNormalsAndBoxRefusesAVdmMaterial) {
  SKIP_WITHOUT_SHARED_ASSETS(fox_path, "models/Fox.glb");
  const Scene fox = load_gltf(*fox_path, quiet());
  ASSERT_EQ(fox.meshes.size(), 1u);
  EXPECT_TRUE(fox.meshes[0].flat_normals_generated);
  const auto& m = fox.meshes[0].mesh;
  EXPECT_EQ(m.vertex_count(), 3 * m.triangle_count()) << "flat normals: three vertices per triangle";

  const Scene box = load_gltf(*shared("models/Box.glb"), quiet());
  ASSERT_FALSE(box.meshes.empty());
  try {
    geometry::require_vdm_attributes(box.meshes[0].mesh, box.meshes[0].name);
    ADD_FAILURE() << "Box.glb has no UVs; binding a VDM material must fail";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::MeshInvalid);
    EXPECT_NE(std::string(e.what()).find("texture coordinates"), std::string::npos) << e.what();
  }
}

TEST(SharedModels, SphereLikeModelsHaveCurvatureNearOneOverTheirRadius) {
  SKIP_WITHOUT_SHARED_ASSETS(path, "models/geosphere.gltf");
  const Scene s = load_gltf(*path, quiet());
  ASSERT_EQ(s.meshes.size(), 1u);
  const auto& m = s.meshes[0].mesh;
  const float r = m.bounds().radius() / std::sqrt(3.0f);  // bounding-sphere radius of the box = r sqrt 3
  const auto& report = s.meshes[0].surface;
  // An icosphere of 1280 triangles: both principal curvatures within 10% of 1/r at the median.
  EXPECT_NEAR(report.k1.median * r, 1.0f, 0.1f);
  EXPECT_NEAR(report.k2.median * r, 1.0f, 0.1f);
}

TEST(SharedModels, GeneratedTangentsMatchTheSuppliedOnesOfNormalTangentMirrorTest) {
  // NormalTangentMirrorTest supplies tangents (its README: a renderer ignoring them shows the
  // "supplied-tangents-ignored" picture). Frames generated from UV gradients must agree with
  // them, including the handedness w on the mirrored cells; otherwise its normal-mapped quads would
  // not match the real geometry beside them.
  SKIP_WITHOUT_SHARED_ASSETS(path, "reference/NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
  GltfOptions supplied = quiet();
  supplied.load_images = false;
  GltfOptions generated = supplied;
  generated.surface.keep_mesh_tangents = false;
  const Scene a = load_gltf(*path, supplied), b = load_gltf(*path, generated);
  ASSERT_EQ(a.meshes.size(), 1u);
  ASSERT_TRUE(a.meshes[0].file_tangents);
  const auto& ma = a.meshes[0].mesh;
  const auto& mb = b.meshes[0].mesh;
  ASSERT_EQ(ma.vertex_count(), mb.vertex_count()) << "no handedness splits needed: the file already splits them";
  std::size_t agree = 0, mirrored = 0, handedness_match = 0;
  for (std::size_t v = 0; v < ma.vertex_count(); ++v) {
    if (ma.tangents[v].w < 0) ++mirrored;
    if (ma.tangents[v].w == mb.tangents[v].w) ++handedness_match;
    if (glm::dot(glm::vec3(ma.tangents[v]), glm::vec3(mb.tangents[v])) > std::cos(glm::radians(10.0f))) ++agree;
  }
  EXPECT_GT(mirrored, 50u) << "the model has mirrored charts";
  EXPECT_EQ(handedness_match, ma.vertex_count());
  EXPECT_GE(double(agree), 0.98 * double(ma.vertex_count())) << "tangents within 10 degrees";
}
