// glTF loading on the hand-written fixtures in tests/fixtures/gltf (make_fixtures.py).
#include <mesotile/core/error.h>
#include <mesotile/core/file.h>
#include <mesotile/core/log.h>
#include <mesotile/geometry/procedural.h>
#include <mesotile/scene/gltf.h>

#include <gtest/gtest.h>

using namespace mesotile;
using namespace mesotile::scene;

namespace {

fs::path fixture(const std::string& name) { return fs::path(MESOTILE_TEST_SOURCE_DIR) / "fixtures" / "gltf" / name; }

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(MESOTILE_TEST_BINARY_DIR) / "scratch" / "gltf_test";
  fs::create_directories(dir);
  return dir / name;
}

GltfOptions quiet() {
  GltfOptions o;
  o.surface.warn = false;
  return o;
}

// Loads `name`, expecting an Error with `id` whose text names `element` and the file.
void expect_error(const fs::path& path, ErrorId id, const std::string& element) {
  try {
    load_gltf(path, quiet());
    ADD_FAILURE() << path << " loaded without error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), id) << e.what();
    EXPECT_EQ(e.file(), path.string()) << e.what();
    EXPECT_NE(std::string(e.what()).find(element), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Gltf, QuantizedStripWithHierarchyMaterialCameraAndLight) {
  const Scene s = load_gltf(fixture("quantized_strip.gltf"), quiet());
  ASSERT_EQ(s.meshes.size(), 1u);
  const MeshInstance& m = s.meshes[0];
  EXPECT_EQ(m.name, "quad");
  EXPECT_EQ(m.mesh.triangle_count(), 2u) << "strip of 4 vertices";
  // SHORT positions 0..1000 scaled by the node matrix (0.001, then +1 x) and the parent (+1 z).
  const geometry::Bounds b = s.bounds();
  EXPECT_NEAR(b.min.x, 1.0f, 1e-6f);
  EXPECT_NEAR(b.max.x, 2.0f, 1e-6f);
  EXPECT_NEAR(b.max.y, 1.0f, 1e-6f);
  EXPECT_NEAR(b.min.z, 1.0f, 1e-6f);
  // Normalized BYTE normals (127 -> 1) and UNSIGNED_SHORT UVs (65535 -> 1).
  for (const auto& n : m.mesh.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
  float max_u = 0;
  for (const auto& uv : m.mesh.uvs) max_u = std::max(max_u, uv.x);
  EXPECT_FLOAT_EQ(max_u, 1.0f);
  // Both strip triangles face +Z (the strip's alternating winding was undone).
  for (std::size_t f = 0; f < 2; ++f) {
    const auto& p = m.mesh.positions;
    const auto& i = m.mesh.indices;
    EXPECT_GT(glm::cross(p[i[3 * f + 1]] - p[i[3 * f]], p[i[3 * f + 2]] - p[i[3 * f]]).z, 0.0f);
  }
  EXPECT_TRUE(m.surface.tangents_generated);
  EXPECT_FALSE(m.surface.topology.closed());
  EXPECT_NEAR(m.mesh.tile_scales[0], 1.0f, 1e-5f) << "1 m per UV unit";

  ASSERT_EQ(s.materials.size(), 1u);
  const Material& mat = s.materials[0];
  EXPECT_EQ(mat.name, "bricks_wall");
  EXPECT_EQ(mat.mesotile_material, "bricks");
  EXPECT_FLOAT_EQ(mat.base_color.y, 0.25f);
  EXPECT_FLOAT_EQ(mat.roughness, 0.75f);
  EXPECT_TRUE(mat.normal_texture.present());
  EXPECT_FLOAT_EQ(mat.normal_scale, 0.5f);
  ASSERT_TRUE(mat.normal_texture.has_transform);
  EXPECT_FLOAT_EQ(mat.normal_texture.transform.offset.x, 0.25f);
  EXPECT_FLOAT_EQ(mat.normal_texture.transform.rotation, 0.5f);
  EXPECT_FLOAT_EQ(mat.normal_texture.transform.scale.x, 4.0f);
  ASSERT_EQ(s.images.size(), 1u);
  EXPECT_EQ(s.images[0].width, 1);
  ASSERT_GE(s.images[0].pixels.size(), 3u);
  EXPECT_EQ(s.images[0].pixels[2], 255);

  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(s.cameras[0].name, "front");
  EXPECT_NEAR(s.cameras[0].camera.eye.z, 5.0f, 1e-6f);
  EXPECT_NEAR(s.cameras[0].camera.target.z, 4.0f, 1e-6f) << "looks along -Z";
  EXPECT_NEAR(s.cameras[0].camera.fov_y_degrees, 45.0f, 1e-4f);
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.lights[0].name, "sun");
  EXPECT_EQ(s.lights[0].type, Light::Type::Directional);
  EXPECT_FLOAT_EQ(s.lights[0].intensity, 3.0f);
  // Rotated -90 degrees about X: the node's -Z (light travel) points down, so "toward the light" is +Y.
  EXPECT_NEAR(s.lights[0].direction.y, 1.0f, 1e-5f);
}

TEST(Gltf, TextureTransformMatrixFollowsTheExtension) {
  TextureTransform t;
  t.offset = {0.5f, 0.0f};
  t.rotation = 1.5707963f;
  t.scale = {2.0f, 2.0f};
  // KHR_texture_transform: rotation matrix [[cos, sin], [-sin, cos]]: (1, 0) -> (0, -1) * 2 + offset.
  const glm::vec3 uv = t.matrix() * glm::vec3(1, 0, 1);
  EXPECT_NEAR(uv.x, 0.5f, 1e-5f);
  EXPECT_NEAR(uv.y, -2.0f, 1e-5f);
}

TEST(Gltf, FanIsConvertedPointsAreSkippedWithAWarningAndFlatNormalsMade) {
  log::Capture capture;
  const Scene s = load_gltf(fixture("fan_and_points.gltf"), quiet());
  ASSERT_EQ(s.meshes.size(), 1u) << "the points primitive is skipped";
  EXPECT_TRUE(capture.contains("meshes[0].primitives[1]")) << capture.text();
  const MeshInstance& m = s.meshes[0];
  EXPECT_EQ(m.mesh.triangle_count(), 4u);
  EXPECT_TRUE(m.flat_normals_generated);
  for (std::size_t f = 0; f < 4; ++f) {
    const auto& i = m.mesh.indices;
    const glm::vec3 n = glm::normalize(glm::cross(m.mesh.positions[i[3 * f + 1]] - m.mesh.positions[i[3 * f]],
                                                  m.mesh.positions[i[3 * f + 2]] - m.mesh.positions[i[3 * f]]));
    for (int j = 0; j < 3; ++j) EXPECT_GT(glm::dot(m.mesh.normals[i[3 * f + j]], n), 0.99999f);
  }
}

TEST(Gltf, EachMalformedFileGivesItsDocumentedError) {
  expect_error(fixture("bad_accessor_range.gltf"), ErrorId::GltfInvalid, "meshes[0].primitives[0].attributes.POSITION");
  // tinygltf itself checks accessor indices while parsing: a parse error with its message.
  expect_error(fixture("bad_accessor_index.gltf"), ErrorId::GltfParse, "indices accessor out of bounds");
  expect_error(fixture("index_past_vertex_count.gltf"), ErrorId::GltfInvalid, "meshes[0].primitives[1].indices");
  expect_error(fixture("missing_bin.gltf"), ErrorId::GltfParse, "missing.bin");
  expect_error(fixture("unsupported_extension.gltf"), ErrorId::GltfUnsupported, "KHR_draco_mesh_compression");
  expect_error(fixture("not_json.gltf"), ErrorId::GltfParse, "");
  expect_error(fixture("no_such_file.gltf"), ErrorId::FileNotFound, "");
}

TEST(Gltf, WrittenGlbRoundTripsAndATruncatedOneIsAParseError) {
  const geometry::TriangleMesh torus = geometry::make_torus(1.0f, 0.3f, 32, 16, 4, 1);
  const fs::path path = scratch("torus.glb");
  write_glb(path, torus, "gltf_test");
  const Scene s = load_gltf(path, quiet());
  ASSERT_EQ(s.meshes.size(), 1u);
  const geometry::TriangleMesh& m = s.meshes[0].mesh;
  EXPECT_EQ(m.vertex_count(), torus.vertex_count());
  EXPECT_EQ(m.indices, torus.indices);
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    EXPECT_EQ(m.positions[v], torus.positions[v]);
    EXPECT_EQ(m.uvs[v], torus.uvs[v]);
  }
  EXPECT_TRUE(s.meshes[0].file_tangents);
  EXPECT_EQ(s.meshes[0].surface.topology.genus, 1);

  const auto bytes = read_binary_file(path);
  for (std::size_t keep : {std::size_t(10), bytes.size() / 2, bytes.size() - 7}) {
    const fs::path cut = scratch("truncated.glb");
    write_file_atomic(cut, std::span<const std::uint8_t>(bytes.data(), keep));
    expect_error(cut, ErrorId::GltfParse, "");
  }
}

TEST(Gltf, SubdivisionOnLoadRefinesEveryMesh) {
  const geometry::TriangleMesh torus = geometry::make_torus(1.0f, 0.3f, 16, 8, 2, 1);
  const fs::path path = scratch("coarse_torus.glb");
  write_glb(path, torus);
  GltfOptions o = quiet();
  o.subdivision_level = 2;
  const Scene s = load_gltf(path, o);
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].mesh.triangle_count(), torus.triangle_count() * 16);
  EXPECT_TRUE(s.meshes[0].surface.topology.closed());
  EXPECT_EQ(s.meshes[0].surface.topology.genus, 1);
}

namespace {
// A one-triangle .gltf (its buffer a data URI) with the given mesh and asset extras, as JSON text.
fs::path triangle_gltf(const std::string& name, const std::string& mesh_extras, const std::string& asset_extras = "") {
  const std::string text =
      "{\"asset\":{\"version\":\"2.0\"" + (asset_extras.empty() ? "" : ",\"extras\":" + asset_extras) + "},"
      "\"scene\":0,\"scenes\":[{\"nodes\":[0,1]}],\"nodes\":[{\"mesh\":0},{\"mesh\":1}],"
      "\"meshes\":[{\"name\":\"a\",\"primitives\":[{\"attributes\":{\"POSITION\":0}}]" +
      (mesh_extras.empty() ? "" : ",\"extras\":" + mesh_extras) + "},"
      "{\"name\":\"b\",\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],"
      "\"buffers\":[{\"byteLength\":36,\"uri\":\"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA\"}],"
      "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}],"
      "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[1,1,0]}]}";
  const fs::path path = scratch(name);
  write_file_atomic(path, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  return path;
}
}  // namespace

TEST(Gltf, TilingHintRoundTripsThroughWriteGlb) {
  const geometry::TriangleMesh torus = geometry::make_torus(1.0f, 0.3f, 16, 8, 2, 1);
  for (const auto mode : {tiling::TilingMode::Uv, tiling::TilingMode::Auto}) {
    GlbWriteOptions options;
    options.generator = "gltf_test";
    options.tiling_hint = mode;
    const fs::path path = scratch(std::string("hinted_") + tiling::tiling_mode_name(mode) + ".glb");
    write_glb(path, torus, options);
    const Scene s = load_gltf(path, quiet());
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.meshes[0].tiling_hint, mode);
    EXPECT_EQ(s.meshes[0].mesh.indices, torus.indices) << "the hint changes nothing else";
  }
  const fs::path plain = scratch("unhinted.glb");
  write_glb(plain, torus, "gltf_test");
  EXPECT_FALSE(load_gltf(plain, quiet()).meshes[0].tiling_hint) << "no extras: no hint (the loader's default applies)";
}

TEST(Gltf, TilingHintOfTheMeshOverridesTheAssetsAndABadOneIsAnError) {
  const Scene s = load_gltf(triangle_gltf("hint_mesh_over_asset.gltf", "{\"mesotile_tiling\":\"auto\"}", "{\"mesotile_tiling\":\"uv\"}"), quiet());
  ASSERT_EQ(s.meshes.size(), 2u);
  EXPECT_EQ(s.meshes[0].tiling_hint, tiling::TilingMode::Auto) << "mesh a's own hint";
  EXPECT_EQ(s.meshes[1].tiling_hint, tiling::TilingMode::Uv) << "mesh b has none: the asset's";
  const Scene other = load_gltf(triangle_gltf("hint_other_extras.gltf", "{\"mesotile_material\":\"bricks\"}"), quiet());
  EXPECT_FALSE(other.meshes[0].tiling_hint) << "other extras are no hint";

  expect_error(triangle_gltf("hint_bad_value.gltf", "{\"mesotile_tiling\":\"UV\"}"), ErrorId::GltfInvalid,
               "meshes[0].extras.mesotile_tiling: \"UV\" is not a tiling mode");
  expect_error(triangle_gltf("hint_bad_type.gltf", "{\"mesotile_tiling\":1}"), ErrorId::GltfInvalid,
               "meshes[0].extras.mesotile_tiling: is not a string");
  expect_error(triangle_gltf("hint_bad_asset.gltf", "", "{\"mesotile_tiling\":\"atlas\"}"), ErrorId::GltfInvalid,
               "asset.extras.mesotile_tiling");
  try {
    load_gltf(triangle_gltf("hint_expected.gltf", "{\"mesotile_tiling\":\"none\"}"), quiet());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("\"auto\" or \"uv\""), std::string::npos) << "says what is allowed: " << e.what();
  }
}

TEST(Gltf, GeneratedMeshesSayWhichTileCoordinatesTheyMeasureBestWith) {
  // assets/meshes/*.glb (mesotile-assets) carry this hint (scene/scene_file.h): uv where their
  // UVs measure better for tiling (geometry::ProceduralAsset::uv_for_tiling), auto elsewhere.
  const fs::path dir = fs::path(MESOTILE_TEST_SOURCE_DIR) / ".." / "assets" / "meshes";
  GltfOptions o = quiet();
  o.prepare_surfaces = false;
  int n = 0, uv = 0;
  for (const auto& asset : geometry::procedural_assets()) {
    const Scene s = load_gltf(dir / asset.file_name, o);
    const auto expected = asset.uv_for_tiling ? tiling::TilingMode::Uv : tiling::TilingMode::Auto;
    for (const auto& m : s.meshes) EXPECT_EQ(m.tiling_hint, expected) << asset.file_name << ": rerun mesotile-assets";
    ++n;
    uv += asset.uv_for_tiling;
  }
  EXPECT_EQ(n, 9);
  EXPECT_EQ(uv, 1) << "the rounded box alone keeps its UVs (docs/TILING.md \"Using it\")";
}
