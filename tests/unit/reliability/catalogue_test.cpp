// docs/ERRORS.md's catalogue of bad inputs: each case names the entry it proves. Cases already
// proved by a module's own tests are listed in ERRORS.md with those tests instead.
#include "reliability.h"

#include <mesotile/core/config.h>
#include <mesotile/core/log.h>
#include <mesotile/geometry/surface.h>
#include <mesotile/material/bake_material.h>
#include <mesotile/material/material.h>
#include <mesotile/scene/gltf.h>
#include <mesotile/scene/scene_file.h>
#include <mesotile/vdm/atlas_file.h>
#include <mesotile/vdm/bake.h>
#include <mesotile/core/hash.h>
#include <mesotile/vdm/height_field.h>

#include <limits>

using namespace mesotile;
using test::error_of;

namespace {

const test::GltfMesh kQuad{{0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1}, {0, 0, 1, 0, 1, 1, 0, 1}, {0, 2, 1, 0, 3, 2}, ""};

fs::path gltf_file(const fs::path& dir, const std::string& name, const test::GltfMesh& m) {
  return test::write_text(dir / name, test::gltf_json(m));
}

}  // namespace

// --- files -----------------------------------------------------------------------------------

TEST(Catalogue, MissingFilesAreFileNotFound) {
  const fs::path dir = test::scratch("missing");
  EXPECT_EQ(error_of([&] { read_text_file(dir / "nothing.toml"); }), ErrorId::FileNotFound);
  EXPECT_EQ(error_of([&] { scene::load_gltf(dir / "nothing.glb"); }), ErrorId::FileNotFound);
  EXPECT_EQ(error_of([&] { read_image(dir / "nothing.png"); }), ErrorId::FileNotFound);
  EXPECT_EQ(error_of([&] { material::load_material(dir / "nothing.toml"); }), ErrorId::FileNotFound);
  EXPECT_EQ(error_of([&] { vdm::read_atlas_file(dir / "nothing.vdm"); }), ErrorId::FileNotFound);
  EXPECT_EQ(error_of([&] { scene::load_scene_file(dir / "nothing.toml"); }), ErrorId::FileNotFound);
}

TEST(Catalogue, UnreadableFilesAreFileUnreadable) {
  // A folder where a file is expected (root reads any mode bits, so permissions cannot be tested).
  const fs::path dir = test::scratch("unreadable");
  fs::create_directories(dir / "folder.toml");
  EXPECT_EQ(error_of([&] { material::load_material(dir / "folder.toml"); }), ErrorId::FileUnreadable);
  EXPECT_EQ(error_of([&] { scene::load_scene_file(dir / "folder.toml"); }), ErrorId::FileUnreadable);
  fs::create_directories(dir / "folder.vdm");
  EXPECT_EQ(error_of([&] { vdm::read_atlas_file(dir / "folder.vdm"); }), ErrorId::FileUnreadable);
}

TEST(Catalogue, UnwritablePathIsFileWriteFailed) {
  const fs::path dir = test::scratch("unwritable");
  test::write_text(dir / "a_file", "x");
  EXPECT_EQ(error_of([&] { write_file_atomic(dir / "a_file" / "out.bin", std::string_view("data")); }), ErrorId::FileWriteFailed);
}

TEST(Catalogue, UnknownImageWriterIsImageWriteOrUnsupported) {
  const fs::path dir = test::scratch("image_write");
  EXPECT_EQ(error_of([&] { write_png8(dir / "out.no-such-format", Image(2, 2, 1)); }), ErrorId::ImageWrite);
  EXPECT_EQ(error_of([&] { write_image(dir / "out.jpg", Image(2, 2, 1)); }), ErrorId::UnsupportedFormat);
}

// --- images ----------------------------------------------------------------------------------

TEST(Catalogue, ImageOfZeroSizeIsImageRead) {
  const fs::path dir = test::scratch("zero_image");
  EXPECT_EQ(error_of([&] { read_image(test::write_bytes(dir / "zero.png", test::png_header(0, 0))); }), ErrorId::ImageRead);
  EXPECT_EQ(error_of([&] { read_image(test::write_bytes(dir / "empty.png", {})); }), ErrorId::ImageRead);
}

TEST(Catalogue, ImageOfHugeSizeIsRefusedBeforeReading) {
  // 100000 x 100000 grey would be 37 GiB as float: refused from the header, with the size needed.
  const fs::path dir = test::scratch("huge_image");
  std::string what;
  EXPECT_EQ(error_of([&] { read_image(test::write_bytes(dir / "huge.png", test::png_header(100000, 100000))); }, &what),
            ErrorId::ImageRead);
  EXPECT_NE(what.find("100000 x 100000"), std::string::npos) << what;
  EXPECT_NE(what.find("MiB"), std::string::npos) << what;
}

TEST(Catalogue, TruncatedImageIsImageRead) {
  const fs::path dir = test::scratch("truncated_image");
  write_png8(dir / "ok.png", Image(64, 64, 3, 0.5f));
  auto bytes = read_binary_file(dir / "ok.png");
  bytes.resize(bytes.size() / 2);
  EXPECT_EQ(error_of([&] { read_image(test::write_bytes(dir / "half.png", bytes)); }), ErrorId::ImageRead);
}

TEST(Catalogue, HeightMapWithNanIsHeightMapInvalid) {
  const fs::path dir = test::scratch("nan_height");
  Image h(4, 4, 1, 0.5f);
  h.at(2, 1, 0) = std::numeric_limits<float>::quiet_NaN();
  write_exr(dir / "nan.exr", h);
  std::string what;
  EXPECT_EQ(error_of([&] { vdm::load_height_field(dir / "nan.exr", {}); }, &what), ErrorId::HeightMapInvalid);
  EXPECT_NE(what.find("(2, 1)"), std::string::npos) << what;
  h.at(2, 1, 0) = std::numeric_limits<float>::infinity();
  write_exr(dir / "inf.exr", h);
  EXPECT_EQ(error_of([&] { vdm::load_height_field(dir / "inf.exr", {}); }), ErrorId::HeightMapInvalid);
}

TEST(Catalogue, HeightMapWithoutTheChannelIsHeightMapInvalid) {
  const fs::path dir = test::scratch("channel");
  write_png8(dir / "grey.png", Image(4, 4, 1, 0.5f));
  vdm::HeightMapOptions options;
  options.channel = vdm::HeightChannel::A;
  EXPECT_EQ(error_of([&] { vdm::load_height_field(dir / "grey.png", options); }), ErrorId::HeightMapInvalid);
}

// --- glTF ------------------------------------------------------------------------------------

TEST(Catalogue, GltfAccessorPastItsBufferViewIsGltfInvalid) {
  const fs::path dir = test::scratch("gltf_range");
  test::GltfMesh m = kQuad;
  // Claim 5 vertices where the view holds 4: the accessor reads past its buffer view.
  std::string json = test::gltf_json(m);
  const std::string count = R"("type":"VEC3","count":4)";
  json.replace(json.find(count), count.size(), R"("type":"VEC3","count":5)");
  std::string what;
  EXPECT_EQ(error_of([&] { scene::load_gltf(test::write_text(dir / "range.gltf", json)); }, &what), ErrorId::GltfInvalid);
  EXPECT_NE(what.find("POSITION"), std::string::npos) << what;
}

TEST(Catalogue, GltfIndexPastTheVertexCountIsGltfInvalid) {
  const fs::path dir = test::scratch("gltf_indices");
  test::GltfMesh m = kQuad;
  m.indices[4] = 7;
  std::string what;
  EXPECT_EQ(error_of([&] { scene::load_gltf(gltf_file(dir, "indices.gltf", m)); }, &what), ErrorId::GltfInvalid);
  EXPECT_NE(what.find("index 4 is 7, past the vertex count 4"), std::string::npos) << what;
}

TEST(Catalogue, GltfMissingBufferIsGltfParse) {
  const fs::path dir = test::scratch("gltf_missing_buffer");
  std::string json = test::gltf_json(kQuad);
  const std::size_t a = json.find("data:application"), b = json.find('"', a);
  json.replace(a, b - a, "missing.bin");
  std::string what;
  EXPECT_EQ(error_of([&] { scene::load_gltf(test::write_text(dir / "missing.gltf", json)); }, &what), ErrorId::GltfParse);
  EXPECT_NE(what.find("missing.bin"), std::string::npos) << what;
}

TEST(Catalogue, GltfUnsupportedRequiredExtensionIsGltfUnsupported) {
  const fs::path dir = test::scratch("gltf_extension");
  test::GltfMesh m = kQuad;
  m.extra_json = R"(,"extensionsUsed":["KHR_draco_mesh_compression"],"extensionsRequired":["KHR_draco_mesh_compression"])";
  std::string what;
  EXPECT_EQ(error_of([&] { scene::load_gltf(gltf_file(dir, "draco.gltf", m)); }, &what), ErrorId::GltfUnsupported);
  EXPECT_NE(what.find("KHR_draco_mesh_compression"), std::string::npos) << what;
}

TEST(Catalogue, GltfNonFinitePositionIsGltfInvalid) {
  const fs::path dir = test::scratch("gltf_nan");
  test::GltfMesh m = kQuad;
  m.positions[4] = std::numeric_limits<float>::quiet_NaN();
  std::string json = test::gltf_json(m);
  // min/max print as "nan", which is not JSON: drop them (they are optional).
  const std::size_t a = json.find(R"(,"min")"), b = json.find(']', json.find(R"("max")"));
  json.erase(a, b + 1 - a);
  EXPECT_EQ(error_of([&] { scene::load_gltf(test::write_text(dir / "nan.gltf", json)); }), ErrorId::GltfInvalid);
}

TEST(Catalogue, GltfNodeCycleAndDepthAreGltfInvalid) {
  const fs::path dir = test::scratch("gltf_nodes");
  test::GltfMesh m = kQuad;
  std::string json = test::gltf_json(m);
  json.replace(json.find(R"("nodes":[{"mesh":0}])"), std::string(R"("nodes":[{"mesh":0}])").size(),
               R"("nodes":[{"mesh":0,"children":[1]},{"children":[0]}])");
  std::string what;
  EXPECT_EQ(error_of([&] { scene::load_gltf(test::write_text(dir / "cycle.gltf", json)); }, &what), ErrorId::GltfInvalid);
  EXPECT_NE(what.find("cycle"), std::string::npos) << what;
  // A chain of 5000 nodes: refused at 1024 levels instead of exhausting the stack.
  std::ostringstream nodes;
  nodes << R"("nodes":[)";
  for (int i = 0; i < 5000; ++i) nodes << (i ? "," : "") << R"({"children":[)" << i + 1 << "]}";
  nodes << R"(,{"mesh":0}])";
  json = test::gltf_json(m);
  json.replace(json.find(R"("nodes":[{"mesh":0}])"), std::string(R"("nodes":[{"mesh":0}])").size(), nodes.str());
  EXPECT_EQ(error_of([&] { scene::load_gltf(test::write_text(dir / "deep.gltf", json)); }, &what), ErrorId::GltfInvalid);
  EXPECT_NE(what.find("deeper than 1024"), std::string::npos) << what;
}

TEST(Catalogue, GltfImageClaimingHugeSizeIsRefusedBeforeDecoding) {
  const fs::path dir = test::scratch("gltf_huge_image");
  test::write_bytes(dir / "huge.png", test::png_header(60000, 60000));
  test::GltfMesh m = kQuad;
  m.extra_json = R"(,"images":[{"uri":"huge.png"}],"textures":[{"source":0}])";
  std::string what;
  EXPECT_EQ(error_of([&] { scene::load_gltf(gltf_file(dir, "huge_image.gltf", m)); }, &what), ErrorId::GltfParse);
  EXPECT_NE(what.find("60000 x 60000"), std::string::npos) << what;
}

// --- meshes: a warning, still loaded (and rendered) ------------------------------------------

TEST(Catalogue, MeshWithoutUvsLoadsButCannotCarryAVdmMaterial) {
  const fs::path dir = test::scratch("mesh_no_uv");
  test::GltfMesh m = kQuad;
  m.uvs.clear();
  const scene::Scene s = scene::load_gltf(gltf_file(dir, "no_uv.gltf", m));
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_FALSE(s.meshes[0].surface.has_uvs);
  EXPECT_EQ(error_of([&] { geometry::require_vdm_attributes(s.meshes[0].mesh, "no_uv"); }), ErrorId::MeshInvalid);
}

TEST(Catalogue, MeshWithDegenerateUvsLoadsWithFiniteFrames) {
  const fs::path dir = test::scratch("mesh_degenerate_uv");
  test::GltfMesh m = kQuad;
  m.uvs.assign(8, 0.5f);  // every vertex at the same UV: no UV gradient anywhere
  const scene::Scene s = scene::load_gltf(gltf_file(dir, "degenerate_uv.gltf", m));
  ASSERT_EQ(s.meshes.size(), 1u);
  for (const auto& t : s.meshes[0].mesh.tangents)
    EXPECT_TRUE(std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.z) && std::isfinite(t.w));
  for (float v : s.meshes[0].mesh.tile_scales) EXPECT_TRUE(std::isfinite(v));
}

TEST(Catalogue, OpenMeshWarnsAndLoads) {
  const fs::path dir = test::scratch("mesh_open");
  log::Capture capture;
  const scene::Scene s = scene::load_gltf(gltf_file(dir, "open.gltf", kQuad));
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_FALSE(s.meshes[0].surface.topology.closed());
  EXPECT_TRUE(capture.contains("open (")) << capture.text();
  EXPECT_TRUE(capture.contains("still loads and renders")) << capture.text();
}

TEST(Catalogue, NonManifoldMeshWarnsAndLoads) {
  const fs::path dir = test::scratch("mesh_non_manifold");
  // Three triangles on the edge (0, 1): a fin.
  const test::GltfMesh m{{0, 0, 0, 1, 0, 0, 0.5f, 1, 0, 0.5f, -1, 0, 0.5f, 0, 1},
                         {0, 0, 1, 0, 0.5f, 1, 0.5f, 0, 0.5f, 0.5f},
                         {0, 1, 2, 1, 0, 3, 0, 1, 4},
                         ""};
  log::Capture capture;
  const scene::Scene s = scene::load_gltf(gltf_file(dir, "fin.gltf", m));
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_FALSE(s.meshes[0].surface.topology.manifold());
  EXPECT_TRUE(capture.contains("non-manifold")) << capture.text();
}

// --- materials -------------------------------------------------------------------------------

TEST(Catalogue, MaterialUnknownKeyNegativeDepthAndNan) {
  const fs::path dir = test::scratch("material_keys");
  test::write_height_map(dir / "h.png");
  std::string what;
  EXPECT_EQ(error_of([&] { material::parse_material("[mesostructure]\nheight_map = \"h.png\"\ndepht = 0.1\n", dir / "m.toml"); }, &what),
            ErrorId::ConfigUnknownKey);
  EXPECT_NE(what.find("mesostructure.depht"), std::string::npos) << what;
  EXPECT_NE(what.find("mesostructure.depth"), std::string::npos) << what;  // the keys it could have meant
  EXPECT_EQ(error_of([&] { material::parse_material("[mesostructure]\nheight_map = \"h.png\"\ndepth = -0.1\n", dir / "m.toml"); }, &what),
            ErrorId::ConfigRange);
  EXPECT_NE(what.find("m.toml:3"), std::string::npos) << what;
  EXPECT_EQ(error_of([&] { material::parse_material("[mesostructure]\nheight_map = \"h.png\"\ndepth = nan\n", dir / "m.toml"); }),
            ErrorId::ConfigRange);
  EXPECT_EQ(error_of([&] {
              material::parse_material("[mesostructure]\nheight_map = \"h.png\"\n[textures]\nbase_color = [nan, 0, 0]\n", dir / "m.toml");
            }),
            ErrorId::ConfigRange);
  EXPECT_EQ(error_of([&] { material::parse_material("[mesostructure\nheight_map = 1\n", dir / "m.toml"); }), ErrorId::ParseError);
  EXPECT_EQ(error_of([&] { material::parse_material("[mesostructure]\ndepth = 0.1\n", dir / "m.toml"); }), ErrorId::ConfigMissingKey);
  EXPECT_EQ(error_of([&] { material::parse_material("[mesostructure]\nheight_map = 3\n", dir / "m.toml"); }), ErrorId::ConfigType);
}

TEST(Catalogue, AbsurdResolutionIsRefusedByTheMemoryBudgetWithTheSizeNeeded) {
  const fs::path dir = test::scratch("material_budget");
  test::write_height_map(dir / "h.png", 64);
  const auto m = material::parse_material(
      "[mesostructure]\nheight_map = \"h.png\"\n[bake]\ntexels = 2048\npolar_angles = 64\nazimuths = 256\ncurvatures = 65\n",
      dir / "absurd.toml");
  material::BakeRequest request;
  request.out_dir = dir / "out";
  std::string what;
  EXPECT_EQ(error_of([&] { material::bake_material(m, request); }, &what), ErrorId::MemoryBudget);
  EXPECT_NE(what.find("absurd.toml"), std::string::npos) << what;
  EXPECT_NE(what.find(" needs "), std::string::npos) << what;  // the size it would need
  EXPECT_NE(what.find("lower bake.texels"), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(dir / "out" / "absurd.vdm"));
}

TEST(Catalogue, BadBakeParameterIsInvalidValue) {
  const vdm::HeightField field(2, 2, {0.f, 1.f, 1.f, 0.f});
  vdm::BakeParameters p;
  p.texels = 0;
  EXPECT_EQ(error_of([&] { vdm::bake_table(field, p); }), ErrorId::InvalidValue);
}

TEST(Catalogue, SceneFileNanAndUnknownKey) {
  const fs::path dir = test::scratch("scene_file");
  const std::string object = "[[objects]]\ngltf = \"q.gltf\"\n";
  gltf_file(dir, "q.gltf", kQuad);
  EXPECT_EQ(error_of([&] { scene::parse_scene_file("clear_color = [nan, 0, 0]\n" + object, dir / "s.toml"); }), ErrorId::ConfigRange);
  EXPECT_EQ(error_of([&] { scene::parse_scene_file("colour = 1\n" + object, dir / "s.toml"); }), ErrorId::ConfigUnknownKey);
  EXPECT_EQ(error_of([&] { scene::parse_scene_file("[[objects]]\ngltf = \"absent.glb\"\n", dir / "s.toml"); }), ErrorId::FileNotFound);
  EXPECT_EQ(error_of([&] { scene::parse_scene_file("name = \"x\"\n", dir / "s.toml"); }), ErrorId::ConfigMissingKey);
}

// --- atlas files: refused whole, then rebaked ------------------------------------------------

class AtlasFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratch(::testing::UnitTest::GetInstance()->current_test_info()->name());
    test::write_height_map(dir_ / "h.png");
    material_ = material::parse_material(
        "[mesostructure]\nheight_map = \"h.png\"\n[bake]\ntexels = 8\npolar_angles = 4\nazimuths = 4\ncurvatures = 3\nrank = 2\n",
        dir_ / "m.toml");
    request_.out_dir = dir_ / "out";
    request_.threads = 2;
    atlas_ = material::bake_material(material_, request_).atlas;
    good_ = read_binary_file(atlas_);
  }
  // The damaged file is refused with `id`, and the next bake replaces it with a complete one.
  void expect_refused_then_rebaked(const std::vector<std::uint8_t>& damaged, ErrorId id) {
    test::write_bytes(atlas_, damaged);
    EXPECT_EQ(error_of([&] { vdm::read_atlas_file(atlas_); }), id);
    const material::BakeOutcome again = material::bake_material(material_, request_);
    EXPECT_FALSE(again.cache_hit);
    EXPECT_EQ(read_binary_file(atlas_), good_);  // the bake is deterministic
    EXPECT_NO_THROW(vdm::read_atlas_file(atlas_));
  }
  fs::path dir_, atlas_;
  material::Material material_;
  material::BakeRequest request_;
  std::vector<std::uint8_t> good_;
};

TEST_F(AtlasFiles, TruncatedIsCorruptAndRebaked) {
  auto bytes = good_;
  bytes.resize(bytes.size() - 100);
  expect_refused_then_rebaked(bytes, ErrorId::AtlasCorrupt);
  expect_refused_then_rebaked({good_.begin(), good_.begin() + 40}, ErrorId::AtlasCorrupt);  // inside the header
  expect_refused_then_rebaked({}, ErrorId::AtlasCorrupt);
}

TEST_F(AtlasFiles, CorruptedByteIsCorruptAndRebaked) {
  auto bytes = good_;
  bytes[bytes.size() - 10] ^= 0x40;  // data
  expect_refused_then_rebaked(bytes, ErrorId::AtlasCorrupt);
  bytes = good_;
  bytes[60] ^= 0x01;  // header
  expect_refused_then_rebaked(bytes, ErrorId::AtlasCorrupt);
}

TEST_F(AtlasFiles, WrongVersionIsAtlasVersionAndRebaked) {
  std::string text(good_.begin(), good_.end());
  const std::string key = "format_version = ";
  const std::size_t at = text.find(key) + key.size();
  text.replace(at, text.find('\n', at) - at, "999");
  expect_refused_then_rebaked({text.begin(), text.end()}, ErrorId::AtlasVersion);
}

TEST_F(AtlasFiles, HugeDimensionsWithValidChecksumsAreCorruptNotAllocated) {
  // A header claiming 65536 x 65536 texels x 4096^3 samples, checksums made valid: refused from
  // the data size it would need, never allocated.
  std::string text(good_.begin(), good_.end());
  for (const char* key : {"nx = ", "ny = "}) {
    const std::size_t at = text.find(key) + std::strlen(key);
    text.replace(at, text.find('\n', at) - at, "65536");
  }
  const std::string end = "end_header\n";
  const std::size_t e = text.find(end);
  const std::string data = text.substr(e + end.size());
  std::string header = text.substr(0, text.find("header_checksum = "));
  char sum[17];
  std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(mesotile::Hasher().bytes(header.data(), header.size()).digest()));
  text = header + "header_checksum = " + sum + "\n" + end + data;
  test::write_bytes(atlas_, {text.begin(), text.end()});
  std::string what;
  EXPECT_EQ(error_of([&] { vdm::read_atlas_file(atlas_); }, &what), ErrorId::AtlasCorrupt);
  EXPECT_NE(what.find("more data than the file has"), std::string::npos) << what;
}
