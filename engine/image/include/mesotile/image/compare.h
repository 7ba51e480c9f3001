// Image comparison for tests and tools, in one place.
//
// Two images match when no channel differs by more than `max_difference` on more than
// `max_failing_fraction` of the pixels. These follow Filament's presubmit policy for renders on
// Mesa's llvmpipe: a few pixels along triangle edges may round differently across LLVM versions.
#pragma once

#include <mesotile/image/image.h>

#include <string>

namespace mesotile {

struct ImageTolerance {
  float max_difference = 5.0f / 255.0f;     // per channel, in stored units
  double max_failing_fraction = 0.001;      // pixels whose difference exceeds max_difference
};

struct ImageComparison {
  bool same_size = false;
  float max_difference = 0.0f;       // largest channel difference over all pixels
  double mean_difference = 0.0;      // mean over pixels of the largest channel difference
  std::size_t failing_pixels = 0;    // pixels over the tolerance's max_difference
  double failing_fraction = 0.0;
  bool passed = false;
  Image diff;                        // RGB: the per-pixel difference, amplified, red where failing

  std::string summary() const;
};

ImageComparison compare_images(const Image& expected, const Image& actual, const ImageTolerance& tolerance = {});

// Compares `actual` with the golden PNG at `golden`. On failure (or when the golden is missing)
// writes `<out_dir>/<name>.actual.png` and `<out_dir>/<name>.diff.png`; the actual is always
// written so that scripts/update-goldens.sh can promote it after a person has looked at it.
ImageComparison compare_with_golden(const fs::path& golden, const Image& actual_png_values, const fs::path& out_dir,
                                    const std::string& name, const ImageTolerance& tolerance = {});

}  // namespace mesotile
