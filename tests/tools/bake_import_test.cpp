// mesotile-bake --import DIR as a user runs it (docs/MATERIALS.md, "Importing a texture set"):
// the command writes a material file that loads and bakes, says on stderr what it placed, and
// bad input is an error naming the folder or the option, with nothing written and an existing
// output file left as it was. The library's naming rules are tested in
// tests/unit/material/pbr_maps_and_import_test.cpp; this is the command line around them.
#include "program.h"

#include <mesotile/core/error.h>
#include <mesotile/image/image.h>
#include <mesotile/material/material.h>

#include <gtest/gtest.h>

using namespace mesotile;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) { return test::scratch_dir("bake_import", name); }

test::ProgramRun bake(const std::string& args) { return test::run_program(test::sh_quote(MESOTILE_BAKE) + " " + args); }

std::string q(const fs::path& p) { return test::sh_quote(p.string()); }

// A small map with some relief (values vary across the texels), as a library's file would be.
void write_map(const fs::path& path, int channels) {
  Image image(16, 16, channels);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = float((i * 37) % 101) / 100.0f;
  write_png8(path, image);
}

// An ambientCG-style set (Name_Resolution-Format_Map).
fs::path ambientcg_set(const fs::path& dir) {
  const fs::path set = dir / "Rock058_1K-PNG";
  fs::create_directories(set);
  write_map(set / "Rock058_1K-PNG_Color.png", 3);
  write_map(set / "Rock058_1K-PNG_Displacement.png", 1);
  write_map(set / "Rock058_1K-PNG_NormalGL.png", 3);
  write_map(set / "Rock058_1K-PNG_Roughness.png", 1);
  return set;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(BakeImport, WritesAMaterialThatLoadsAndBakes) {
  const fs::path dir = scratch("writes");
  const fs::path set = ambientcg_set(dir);
  const fs::path out = dir / "rock.toml";
  const auto r = bake("--import " + q(set) + " --name Rock058 --tile-size 0.5 --out " + q(out));
  ASSERT_EQ(r.status, 0) << r.both();
  // What it placed, on stderr, one line per role, and where it wrote.
  EXPECT_NE(r.err.find("(ambientCG names) -> " + out.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("height: Rock058_1K-PNG_Displacement.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("albedo: Rock058_1K-PNG_Color.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("normal: Rock058_1K-PNG_NormalGL.png"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;

  const material::Material m = material::load_material(out);
  EXPECT_EQ(m.name, "Rock058");
  EXPECT_DOUBLE_EQ(m.tiling.options.tile_size, 0.5);
  EXPECT_EQ(fs::canonical(m.mesostructure.height_map), fs::canonical(set / "Rock058_1K-PNG_Displacement.png"));

  // The written file is a material the baker takes as it is.
  const fs::path atlas = dir / "atlas";
  const auto baked = bake(q(out) + " --out " + q(atlas) + " --quiet --threads 2");
  ASSERT_EQ(baked.status, 0) << baked.both();
  EXPECT_TRUE(fs::exists(atlas / "Rock058.vdm")) << baked.both();
}

TEST(BakeImport, BadInputIsAnErrorNamingItAndWritesNothing) {
  const fs::path dir = scratch("errors");
  const fs::path out = dir / "kept.toml";
  const std::string kept = "# a material the user wrote earlier\n";
  {
    std::ofstream(out) << kept;
  }

  // A folder that does not exist.
  const fs::path absent = dir / "absent";
  auto r = bake("--import " + q(absent) + " --out " + q(out));
  EXPECT_EQ(r.status, 1) << r.both();
  EXPECT_NE(r.err.find(absent.string()), std::string::npos) << r.err;

  // A folder without a height map: the error names what it found.
  const fs::path flat = dir / "no_height";
  fs::create_directories(flat);
  write_map(flat / "albedo.png", 3);
  r = bake("--import " + q(flat) + " --out " + q(out));
  EXPECT_EQ(r.status, 1) << r.both();
  EXPECT_NE(r.err.find("albedo.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("height"), std::string::npos) << r.err;

  // --import with material files, and an out-of-range tile size: command-line errors.
  const fs::path set = ambientcg_set(dir);
  r = bake("--import " + q(set) + " materials/bricks.toml --out " + q(out));
  EXPECT_EQ(r.status, 2) << r.both();
  EXPECT_NE(r.err.find("--import takes no material files"), std::string::npos) << r.err;
  r = bake("--import " + q(set) + " --tile-size 0 --out " + q(out));
  EXPECT_NE(r.status, 0) << r.both();
  EXPECT_NE(r.err.find("--tile-size"), std::string::npos) << r.err;

  // None of these touched the file already there, nor left a temporary beside it.
  EXPECT_EQ(read(out), kept);
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
}
