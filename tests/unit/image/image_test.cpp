#include <mesotile/core/error.h>
#include <mesotile/image/image.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace mesotile;

namespace {
fs::path scratch(const std::string& name) {
  fs::path dir = fs::path(MESOTILE_TEST_BINARY_DIR) / "scratch" / "image_test";
  fs::create_directories(dir);
  return dir / name;
}
Image gradient(int w, int h, int c) {
  Image image(w, h, c);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < c; ++k) image.at(x, y, k) = float((x * 7 + y * 13 + k * 50) % 256) / 255.0f;
  return image;
}
}  // namespace

TEST(Image, Png8RoundTripIsExactOnEightBitValues) {
  const Image image = gradient(37, 21, 3);
  write_png8(scratch("g.png"), image);
  const Image back = read_image(scratch("g.png"));
  ASSERT_EQ(back.width, 37);
  ASSERT_EQ(back.height, 21);
  ASSERT_EQ(back.channels, 3);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) ASSERT_FLOAT_EQ(back.pixels[i], image.pixels[i]);
}

TEST(Image, ExrRoundTripIsExactInFloat) {
  Image image(5, 3, 1);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = 1e-3f * float(i * i) - 0.25f + 1e3f * (i == 7);
  write_exr(scratch("d.exr"), image);
  const Image back = read_image(scratch("d.exr"));
  ASSERT_EQ(back.pixels, image.pixels);
}

TEST(Image, TopRowComesFirst) {
  Image image(1, 2, 1);
  image.at(0, 0, 0) = 1.0f;  // top
  write_png8(scratch("top.png"), image);
  const Image back = read_image(scratch("top.png"));
  EXPECT_EQ(back.at(0, 0, 0), 1.0f);
  EXPECT_EQ(back.at(0, 1, 0), 0.0f);
}

TEST(Image, SrgbTransferMatchesTheStandard) {
  // IEC 61966-2-1: linear 0.5 -> 0.7353569; 0.0031308 is the knee of the curve.
  EXPECT_NEAR(linear_to_srgb(0.5f), 0.7353569f, 1e-6f);
  EXPECT_NEAR(linear_to_srgb(0.0031308f), 0.0404500f, 1e-6f);
  EXPECT_NEAR(linear_to_srgb(0.001f), 0.01292f, 1e-7f);
  for (float x = 0.0f; x <= 1.0f; x += 0.01f) EXPECT_NEAR(srgb_to_linear(linear_to_srgb(x)), x, 2e-6f);
}

TEST(Image, MissingFileAndWrongExtensionAreClearErrors) {
  try {
    read_image("/nonexistent/height.png");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::FileNotFound);
  }
  try {
    write_image(scratch("x.bmpx"), gradient(2, 2, 3));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::UnsupportedFormat);
  }
}

TEST(Image, GarbageFileIsImageReadNamingTheFile) {
  const fs::path path = scratch("garbage.png");
  write_file_atomic(path, std::string_view("this is not a png"));
  try {
    read_image(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::ImageRead);
    EXPECT_EQ(e.file(), path.string());
  }
}
