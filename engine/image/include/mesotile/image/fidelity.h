// Fidelity metrics: how close a render is to the true-displacement reference (issue 5,
// DESIGN 8). Masks are single-channel images, > 0.5 where an object covers the pixel.
#pragma once

#include <mesotile/image/image.h>

#include <string>
#include <vector>

namespace mesotile {

struct FidelityMetrics {
  double mask_iou = 0.0;                    // |A and B| / |A or B| of the coverage masks (1 when both empty)
  double mean_color_error = 0.0;            // mean absolute colour difference inside the union of masks, 0..1
  // The same mean over two parts of the union: the interior (pixels farther than the rim width
  // from every pixel outside the intersection of the masks: what the surface looks like inside
  // its outline) and the rim (the rest of the union: outlines and their neighbourhood). 0 where
  // the part is empty.
  double interior_color_error = 0.0, rim_color_error = 0.0;
  double silhouette_distance_p99 = 0.0;     // 99th percentile of the symmetric outline distance, pixels
  double silhouette_distance_max = 0.0;
  std::size_t pixels_a = 0, pixels_b = 0, pixels_union = 0;
  std::size_t pixels_interior = 0, pixels_rim = 0;

  std::string to_json() const;
};

// Compares render `a` with render `b` (RGB or RGBA of the same size; values as stored, e.g. the
// sRGB values of a PNG) using their masks. Without masks (empty images), every pixel counts and
// all of them are interior. `rim_pixels`: the rim's width (issue 13: 3 px inside both masks).
// The image border is no outline: pixels beyond it count as covered.
inline constexpr double kDefaultRimPixels = 3.0;
FidelityMetrics measure_fidelity(const Image& a, const Image& b, const Image& mask_a, const Image& mask_b,
                                 double rim_pixels = kDefaultRimPixels);

// Outline pixels of a mask: covered pixels with an uncovered 4-neighbour (or on the image border).
std::vector<std::pair<int, int>> mask_outline(const Image& mask);

// Per-pixel error map (mean absolute RGB difference x `gain`, greyscale RGB) for contact sheets.
Image error_map(const Image& a, const Image& b, float gain = 4.0f);

// Places images side by side on a background, `gap` pixels apart (all must have equal height
// and 3 channels).
Image contact_sheet(const std::vector<Image>& images, int gap = 4, float background = 1.0f);

}  // namespace mesotile
