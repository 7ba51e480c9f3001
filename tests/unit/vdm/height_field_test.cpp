#include "test_fields.h"

#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/core/paths.h>
#include <mesotile/vdm/height_field.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace mesotile;
using namespace mesotile::vdm;

TEST(HeightField, BilinearAndPeriodic) {
  const HeightField f(2, 2, {0.0f, 1.0f, 0.5f, 0.25f});
  EXPECT_DOUBLE_EQ(f.sample(0.25, 0.25), 0.0);   // pixel centre (0, 0)
  EXPECT_DOUBLE_EQ(f.sample(0.75, 0.25), 1.0);
  EXPECT_DOUBLE_EQ(f.sample(0.5, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(f.sample(1.25, -0.75), 0.0);  // wraps in both directions
  EXPECT_DOUBLE_EQ(f.sample(0.0, 0.25), 0.5);    // across the wrap edge
  EXPECT_DOUBLE_EQ(f.sample(-1e9 + 0.25, 0.25), f.sample(0.25, 0.25));
}

TEST(HeightField, ChannelLuminanceInvertAndRectangle) {
  Image img(4, 2, 3);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) img.at(i, j, 0) = 1.0f, img.at(i, j, 1) = 0.0f, img.at(i, j, 2) = 0.5f;
  const HeightField red = height_field_from_image(img, {HeightChannel::R, false}, "x.png");
  EXPECT_FLOAT_EQ(red.at(0, 0), 1.0f);
  const HeightField lum = height_field_from_image(img, {HeightChannel::Luminance, true}, "x.png");
  EXPECT_NEAR(lum.at(1, 1), 1.0 - (0.2126 + 0.0722 * 0.5), 1e-6);
  EXPECT_DOUBLE_EQ(lum.aspect(), 0.5);
  try {
    height_field_from_image(img, {HeightChannel::A, false}, "x.png");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::HeightMapInvalid);
    EXPECT_EQ(e.file(), "x.png");
  }
  img.at(1, 1, 0) = std::nanf("");
  EXPECT_THROW(height_field_from_image(img, {HeightChannel::R, false}, "x.png"), Error);
}

TEST(HeightField, WrapCheckFlagsADiscontinuousEdge) {
  EXPECT_FALSE(check_wrap(test::wavy_field(32, 32)).discontinuous);
  std::vector<float> ramp(32 * 32);
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 32; ++i) ramp[std::size_t(j) * 32 + i] = float(i) / 31;
  EXPECT_TRUE(check_wrap(HeightField(32, 32, ramp)).discontinuous);
}

TEST(HeightField, NormalMapFollowsGltfConvention) {
  // Height rising toward +x: the normal leans toward -x. Rising toward the image top (smaller
  // rows, image +Y): the normal leans toward -Y... i.e. green below 0.5.
  std::vector<float> v(16 * 16);
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) v[std::size_t(j) * 16 + i] = 0.5f + 0.1f * std::sin(2 * 3.14159265f * i / 16);
  const Image n = normal_map_from_height(HeightField(16, 16, v), 0.1);
  EXPECT_LT(n.at(0, 5, 0), 0.5f);  // dH/dx > 0 at i = 0
  EXPECT_NEAR(n.at(0, 5, 1), 0.5f, 1e-6);
  std::vector<float> w(16 * 16);
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) w[std::size_t(j) * 16 + i] = 0.5f - 0.1f * std::sin(2 * 3.14159265f * j / 16);
  const Image m = normal_map_from_height(HeightField(16, 16, w), 0.1);
  EXPECT_LT(m.at(3, 0, 1), 0.5f);  // height rises upward in the image (toward row -1): leans down
}

TEST(HeightField, SharedBricks102IsRectangular) {
  const auto shared = paths::shared_asset_dir();
  if (!shared) GTEST_SKIP() << "../shared/assets is absent (a fresh clone): skipping the Bricks102 check";
  const fs::path path = *shared / "textures/Bricks102/Bricks102_1K-JPG_Displacement.png";
  if (!fs::exists(path)) GTEST_SKIP() << path << " not found";
  const HeightField f = load_height_field(path, {});
  EXPECT_EQ(f.width(), 2 * f.height());
  EXPECT_DOUBLE_EQ(f.aspect(), 0.5);
}
