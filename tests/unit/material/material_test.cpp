// Material files: defaults, relative paths, and one test per error kind (id, file and line).
#include "scratch.h"

#include <mesotile/core/error.h>
#include <mesotile/material/material.h>

#include <gtest/gtest.h>

using namespace mesotile;
using namespace mesotile::material;

namespace {
struct Failure {
  ErrorId id;
  std::string file;
  int line;
  std::string text;
};
Failure fail(const std::string& text) {
  const fs::path dir = test::material_scratch("errors");
  const fs::path path = test::write_text(dir / "m.toml", text);
  try {
    load_material(path);
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), path.string());
    return {e.id(), e.file(), e.line(), e.what()};
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {ErrorId::InvalidValue, "", 0, ""};
}
const std::string kHeader = "[mesostructure]\nheight_map = \"h.png\"\n";  // lines 1-2
}  // namespace

TEST(Material, MinimalFileGetsEveryDefault) {
  const fs::path dir = test::material_scratch("minimal");
  const Material m = load_material(test::write_text(dir / "stone.toml", kHeader));
  EXPECT_EQ(m.name, "stone");
  EXPECT_EQ(m.mesostructure.height_map, (dir / "h.png").lexically_normal());
  EXPECT_EQ(m.mesostructure.height.channel, vdm::HeightChannel::Luminance);
  EXPECT_FALSE(m.mesostructure.height.invert);
  EXPECT_DOUBLE_EQ(m.mesostructure.depth, 0.05);
  EXPECT_DOUBLE_EQ(m.tiling.repeat, 4.0);
  EXPECT_EQ(m.bake.parameters.texels, 64);
  EXPECT_EQ(m.bake.parameters.polar_angles, 8);
  EXPECT_EQ(m.bake.parameters.azimuths, 16);
  EXPECT_EQ(m.bake.parameters.curvatures, 5);
  EXPECT_EQ(m.bake.parameters.compression_rank, 16);
  EXPECT_EQ(m.shading.model, ShadingModel::BlinnPhong);
  EXPECT_TRUE(m.features.silhouettes && m.features.shadows && m.features.interpolation);
  EXPECT_FALSE(m.textures.albedo);
  EXPECT_FALSE(m.textures.normal_map);
}

TEST(Material, ExplainIsACompleteMaterialThatParsesToTheSame) {
  const fs::path dir = test::material_scratch("explain");
  const Material m = load_material(test::write_text(dir / "a.toml", kHeader + "depth = 0.07\ninvert = true\n[bake]\ntexels = 32\n"));
  const std::string text = explain_material(m);
  for (const char* key : {"channel = \"luminance\"", "invert = true", "texels = 32", "azimuths = 16", "rank = 16",
                          "model = \"blinn-phong\"", "lod_fade_distance = 30.0", "repeat = 4.0"})
    EXPECT_NE(text.find(key), std::string::npos) << key << "\n" << text;
  const Material again = load_material(test::write_text(dir / "b.toml", text));
  EXPECT_EQ(explain_material(again).substr(text.find('\n')), text.substr(text.find('\n')));
}

TEST(MaterialErrors, UnknownKeyNamesFileLineAndKey) {
  const Failure f = fail(kHeader + "depht = 0.1\n");
  EXPECT_EQ(f.id, ErrorId::ConfigUnknownKey);
  EXPECT_EQ(f.line, 3);
  EXPECT_NE(f.text.find("mesostructure.depht"), std::string::npos) << f.text;
  const Failure g = fail(kHeader + "[bakes]\ntexels = 3\n");
  EXPECT_EQ(g.id, ErrorId::ConfigUnknownKey);
  EXPECT_EQ(g.line, 3);
}

TEST(MaterialErrors, WrongType) {
  const Failure f = fail(kHeader + "[bake]\ntexels = \"many\"\n");
  EXPECT_EQ(f.id, ErrorId::ConfigType);
  EXPECT_EQ(f.line, 4);
  EXPECT_NE(f.text.find("bake.texels"), std::string::npos);
  EXPECT_EQ(fail(kHeader + "invert = 1\n").id, ErrorId::ConfigType);
  EXPECT_EQ(fail(kHeader + "[textures]\nbase_color = [1, 2]\n").id, ErrorId::ConfigType);
}

TEST(MaterialErrors, OutOfRangeSaysTheAllowedRange) {
  const Failure f = fail(kHeader + "depth = -0.1\n");
  EXPECT_EQ(f.id, ErrorId::ConfigRange);
  EXPECT_EQ(f.line, 3);
  EXPECT_NE(f.text.find("(0, 0.5]"), std::string::npos) << f.text;
  const Failure c = fail(kHeader + "channel = \"alpha\"\n");
  EXPECT_EQ(c.id, ErrorId::ConfigRange);
  EXPECT_NE(c.text.find("\"luminance\""), std::string::npos) << c.text;
  const Failure r = fail(kHeader + "[bake]\npolar_angles = 4\ncurvatures = 3\nrank = 13\n");
  EXPECT_EQ(r.id, ErrorId::ConfigRange);
  EXPECT_EQ(r.line, 6);
  const Failure k = fail(kHeader + "depth = 0.2\n[bake]\ncurvature_max = 6.0\n");
  EXPECT_EQ(k.id, ErrorId::ConfigRange);
  EXPECT_EQ(k.line, 5);
}

TEST(MaterialErrors, MissingKey) {
  const Failure f = fail("name = \"x\"\n[mesostructure]\ndepth = 0.1\n");
  EXPECT_EQ(f.id, ErrorId::ConfigMissingKey);
  EXPECT_EQ(f.line, 2);
  EXPECT_NE(f.text.find("mesostructure.height_map"), std::string::npos);
}

TEST(MaterialErrors, MissingFileIsRelativeToTheMaterial) {
  const Failure f = fail(kHeader + "[textures]\nalbedo = \"nope.png\"\n");
  EXPECT_EQ(f.id, ErrorId::FileNotFound);
  EXPECT_EQ(f.line, 4);
  EXPECT_NE(f.text.find("nope.png"), std::string::npos);
}

TEST(MaterialErrors, SyntaxError) {
  const Failure f = fail(kHeader + "[bake\n");
  EXPECT_EQ(f.id, ErrorId::ParseError);
  EXPECT_EQ(f.line, 3);
}

TEST(Material, ShippedMaterialsLoad) {
  const fs::path dir = fs::path(MESOTILE_TEST_SOURCE_DIR) / ".." / "materials";
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".toml") {
      EXPECT_NO_THROW(load_material(entry.path())) << entry.path();
      ++n;
    }
  EXPECT_GE(n, 4);
}
