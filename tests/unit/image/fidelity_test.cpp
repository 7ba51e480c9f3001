#include <mesotile/core/error.h>
#include <mesotile/image/fidelity.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

using namespace mesotile;

namespace {
Image disc_mask(int size, double cx, double cy, double r) {
  Image m(size, size, 1);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) m.at(x, y, 0) = std::hypot(x + 0.5 - cx, y + 0.5 - cy) <= r ? 1.0f : 0.0f;
  return m;
}
Image colored(const Image& mask, float inside) {
  Image c(mask.width, mask.height, 3);
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x)
      for (int k = 0; k < 3; ++k) c.at(x, y, k) = mask.at(x, y, 0) > 0.5f ? inside : 0.0f;
  return c;
}
}  // namespace

TEST(Fidelity, IdenticalRendersAreExact) {
  const Image m = disc_mask(64, 32, 32, 20);
  const auto f = measure_fidelity(colored(m, 0.5f), colored(m, 0.5f), m, m);
  EXPECT_EQ(f.mask_iou, 1.0);
  EXPECT_EQ(f.mean_color_error, 0.0);
  EXPECT_EQ(f.silhouette_distance_p99, 0.0);
}

// mesotile-compare --json prints to_json: valid JSON whose numbers are the metrics', and a metric
// with nothing to measure (NaN) is null, not a bare nan no parser accepts.
TEST(Fidelity, JsonParsesBackToTheMetricsAndNanIsNull) {
  const Image a = disc_mask(128, 64, 64, 20), b = disc_mask(128, 64, 64, 18);
  FidelityMetrics f = measure_fidelity(colored(a, 0.5f), colored(b, 0.25f), a, b);
  const nlohmann::json j = nlohmann::json::parse(f.to_json());
  EXPECT_DOUBLE_EQ(j.at("mask_iou").get<double>(), f.mask_iou);
  EXPECT_DOUBLE_EQ(j.at("mean_color_error").get<double>(), f.mean_color_error);
  EXPECT_DOUBLE_EQ(j.at("rim_color_error").get<double>(), f.rim_color_error);
  EXPECT_EQ(j.at("pixels_union").get<double>(), double(f.pixels_union));
  f.interior_color_error = std::nan("");
  EXPECT_TRUE(nlohmann::json::parse(f.to_json()).at("interior_color_error").is_null());
}

// Concentric discs of radii 20 and 18: IoU = 18^2 / 20^2 = 0.81 up to pixelisation; every outline
// pixel is about 2 px from the other outline.
TEST(Fidelity, ConcentricDiscsGiveAnalyticIouAndDistance) {
  const Image a = disc_mask(128, 64, 64, 20), b = disc_mask(128, 64, 64, 18);
  const auto f = measure_fidelity(colored(a, 0.5f), colored(b, 0.5f), a, b);
  EXPECT_NEAR(f.mask_iou, 0.81, 0.02);
  EXPECT_NEAR(f.silhouette_distance_p99, 2.0, 1.0);
  EXPECT_GE(f.silhouette_distance_p99, 1.0);
  // Colour differs (0.5 against 0) only on the ring between the discs: ring / union = 1 - IoU.
  EXPECT_NEAR(f.mean_color_error, 0.5 * (1.0 - f.mask_iou), 1e-9);
}

TEST(Fidelity, ShiftedMaskDistanceEqualsTheShift) {
  // A square moved 5 px right: outline distances are 0 on the overlapping top/bottom edges and 5
  // on the left/right edges; the maximum is exactly 5.
  Image a(64, 64, 1), b(64, 64, 1);
  for (int y = 20; y < 40; ++y)
    for (int x = 20; x < 40; ++x) {
      a.at(x, y, 0) = 1.0f;
      b.at(x + 5, y, 0) = 1.0f;
    }
  const auto f = measure_fidelity(colored(a, 1.0f), colored(b, 1.0f), a, b);
  EXPECT_DOUBLE_EQ(f.silhouette_distance_max, 5.0);
  EXPECT_NEAR(f.mask_iou, 300.0 / 500.0, 1e-12);  // 15x20 overlap over a 25x20 union
}

// Interior and rim: two discs of radius 20, both filled with 0.5; render A adds an error of 0.2
// on a 2 px band along its outline and of 0.1 in its core. The interior (farther than 3 px inside
// both masks) sees only the core's error; the rim sees the band's, and the union's mean is their
// pixel-weighted mean.
TEST(Fidelity, InteriorAndRimSplitTheUnion) {
  const Image m = disc_mask(96, 48, 48, 20);
  Image a = colored(m, 0.5f);
  const Image b = colored(m, 0.5f);
  std::size_t band = 0, core = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      const double r = std::hypot(x + 0.5 - 48, y + 0.5 - 48);
      if (r > 20) continue;
      const float e = r > 18 ? 0.2f : r < 14 ? 0.1f : 0.0f;
      band += r > 18;
      core += r < 14;
      for (int k = 0; k < 3; ++k) a.at(x, y, k) += e;
    }
  const auto f = measure_fidelity(a, b, m, m);
  EXPECT_EQ(f.pixels_interior + f.pixels_rim, f.pixels_union);
  // Interior: radius about 20 - 3 = 17 (pixel centres farther than 3 px from the nearest outside pixel).
  EXPECT_NEAR(double(f.pixels_interior), 3.14159 * 17.0 * 17.0, 3.14159 * 2.0 * 17.0 * 1.0);
  // The core (r < 14) lies inside the interior, the band (r > 18) inside the rim.
  const double interior_expected = 0.1 * double(core) / double(f.pixels_interior);
  const double rim_expected = 0.2 * double(band) / double(f.pixels_rim);
  EXPECT_NEAR(f.interior_color_error, interior_expected, 1e-6);
  EXPECT_NEAR(f.rim_color_error, rim_expected, 1e-6);
  EXPECT_NEAR(f.mean_color_error, (0.1 * double(core) + 0.2 * double(band)) / double(f.pixels_union), 1e-6);
  // A wider rim moves pixels from the interior to the rim.
  const auto wide = measure_fidelity(a, b, m, m, 6.0);
  EXPECT_LT(wide.pixels_interior, f.pixels_interior);
  EXPECT_EQ(wide.pixels_interior + wide.pixels_rim, wide.pixels_union);
  // Without masks every pixel is interior.
  const auto unmasked = measure_fidelity(a, b, Image(), Image());
  EXPECT_EQ(unmasked.pixels_interior, std::size_t(96 * 96));
  EXPECT_EQ(unmasked.pixels_rim, 0u);
  EXPECT_NEAR(unmasked.interior_color_error, unmasked.mean_color_error, 1e-12);
}

TEST(Fidelity, SizeMismatchIsAnError) {
  try {
    measure_fidelity(Image(4, 4, 3), Image(5, 4, 3), {}, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::ImageMismatch);
  }
}

TEST(Fidelity, ContactSheetPlacesImagesSideBySide) {
  const Image sheet = contact_sheet({Image(3, 2, 3, 0.0f), Image(5, 2, 3, 0.5f)}, 2, 1.0f);
  EXPECT_EQ(sheet.width, 10);
  EXPECT_EQ(sheet.at(2, 1, 0), 0.0f);
  EXPECT_EQ(sheet.at(3, 1, 0), 1.0f);  // gap
  EXPECT_EQ(sheet.at(5, 0, 0), 0.5f);
}
