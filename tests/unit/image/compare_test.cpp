#include <mesotile/image/compare.h>

#include <gtest/gtest.h>

using namespace mesotile;

namespace {
Image flat(int w, int h, float v) { return Image(w, h, 3, v); }
}  // namespace

TEST(Compare, IdenticalImagesPassWithZeroDifference) {
  const auto r = compare_images(flat(10, 10, 0.3f), flat(10, 10, 0.3f));
  EXPECT_TRUE(r.passed);
  EXPECT_EQ(r.max_difference, 0.0f);
  EXPECT_EQ(r.failing_pixels, 0u);
}

TEST(Compare, DifferenceAtTheThresholdPassesAboveItFails) {
  Image a = flat(100, 100, 0.5f), b = a;
  b.at(3, 4, 1) += 5.0f / 255.0f;  // exactly at the 5/255 default: passes
  EXPECT_EQ(compare_images(a, b).failing_pixels, 0u);
  b.at(3, 4, 1) += 1.0f / 255.0f;  // 6/255: one failing pixel of 10000 = 0.01%: still within 0.1%
  auto r = compare_images(a, b);
  EXPECT_EQ(r.failing_pixels, 1u);
  EXPECT_TRUE(r.passed);
  EXPECT_NEAR(r.max_difference, 6.0f / 255.0f, 1e-6f);
  // Eleven failing pixels = 0.11% > 0.1%: fails.
  for (int i = 0; i < 10; ++i) b.at(10 + i, 50, 0) = 0.0f;
  r = compare_images(a, b);
  EXPECT_EQ(r.failing_pixels, 11u);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.diff.at(10, 50, 0), 1.0f);  // failing pixels are red in the diff image
  EXPECT_EQ(r.diff.at(10, 50, 1), 0.0f);
}

TEST(Compare, SizeMismatchFails) {
  const auto r = compare_images(flat(10, 10, 0.0f), flat(10, 11, 0.0f));
  EXPECT_FALSE(r.same_size);
  EXPECT_FALSE(r.passed);
}

TEST(Compare, GoldenFailureWritesActualAndDiffImages) {
  const fs::path dir = fs::path(MESOTILE_TEST_BINARY_DIR) / "scratch" / "compare_test";
  fs::remove_all(dir);
  const fs::path golden = dir / "golden.png";
  write_png8(golden, flat(8, 8, 0.2f));
  auto r = compare_with_golden(golden, flat(8, 8, 0.2f), dir, "same");
  EXPECT_TRUE(r.passed);
  EXPECT_TRUE(fs::exists(dir / "same.actual.png"));
  EXPECT_FALSE(fs::exists(dir / "same.diff.png"));
  r = compare_with_golden(golden, flat(8, 8, 0.6f), dir, "other");
  EXPECT_FALSE(r.passed);
  EXPECT_TRUE(fs::exists(dir / "other.diff.png"));
  r = compare_with_golden(dir / "missing.png", flat(8, 8, 0.6f), dir, "missing");
  EXPECT_FALSE(r.passed);
  EXPECT_TRUE(fs::exists(dir / "missing.actual.png"));
}
