// Texture maps for every PBR input (textures.*_map, orm_map, normal_convention, "model"), their
// errors and --explain; and mesotile-bake --import on texture sets named as ambientCG, Poly Haven
// and plainly, each on fixtures written here, each written file loaded back as a material.
#include "scratch.h"

#include <mesotile/core/error.h>
#include <mesotile/material/import.h>
#include <mesotile/material/material.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

using namespace mesotile;
using namespace mesotile::material;

namespace {

// A small image in any format OpenImageIO writes, `bits` per channel (8, 16, or 32 = float).
void write_fixture(const fs::path& path, int channels = 1, int bits = 8, int size = 8, int height = 0) {
  const int h = height ? height : size;
  const OIIO::TypeDesc type = bits == 32 ? OIIO::TypeDesc::FLOAT : bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8;
  std::vector<float> pixels(std::size_t(size) * std::size_t(h) * std::size_t(channels));
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = float((i * 37) % 101) / 100.0f;
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out) << path;
  ASSERT_TRUE(out->open(path.string(), OIIO::ImageSpec(size, h, channels, type))) << out->geterror();
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data())) << out->geterror();
  out->close();
}

Material load_text(const fs::path& dir, const std::string& text) { return load_material(test::write_text(dir / "m.toml", text)); }

struct Failure {
  ErrorId id = ErrorId::InvalidValue;
  int line = 0;
  std::string text;
};
Failure failure(const fs::path& dir, const std::string& text) {
  try {
    load_text(dir, text);
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), (dir / "m.toml").string());
    return {e.id(), e.line(), e.what()};
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

const std::string kHeader = "[mesostructure]\nheight_map = \"h.png\"\n[textures]\n";  // lines 1-3

const ImportedFile* placed(const ImportResult& r, const std::string& role) {
  for (const auto& p : r.placed)
    if (p.role == role) return &p;
  return nullptr;
}
bool unplaced(const ImportResult& r, const std::string& file) {
  return std::any_of(r.unplaced.begin(), r.unplaced.end(), [&](const std::string& u) { return u.rfind(file + ":", 0) == 0; });
}

}  // namespace

TEST(PbrMaps, WithoutTheNewKeysEverythingIsAsBefore) {
  const fs::path dir = test::material_scratch("pbr_defaults");
  const Material m = load_text(dir, kHeader);
  for (PbrInput i : {PbrInput::Occlusion, PbrInput::Roughness, PbrInput::Metallic}) EXPECT_FALSE(pbr_map(m, i).present());
  EXPECT_DOUBLE_EQ(m.textures.roughness, 0.6);
  EXPECT_DOUBLE_EQ(m.textures.metallic, 0.0);
  EXPECT_DOUBLE_EQ(m.textures.occlusion_strength, 1.0);
  EXPECT_EQ(m.textures.normal_convention, NormalConvention::OpenGL);
  EXPECT_FALSE(m.textures.albedo_from_model || m.textures.normal_from_model || m.textures.orm_from_model);
  EXPECT_EQ(m.textures.base_color[0], 0.8);
}

TEST(PbrMaps, OwnMapsReadTheirChannelAndTheScalarBecomesTheirFactor) {
  const fs::path dir = test::material_scratch("pbr_own");
  write_fixture(dir / "rough.png");
  write_fixture(dir / "mask.png", 3);
  const Material m = load_text(dir, kHeader +
                                        "roughness_map = \"rough.png\"\nmetallic_map = \"mask.png\"\nmetallic_channel = \"g\"\n"
                                        "occlusion_map = \"mask.png\"\nocclusion_channel = \"b\"\nocclusion_strength = 0.5\n");
  EXPECT_EQ(pbr_map(m, PbrInput::Roughness).file, (dir / "rough.png").lexically_normal());
  EXPECT_EQ(pbr_map(m, PbrInput::Roughness).channel, 0);
  EXPECT_EQ(pbr_map(m, PbrInput::Metallic).channel, 1);
  EXPECT_EQ(pbr_map(m, PbrInput::Occlusion).channel, 2);
  EXPECT_DOUBLE_EQ(m.textures.roughness, 1.0) << "with a map the scalar is glTF's factor, 1: the map alone";
  EXPECT_DOUBLE_EQ(m.textures.metallic, 1.0);
  EXPECT_DOUBLE_EQ(m.textures.occlusion_strength, 0.5);
}

TEST(PbrMaps, PackedMapInGltfOrderOrAsItsChannelsSay) {
  const fs::path dir = test::material_scratch("pbr_orm");
  write_fixture(dir / "arm.png", 3);
  write_fixture(dir / "ao.png");
  const Material gltf = load_text(dir, kHeader + "orm_map = \"arm.png\"\n");
  EXPECT_EQ(pbr_map(gltf, PbrInput::Occlusion).channel, 0);
  EXPECT_EQ(pbr_map(gltf, PbrInput::Roughness).channel, 1);
  EXPECT_EQ(pbr_map(gltf, PbrInput::Metallic).channel, 2);
  // glTF's metallicRoughnessTexture has no occlusion: "-gb", and the occlusion from a map of its own.
  const Material mr = load_text(dir, kHeader + "orm_map = \"arm.png\"\norm_channels = \"-gb\"\nocclusion_map = \"ao.png\"\n");
  EXPECT_EQ(pbr_map(mr, PbrInput::Occlusion).file, (dir / "ao.png").lexically_normal());
  EXPECT_EQ(pbr_map(mr, PbrInput::Roughness).file, (dir / "arm.png").lexically_normal());
  const Material swapped = load_text(dir, kHeader + "orm_map = \"arm.png\"\norm_channels = \"bgr\"\n");
  EXPECT_EQ(pbr_map(swapped, PbrInput::Occlusion).channel, 2);
  EXPECT_EQ(pbr_map(swapped, PbrInput::Metallic).channel, 0);
}

TEST(PbrMaps, ModelKeysAndDirectXNormals) {
  const fs::path dir = test::material_scratch("pbr_model");
  write_fixture(dir / "n.png", 3);
  const Material m = load_text(dir, kHeader + "albedo = \"model\"\nnormal_map = \"model\"\norm_map = \"model\"\n");
  EXPECT_TRUE(m.textures.albedo_from_model && m.textures.normal_from_model && m.textures.orm_from_model);
  EXPECT_FALSE(m.textures.albedo || m.textures.normal_map);
  EXPECT_EQ(m.textures.base_color[0], 1.0) << "the model's colour as painted";
  EXPECT_DOUBLE_EQ(m.textures.roughness, 1.0);
  const Material dx = load_text(dir, kHeader + "normal_map = \"n.png\"\nnormal_convention = \"directx\"\n");
  EXPECT_EQ(dx.textures.normal_convention, NormalConvention::DirectX);
}

TEST(PbrMaps, ErrorsNameTheFileLineAndKey) {
  const fs::path dir = test::material_scratch("pbr_errors");
  write_fixture(dir / "arm.png", 3);
  write_fixture(dir / "r.png");
  struct Case {
    std::string text;
    ErrorId id;
    int line;
    std::string key;
  };
  const std::vector<Case> cases = {
      {kHeader + "roughness_map = \"missing.png\"\n", ErrorId::FileNotFound, 4, "textures.roughness_map"},
      {kHeader + "orm_map = \"arm.png\"\norm_channels = \"rgx\"\n", ErrorId::ConfigRange, 5, "textures.orm_channels"},
      {kHeader + "orm_map = \"arm.png\"\norm_channels = \"rg\"\n", ErrorId::ConfigRange, 5, "textures.orm_channels"},
      {kHeader + "orm_channels = \"rgb\"\n", ErrorId::ConfigRange, 4, "textures.orm_channels"},
      {kHeader + "orm_map = \"arm.png\"\nroughness_map = \"r.png\"\n", ErrorId::ConfigRange, 5, "textures.roughness_map"},
      {kHeader + "metallic_channel = \"g\"\n", ErrorId::ConfigRange, 4, "textures.metallic_channel"},
      {kHeader + "roughness_map = \"r.png\"\nroughness_channel = \"x\"\n", ErrorId::ConfigRange, 5, "textures.roughness_channel"},
      {kHeader + "normal_convention = \"dx\"\n", ErrorId::ConfigRange, 4, "textures.normal_convention"},
      {kHeader + "normal_convention = \"directx\"\n", ErrorId::ConfigRange, 4, "textures.normal_convention"},
      {kHeader + "occlusion_strength = 2.0\n", ErrorId::ConfigRange, 4, "textures.occlusion_strength"},
      {kHeader + "roughness_map = 3\n", ErrorId::ConfigType, 4, "textures.roughness_map"},
      {kHeader + "orm_mapp = \"arm.png\"\n", ErrorId::ConfigUnknownKey, 4, "orm_mapp"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const Failure f = failure(dir, c.text);
    EXPECT_EQ(f.id, c.id) << f.text;
    EXPECT_EQ(f.line, c.line) << f.text;
    EXPECT_NE(f.text.find(c.key), std::string::npos) << f.text;
  }
}

TEST(PbrMaps, ExplainShowsEveryMapAndParsesToTheSameMaterial) {
  const fs::path dir = test::material_scratch("pbr_explain");
  write_fixture(dir / "arm.png", 3);
  write_fixture(dir / "ao.png");
  write_fixture(dir / "n.png", 3);
  const std::vector<std::string> texts = {
      kHeader + "orm_map = \"arm.png\"\norm_channels = \"-gb\"\nocclusion_map = \"ao.png\"\nocclusion_strength = 0.7\n"
                "normal_map = \"n.png\"\nnormal_convention = \"directx\"\nroughness = 0.5\n",
      kHeader + "albedo = \"model\"\nnormal_map = \"model\"\norm_map = \"model\"\n",
      kHeader + "roughness_map = \"ao.png\"\nmetallic_map = \"arm.png\"\nmetallic_channel = \"b\"\n",
      kHeader,
  };
  for (const std::string& text : texts) {
    SCOPED_TRACE(text);
    const Material a = load_text(dir, text);
    const std::string explained = explain_material(a);
    const Material b = load_material(test::write_text(dir / "explained.toml", explained));
    for (PbrInput i : {PbrInput::Occlusion, PbrInput::Roughness, PbrInput::Metallic}) {
      EXPECT_EQ(pbr_map(a, i).file, pbr_map(b, i).file) << explained;
      EXPECT_EQ(pbr_map(a, i).channel, pbr_map(b, i).channel) << explained;
    }
    EXPECT_EQ(a.textures.albedo_from_model, b.textures.albedo_from_model);
    EXPECT_EQ(a.textures.normal_from_model, b.textures.normal_from_model);
    EXPECT_EQ(a.textures.orm_from_model, b.textures.orm_from_model);
    EXPECT_EQ(a.textures.normal_convention, b.textures.normal_convention);
    EXPECT_DOUBLE_EQ(a.textures.roughness, b.textures.roughness);
    EXPECT_DOUBLE_EQ(a.textures.metallic, b.textures.metallic);
    EXPECT_DOUBLE_EQ(a.textures.occlusion_strength, b.textures.occlusion_strength);
    EXPECT_EQ(a.textures.base_color, b.textures.base_color);
    if (pbr_map(a, PbrInput::Roughness).present()) {
      EXPECT_NE(explained.find("_map = "), std::string::npos);
    }
  }
}

TEST(Import, AmbientCgSet) {
  const fs::path dir = test::material_scratch("import_ambientcg");
  const fs::path set = dir / "Rock058";
  fs::create_directories(set);
  write_fixture(set / "Rock058_1K-JPG_Color.jpg", 3);
  write_fixture(set / "Rock058_1K-JPG_Displacement.jpg");
  write_fixture(set / "Rock058_1K-JPG_Displacement.png", 1, 16);  // the 16-bit one wins
  write_fixture(set / "Rock058_1K-JPG_NormalGL.jpg", 3);
  write_fixture(set / "Rock058_1K-JPG_NormalDX.jpg", 3);
  write_fixture(set / "Rock058_1K-JPG_Roughness.jpg");
  write_fixture(set / "Rock058_1K-JPG_Metalness.jpg");
  write_fixture(set / "Rock058_1K-JPG_AmbientOcclusion.jpg");
  write_fixture(set / "Rock058.png", 4);  // the library's preview
  test::write_text(set / "Rock058.usdc", "not an image");
  ImportOptions options;
  options.out = dir / "out" / "rock.toml";
  options.tile_size = 2.5;
  fs::create_directories(dir / "out");
  const ImportResult r = import_material_file(set, options);
  EXPECT_EQ(r.scheme, "ambientCG");
  EXPECT_EQ(r.name, "rock058");
  ASSERT_TRUE(placed(r, "height"));
  EXPECT_EQ(placed(r, "height")->path.filename(), "Rock058_1K-JPG_Displacement.png") << placed(r, "height")->why;
  EXPECT_EQ(placed(r, "normal")->path.filename(), "Rock058_1K-JPG_NormalGL.jpg");
  EXPECT_TRUE(unplaced(r, "Rock058.png"));
  EXPECT_TRUE(unplaced(r, "Rock058.usdc"));
  EXPECT_TRUE(unplaced(r, "Rock058_1K-JPG_NormalDX.jpg"));
  EXPECT_TRUE(unplaced(r, "Rock058_1K-JPG_Displacement.jpg"));

  const Material m = load_material(options.out);  // the round trip: the written file is a material
  EXPECT_EQ(m.name, "rock058");
  EXPECT_EQ(m.mesostructure.height_map, (set / "Rock058_1K-JPG_Displacement.png").lexically_normal());
  EXPECT_EQ(*m.textures.albedo, (set / "Rock058_1K-JPG_Color.jpg").lexically_normal());
  EXPECT_EQ(m.textures.normal_convention, NormalConvention::OpenGL);
  EXPECT_EQ(pbr_map(m, PbrInput::Roughness).file, (set / "Rock058_1K-JPG_Roughness.jpg").lexically_normal());
  EXPECT_EQ(pbr_map(m, PbrInput::Metallic).file, (set / "Rock058_1K-JPG_Metalness.jpg").lexically_normal());
  EXPECT_EQ(pbr_map(m, PbrInput::Occlusion).file, (set / "Rock058_1K-JPG_AmbientOcclusion.jpg").lexically_normal());
  EXPECT_EQ(m.shading.model, ShadingModel::MetallicRoughness);
  EXPECT_DOUBLE_EQ(m.tiling.options.tile_size, 2.5);
  EXPECT_EQ(m.tiling.options.symmetry, 4) << "a square map";
  EXPECT_EQ(read_text_file(options.out).find("tile_size = 2.5  # metres, given by --tile-size") != std::string::npos, true);
}

TEST(Import, PolyHavenSetPrefersFloatHeightAndSaysDirectX) {
  const fs::path dir = test::material_scratch("import_polyhaven");
  write_fixture(dir / "brick_wall_001_diff_1k.jpg", 3, 8, 16, 8);
  write_fixture(dir / "brick_wall_001_disp_1k.png", 1, 8, 16, 8);
  write_fixture(dir / "brick_wall_001_disp_1k.exr", 1, 32, 16, 8);
  write_fixture(dir / "brick_wall_001_nor_dx_1k.jpg", 3, 8, 16, 8);
  write_fixture(dir / "brick_wall_001_arm_1k.jpg", 3, 8, 16, 8);
  write_fixture(dir / "brick_wall_001_rough_1k.jpg", 1, 8, 16, 8);
  ImportOptions options;
  options.out = dir / "brick.toml";
  const ImportResult r = import_material_file(dir, options);
  EXPECT_EQ(r.scheme, "Poly Haven");
  EXPECT_EQ(r.name, "brick_wall_001");
  EXPECT_EQ(placed(r, "height")->path.filename(), "brick_wall_001_disp_1k.exr") << placed(r, "height")->why;
  EXPECT_TRUE(unplaced(r, "brick_wall_001_rough_1k.jpg")) << "roughness is in the arm map already";
  EXPECT_FALSE(r.guesses.empty());
  const Material m = load_material(options.out);
  EXPECT_EQ(m.textures.normal_convention, NormalConvention::DirectX);
  EXPECT_EQ(*m.textures.orm_map, (dir / "brick_wall_001_arm_1k.jpg").lexically_normal());
  EXPECT_EQ(pbr_map(m, PbrInput::Occlusion).channel, 0);
  EXPECT_EQ(pbr_map(m, PbrInput::Metallic).channel, 2);
  EXPECT_EQ(m.tiling.options.symmetry, 2) << "a 2:1 tile cannot turn by 90 degrees";
  EXPECT_EQ(m.tiling.options.align, tiling::Alignment::Up);
  EXPECT_DOUBLE_EQ(m.tiling.options.tile_size, 1.0) << "guessed";
}

TEST(Import, PlainNamesGuessTheNormalConvention) {
  const fs::path dir = test::material_scratch("import_plain");
  const fs::path set = dir / "wall";
  fs::create_directories(set);
  write_fixture(set / "albedo.jpg", 3);
  write_fixture(set / "height.jpg");
  write_fixture(set / "height.png");  // lossless 8-bit beats lossy 8-bit
  write_fixture(set / "normal.png", 3);
  const ImportResult r = import_material_file(set, {"", std::nullopt, dir / "wall.toml"});
  EXPECT_EQ(r.scheme, "plain");
  EXPECT_EQ(r.name, "wall") << "no set prefix: the folder's name";
  EXPECT_EQ(placed(r, "height")->path.filename(), "height.png");
  EXPECT_TRUE(unplaced(r, "height.jpg"));
  const std::string text = read_text_file(dir / "wall.toml");
  EXPECT_NE(text.find("normal_convention = \"opengl\"  # guessed"), std::string::npos) << text;
  const Material m = load_material(dir / "wall.toml");
  EXPECT_EQ(*m.textures.normal_map, (set / "normal.png").lexically_normal());
  EXPECT_FALSE(pbr_map(m, PbrInput::Roughness).present());
  EXPECT_DOUBLE_EQ(m.textures.roughness, 0.8);
}

TEST(Import, TwoSetsInOneFolderAndNoHeight) {
  const fs::path dir = test::material_scratch("import_two_sets");
  for (const char* set : {"crate01", "crate02"}) {
    write_fixture(dir / (std::string(set) + "_color.png"), 3);
    write_fixture(dir / (std::string(set) + "_height.png"));
  }
  const ImportResult r = import_texture_set(dir, {"crate02", std::nullopt, dir / "c.toml"});
  EXPECT_EQ(r.scheme, "plain");
  EXPECT_EQ(placed(r, "height")->path.filename(), "crate02_height.png");
  EXPECT_TRUE(unplaced(r, "crate01_height.png"));
  const ImportResult first = import_texture_set(dir, {"", std::nullopt, dir / "c.toml"});
  EXPECT_EQ(first.name, "crate01");

  const fs::path empty = dir / "no_height";
  fs::create_directories(empty);
  write_fixture(empty / "albedo.png", 3);
  try {
    import_texture_set(empty, {});
    ADD_FAILURE() << "no error without a height map";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::ConfigMissingKey);
    EXPECT_NE(std::string(e.what()).find("albedo.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(import_texture_set(dir / "absent", {}), Error);
}

TEST(Import, ShippedImportedMaterialsAreWhatTheCommandWrites) {
  // materials/shared/imported/*.toml were written by `mesotile-bake --import` (docs/MATERIALS.md):
  // importing their folders again with their name and tile size gives the same text, and each
  // loads as a material. They read ../shared/assets: skipped without it.
  const fs::path dir = fs::path(MESOTILE_TEST_SOURCE_DIR) / ".." / "materials" / "shared" / "imported";
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    Material m;
    try {
      m = load_material(entry.path());
    } catch (const Error& e) {
      ASSERT_EQ(e.id(), ErrorId::FileNotFound) << e.what();
      GTEST_SKIP() << "../shared/assets is absent: " << e.what();
    }
    const ImportResult again =
        import_texture_set(m.mesostructure.height_map.parent_path(), {m.name, m.tiling.options.tile_size, entry.path()});
    EXPECT_EQ(again.toml, read_text_file(entry.path()));
    ++n;
  }
  EXPECT_EQ(n, 4) << "one per shared texture folder";
}
