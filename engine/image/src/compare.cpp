#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/image/compare.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mesotile {

std::string ImageComparison::summary() const {
  if (!same_size) return "images differ in size";
  char text[200];
  std::snprintf(text, sizeof text, "max difference %.1f/255, mean %.3f/255, %zu pixels failing (%.4f%%)",
                max_difference * 255.0, mean_difference * 255.0, failing_pixels, failing_fraction * 100.0);
  return text;
}

ImageComparison compare_images(const Image& expected, const Image& actual, const ImageTolerance& tolerance) {
  ImageComparison result;
  result.same_size = expected.width == actual.width && expected.height == actual.height &&
                     expected.channels == actual.channels && !expected.empty();
  if (!result.same_size) return result;
  const int w = expected.width, h = expected.height, n = expected.channels;
  result.diff = Image(w, h, 3);
  double sum = 0.0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float worst = 0.0f;
      for (int c = 0; c < n; ++c) worst = std::max(worst, std::abs(expected.at(x, y, c) - actual.at(x, y, c)));
      sum += worst;
      result.max_difference = std::max(result.max_difference, worst);
      const bool failing = worst > tolerance.max_difference;
      if (failing) ++result.failing_pixels;
      // Diff image: grey ramp of the difference (x10), pure red where the pixel fails.
      const float shown = std::min(1.0f, worst * 10.0f);
      result.diff.at(x, y, 0) = failing ? 1.0f : shown;
      result.diff.at(x, y, 1) = failing ? 0.0f : shown;
      result.diff.at(x, y, 2) = failing ? 0.0f : shown;
    }
  result.mean_difference = sum / (double(w) * h);
  result.failing_fraction = double(result.failing_pixels) / (double(w) * h);
  result.passed = result.failing_fraction <= tolerance.max_failing_fraction;
  return result;
}

ImageComparison compare_with_golden(const fs::path& golden, const Image& actual, const fs::path& out_dir,
                                    const std::string& name, const ImageTolerance& tolerance) {
  write_png8(out_dir / (name + ".actual.png"), actual);
  ImageComparison result;
  std::error_code ec;
  if (!fs::exists(golden, ec)) {
    log::error("golden image ", golden.string(), " is missing; the actual image is ",
               (out_dir / (name + ".actual.png")).string(), " (promote it with scripts/update-goldens.sh after looking at it)");
    return result;
  }
  Image expected = read_image(golden);
  // Compare what the PNG stores: 8-bit values. Round the actual the same way.
  Image quantised = actual;
  for (float& v : quantised.pixels) v = std::round(std::clamp(v, 0.0f, 1.0f) * 255.0f) / 255.0f;
  result = compare_images(expected, quantised, tolerance);
  if (!result.passed && result.same_size) write_png8(out_dir / (name + ".diff.png"), result.diff);
  return result;
}

}  // namespace mesotile
