// Material files: defaults, relative paths, and one test per error kind (id, file and line).
#include "scratch.h"

#include <mesotile/core/error.h>
#include <mesotile/material/material.h>
#include <mesotile/vdm/atlas_file.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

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
  EXPECT_FALSE(m.tiling.mode) << "unset: the loader decides";
  EXPECT_DOUBLE_EQ(m.tiling.options.tile_size, tiling::TilingOptions{}.tile_size);
  EXPECT_EQ(m.tiling.options.symmetry, 4);
  EXPECT_EQ(m.tiling.options.align, tiling::Alignment::Smooth);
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
                          "model = \"blinn-phong\"", "lod_fade_distance = 30.0", "repeat = 4.0", "# mode: unset",
                          "tile_size = 0.25", "symmetry = 4", "align = \"smooth\""})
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

TEST(MaterialTiling, ParsesEveryKey) {
  const fs::path dir = test::material_scratch("tiling");
  const Material m = load_material(test::write_text(
      dir / "t.toml", kHeader + "[tiling]\nmode = \"uv\"\nrepeat = 2.5\ntile_size = 0.3\nsymmetry = 2\nalign = \"up\"\n"));
  EXPECT_EQ(m.tiling.mode, tiling::TilingMode::Uv);
  EXPECT_DOUBLE_EQ(m.tiling.repeat, 2.5);
  EXPECT_DOUBLE_EQ(m.tiling.options.tile_size, 0.3);
  EXPECT_EQ(m.tiling.options.symmetry, 2);
  EXPECT_EQ(m.tiling.options.align, tiling::Alignment::Up);
  EXPECT_EQ(m.line_of("tiling.tile_size"), 6);
  EXPECT_EQ(m.line_of("tiling.symmetry"), 7);
  const Material a = load_material(test::write_text(
      dir / "a.toml", kHeader + "[tiling]\nmode = \"auto\"\ntile_size = 2\nsymmetry = 1\nalign = \"curvature\"\n"));
  EXPECT_EQ(a.tiling.mode, tiling::TilingMode::Auto);
  EXPECT_DOUBLE_EQ(a.tiling.options.tile_size, 2.0) << "an integer is a number of metres too";
  EXPECT_EQ(a.tiling.options.symmetry, 1);
  EXPECT_EQ(a.tiling.options.align, tiling::Alignment::Curvature);
  // A dotted key at the top level is the same key.
  const Material d = load_material(test::write_text(dir / "d.toml", "tiling.symmetry = 2\n" + kHeader));
  EXPECT_EQ(d.tiling.options.symmetry, 2);
  EXPECT_DOUBLE_EQ(d.tiling.options.cone_smoothing, 0.0);
  const Material c = load_material(test::write_text(dir / "c.toml", kHeader + "[tiling]\ncone_smoothing = 1.5\n"));
  EXPECT_DOUBLE_EQ(c.tiling.options.cone_smoothing, 1.5);
  EXPECT_DOUBLE_EQ(d.tiling.options.cone_merge, 0.7);
  const Material cm = load_material(test::write_text(dir / "cm.toml", kHeader + "[tiling]\ncone_merge = 0\n"));
  EXPECT_DOUBLE_EQ(cm.tiling.options.cone_merge, 0.0);
  EXPECT_EQ(c.tiling.options.hard_edges, tiling::HardEdges::Auto) << "unset: cut for symmetry 1 and 2, continue for 4";
  const Material h = load_material(test::write_text(dir / "h.toml", kHeader + "[tiling]\nhard_edges = \"cut\"\n"));
  EXPECT_EQ(h.tiling.options.hard_edges, tiling::HardEdges::Cut);
  EXPECT_EQ(h.tiling.options.refine, tiling::kRefineAuto) << "unset: the level chosen by measurement";
  const Material r = load_material(test::write_text(dir / "r.toml", kHeader + "[tiling]\nrefine = 2\n"));
  EXPECT_EQ(r.tiling.options.refine, 2);
  const Material r0 = load_material(test::write_text(dir / "r0.toml", kHeader + "[tiling]\nrefine = 0\n"));
  EXPECT_EQ(r0.tiling.options.refine, 0) << "the model as it is";
  const Material ra = load_material(test::write_text(dir / "ra.toml", kHeader + "[tiling]\nrefine = \"auto\"\n"));
  EXPECT_EQ(ra.tiling.options.refine, tiling::kRefineAuto);
}

TEST(MaterialTiling, ExplainShowsTheKeysAndParsesToTheSame) {
  const fs::path dir = test::material_scratch("tiling_explain");
  const Material m = load_material(test::write_text(
      dir / "a.toml", kHeader + "[tiling]\nmode = \"auto\"\ntile_size = 0.075\nsymmetry = 2\nalign = \"up\"\nhard_edges = \"continue\"\nrefine = 1\n"));
  EXPECT_EQ(m.tiling.options.hard_edges, tiling::HardEdges::Continue);
  const std::string text = explain_material(m);
  for (const char* key : {"mode = \"auto\"", "tile_size = 0.075", "symmetry = 2", "align = \"up\"", "smooth | curvature | up", "metres",
                          "hard_edges = \"continue\"", "auto | cut | continue", "refine = 1", "midpoint subdivision"})
    EXPECT_NE(text.find(key), std::string::npos) << key << "\n" << text;
  const Material again = load_material(test::write_text(dir / "b.toml", text));
  EXPECT_EQ(again.tiling.mode, m.tiling.mode);
  EXPECT_DOUBLE_EQ(again.tiling.options.tile_size, m.tiling.options.tile_size);
  EXPECT_EQ(again.tiling.options.symmetry, m.tiling.options.symmetry);
  EXPECT_EQ(again.tiling.options.align, m.tiling.options.align);
  EXPECT_EQ(again.tiling.options.hard_edges, m.tiling.options.hard_edges);
  EXPECT_EQ(again.tiling.options.refine, 1);
  EXPECT_EQ(explain_material(again).substr(text.find('\n')), text.substr(text.find('\n')));
  // The default, "auto", is written as the string it is read from.
  const Material d = load_material(test::write_text(dir / "c.toml", kHeader));
  const std::string auto_text = explain_material(d);
  EXPECT_NE(auto_text.find("refine = \"auto\""), std::string::npos) << auto_text;
  EXPECT_EQ(load_material(test::write_text(dir / "d.toml", auto_text)).tiling.options.refine, tiling::kRefineAuto);
}

TEST(MaterialTiling, BadValuesNameTheLineKeyAndWhatIsAllowed) {
  const std::string t = kHeader + "[tiling]\n";  // the key under test is on line 4
  struct Case {
    std::string body;
    ErrorId id;
    std::string needle;
  };
  const Case cases[] = {
      {"symmetry = 3\n", ErrorId::ConfigRange, "tiling.symmetry = 3 is not allowed"},
      {"symmetry = 3\n", ErrorId::ConfigRange, "1, 2 or 4"},
      {"symmetry = 8\n", ErrorId::ConfigRange, "1, 2 or 4"},
      {"symmetry = 0\n", ErrorId::ConfigRange, "1, 2 or 4"},
      {"symmetry = 2.0\n", ErrorId::ConfigType, "tiling.symmetry is a number"},
      {"symmetry = \"4\"\n", ErrorId::ConfigType, "tiling.symmetry is a string"},
      {"tile_size = 0\n", ErrorId::ConfigRange, "tiling.tile_size = 0 is out of range"},
      {"tile_size = 0.0\n", ErrorId::ConfigRange, "[0.001, 100]"},
      {"tile_size = -0.25\n", ErrorId::ConfigRange, "tiling.tile_size = -0.25 is out of range"},
      {"tile_size = 250.0\n", ErrorId::ConfigRange, "[0.001, 100]"},
      {"tile_size = nan\n", ErrorId::ConfigRange, "tiling.tile_size"},
      {"tile_size = \"25cm\"\n", ErrorId::ConfigType, "tiling.tile_size is a string"},
      {"align = \"vertical\"\n", ErrorId::ConfigRange, "tiling.align = \"vertical\" is not allowed"},
      {"align = \"vertical\"\n", ErrorId::ConfigRange, "\"smooth\" \"curvature\" \"up\""},
      {"align = 1\n", ErrorId::ConfigType, "tiling.align is an integer"},
      {"cone_smoothing = 9.0\n", ErrorId::ConfigRange, "[0, 8]"},
      {"cone_smoothing = -1.0\n", ErrorId::ConfigRange, "tiling.cone_smoothing = -1 is out of range"},
      {"cone_merge = 3.0\n", ErrorId::ConfigRange, "[0, 2]"},
      {"cone_merge = true\n", ErrorId::ConfigType, "tiling.cone_merge is a boolean"},
      {"hard_edges = \"sharp\"\n", ErrorId::ConfigRange, "tiling.hard_edges = \"sharp\" is not allowed"},
      {"hard_edges = \"sharp\"\n", ErrorId::ConfigRange, "\"auto\" \"cut\" \"continue\""},
      {"hard_edges = false\n", ErrorId::ConfigType, "tiling.hard_edges is a boolean"},
      {"refine = 4\n", ErrorId::ConfigRange, "tiling.refine = 4 is out of range"},
      {"refine = -1\n", ErrorId::ConfigRange, "[0, 3]"},
      {"refine = 1.5\n", ErrorId::ConfigType, "tiling.refine is a number"},
      {"refine = \"always\"\n", ErrorId::ConfigRange, "tiling.refine = \"always\" is not allowed"},
      {"refine = \"always\"\n", ErrorId::ConfigRange, "\"auto\" (the level chosen by measuring the tiling) or 0 to 3 levels"},
      {"mode = \"atlas\"\n", ErrorId::ConfigRange, "tiling.mode = \"atlas\" is not allowed"},
      {"mode = \"Auto\"\n", ErrorId::ConfigRange, "one of \"auto\" \"uv\""},
      {"mode = true\n", ErrorId::ConfigType, "tiling.mode is a boolean"},
      {"tile_sise = 0.3\n", ErrorId::ConfigUnknownKey, "unknown key tiling.tile_sise"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.body);
    const Failure f = fail(t + c.body);
    EXPECT_EQ(f.id, c.id) << f.text;
    EXPECT_EQ(f.line, 4) << f.text;
    EXPECT_NE(f.text.find(c.needle), std::string::npos) << f.text;
  }
  // A later line: the error names the key's own line, not the section's.
  const Failure late = fail(t + "repeat = 2.0\ntile_size = 0.3\n\nsymmetry = 3\n");
  EXPECT_EQ(late.id, ErrorId::ConfigRange);
  EXPECT_EQ(late.line, 7);
  const Failure wrong_table = fail(kHeader + "tiling = 0.3\n");
  EXPECT_EQ(wrong_table.id, ErrorId::ConfigUnknownKey) << "mesostructure.tiling: " << wrong_table.text;
}

namespace {
// Every material this project ships: materials/*.toml and materials/shared/*.toml.
std::vector<fs::path> shipped_materials() {
  const fs::path dir = fs::path(MESOTILE_TEST_SOURCE_DIR) / ".." / "materials";
  std::vector<fs::path> out;
  for (const fs::path& d : {dir, dir / "shared"})
    for (const auto& entry : fs::directory_iterator(d))
      if (entry.path().extension() == ".toml") out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

TEST(MaterialTiling, EveryShippedMaterialWritesItsTileSizeAndSymmetry) {
  // The text itself, not the parsed defaults: a material that forgets them gets 0.25 m and 4-fold,
  // which is wrong for most tiles (docs/MATERIALS.md, "Tile size and symmetry").
  int n = 0;
  for (const fs::path& path : shipped_materials()) {
    SCOPED_TRACE(path.string());
    Material m;
    try {
      m = load_material(path);
    } catch (const Error& e) {
      // materials/shared/ reads ../shared/assets/, which may be absent (the height map is then
      // FileNotFound before [tiling] is read): check the keys on the text alone.
      ASSERT_EQ(e.id(), ErrorId::FileNotFound) << e.what();
      ASSERT_NE(path.parent_path().filename(), "materials") << e.what();
      const std::string text = read_text_file(path);
      EXPECT_NE(text.find("tile_size ="), std::string::npos);
      EXPECT_NE(text.find("symmetry ="), std::string::npos);
      ++n;
      continue;
    }
    EXPECT_GT(m.line_of("tiling.tile_size"), 0) << "tiling.tile_size not written";
    EXPECT_GT(m.line_of("tiling.symmetry"), 0) << "tiling.symmetry not written";
    EXPECT_FALSE(m.tiling.mode) << "shipped materials leave the mode to the scene and the model (the rounded box keeps uv by its hint)";
    ++n;
  }
  EXPECT_EQ(n, 8);
}

TEST(MaterialTiling, TheKeysDoNotChangeTheBakeCacheKey) {
  // Retiling a material must not rebake it: the atlas is per tile, whatever the coordinates.
  const fs::path dir = test::material_scratch("tiling_cache");
  const Material plain = load_material(test::write_text(dir / "a.toml", kHeader));
  const Material tiled = load_material(test::write_text(
      dir / "b.toml", kHeader + "[tiling]\nmode = \"auto\"\nrepeat = 7.0\ntile_size = 0.3\nsymmetry = 2\nalign = \"up\"\n"));
  const vdm::HeightField field = vdm::load_height_field(plain.mesostructure.height_map, plain.mesostructure.height);
  EXPECT_EQ(vdm::bake_cache_key(field, plain.bake.parameters), vdm::bake_cache_key(field, tiled.bake.parameters));
}

// features.refine_steps (docs/VDM.md "Refinement"): default, explain, and its errors with file,
// line and key.
TEST(MaterialFeatures, RefineStepsDefaultsExplainsAndNamesItsErrors) {
  const fs::path dir = test::material_scratch("refine");
  EXPECT_EQ(load_material(test::write_text(dir / "a.toml", kHeader)).features.refine_steps, 2);
  const Material m = load_material(test::write_text(dir / "b.toml", kHeader + "[features]\nrefine_steps = 0\n"));
  EXPECT_EQ(m.features.refine_steps, 0) << "0: the table alone (the paper's method)";
  EXPECT_NE(explain_material(m).find("refine_steps = 0"), std::string::npos) << explain_material(m);
  const std::string t = kHeader + "[features]\n";  // the key under test is on line 4
  const struct {
    std::string body;
    ErrorId id;
    std::string needle;
  } cases[] = {
      {"refine_steps = 17\n", ErrorId::ConfigRange, "features.refine_steps = 17 is out of range"},
      {"refine_steps = -1\n", ErrorId::ConfigRange, "[0, 16]"},
      {"refine_steps = 2.5\n", ErrorId::ConfigType, "features.refine_steps is a number"},
      {"refine_steps = \"4\"\n", ErrorId::ConfigType, "features.refine_steps is a string"},
      {"refine_step = 4\n", ErrorId::ConfigUnknownKey, "features.refine_step"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.body);
    const Failure f = fail(t + c.body);
    EXPECT_EQ(f.id, c.id) << f.text;
    EXPECT_EQ(f.line, 4) << f.text;
    EXPECT_NE(f.text.find(c.needle), std::string::npos) << f.text;
  }
}
