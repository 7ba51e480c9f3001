// bake_material and its cache: unchanged never rebakes, changed always does, corrupt is rebaked.
#include "scratch.h"

#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/core/paths.h>
#include <mesotile/material/bake_material.h>
#include <mesotile/vdm/atlas_file.h>

#include <gtest/gtest.h>

using namespace mesotile;
using namespace mesotile::material;

namespace {
const std::string kSmall =
    "[mesostructure]\nheight_map = \"h.png\"\ndepth = 0.08\n[bake]\ntexels = 8\npolar_angles = 4\nazimuths = 4\ncurvatures = 3\nrank = 4\n";
BakeRequest request_in(const fs::path& dir) {
  BakeRequest r;
  r.out_dir = dir / "out";
  r.threads = 2;
  return r;
}
}  // namespace

TEST(BakeMaterial, CacheHitMissAndCorruptFile) {
  const fs::path dir = test::material_scratch("cache");
  const fs::path file = test::write_text(dir / "m.toml", kSmall);
  const BakeOutcome first = bake_material(load_material(file), request_in(dir));
  EXPECT_FALSE(first.cache_hit);
  EXPECT_EQ(first.reason, "no atlas yet");
  EXPECT_TRUE(fs::exists(first.atlas));
  EXPECT_TRUE(fs::exists(first.preview));
  EXPECT_TRUE(fs::exists(first.normal_map));  // none named: derived
  ASSERT_TRUE(first.compression);
  const auto bytes = read_binary_file(first.atlas);

  const BakeOutcome second = bake_material(load_material(file), request_in(dir));
  EXPECT_TRUE(second.cache_hit);
  EXPECT_EQ(read_binary_file(first.atlas), bytes);

  // A changed parameter rebakes.
  test::write_text(file, kSmall + "march_step = 0.25\n");
  const BakeOutcome changed = bake_material(load_material(file), request_in(dir));
  EXPECT_FALSE(changed.cache_hit);
  EXPECT_EQ(changed.reason, "inputs changed");
  EXPECT_TRUE(bake_material(load_material(file), request_in(dir)).cache_hit);

  // Changed height-map content rebakes.
  Image h = read_image(dir / "h.png");
  h.at(3, 3, 0) = 0.0f;
  write_png8(dir / "h.png", h);
  EXPECT_FALSE(bake_material(load_material(file), request_in(dir)).cache_hit);

  // A corrupt (or truncated) atlas is detected and rebaked, with a warning.
  auto damaged = read_binary_file(changed.atlas);
  damaged[damaged.size() / 2] ^= 0xff;
  write_file_atomic(changed.atlas, damaged);
  log::Capture capture;
  const BakeOutcome repaired = bake_material(load_material(file), request_in(dir));
  EXPECT_FALSE(repaired.cache_hit);
  EXPECT_EQ(repaired.reason, "cached atlas corrupt");
  EXPECT_TRUE(capture.contains("rebaking"));
  EXPECT_NO_THROW(vdm::read_atlas_file(repaired.atlas));
  damaged = read_binary_file(repaired.atlas);
  damaged.resize(damaged.size() - 7);
  write_file_atomic(repaired.atlas, damaged);
  EXPECT_FALSE(bake_material(load_material(file), request_in(dir)).cache_hit);
  EXPECT_TRUE(bake_material(load_material(file), request_in(dir)).cache_hit);
}

TEST(BakeMaterial, MemoryBudgetRefusedBeforeBakingNamingTheMaterial) {
  const fs::path dir = test::material_scratch("budget");
  const fs::path file = test::write_text(dir / "big.toml",
                                         "[mesostructure]\nheight_map = \"h.png\"\n[bake]\ntexels = 2048\nazimuths = 64\nmemory_budget_mb = 64\n");
  try {
    bake_material(load_material(file), request_in(dir));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::MemoryBudget);
    EXPECT_EQ(e.file(), file.string());
    EXPECT_NE(e.message().find("lower bake.texels"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "big.vdm"));
}

TEST(BakeMaterial, CancelLeavesThePreviousFileIntact) {
  const fs::path dir = test::material_scratch("cancel");
  const fs::path file = test::write_text(dir / "m.toml", kSmall);
  const BakeOutcome first = bake_material(load_material(file), request_in(dir));
  const auto bytes = read_binary_file(first.atlas);
  std::atomic<bool> cancel{true};
  BakeRequest r = request_in(dir);
  r.force = true;
  r.cancel = &cancel;
  EXPECT_THROW(bake_material(load_material(file), r), Error);
  EXPECT_EQ(read_binary_file(first.atlas), bytes);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir / "out")) files += e.is_regular_file();
  EXPECT_EQ(files, 3u) << "atlas, preview and normal map; no temporary left";
}

TEST(BakeMaterial, SharedBricks102BakesAsARectangle) {
  const auto shared = paths::shared_asset_dir();
  if (!shared) GTEST_SKIP() << "../shared/assets is absent (a fresh clone): skipping the shared-texture material";
  const fs::path dir = test::material_scratch("shared");
  std::ostringstream text;
  text << "[mesostructure]\nheight_map = \"" << (*shared / "textures/Bricks102/Bricks102_1K-JPG_Displacement.png").string()
       << "\"\n[bake]\ntexels = 8\npolar_angles = 3\nazimuths = 4\ncurvatures = 1\nrank = 2\n";
  const BakeOutcome o = bake_material(load_material(test::write_text(dir / "b.toml", text.str())), request_in(dir));
  EXPECT_EQ(o.dims.nx, 8);
  EXPECT_EQ(o.dims.ny, 4);
}
