#include <mesotile/core/error.h>
#include <mesotile/image/fidelity.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace mesotile {
namespace {

bool covered(const Image& mask, int x, int y) { return mask.empty() || mask.at(x, y, 0) > 0.5f; }

// Exact Euclidean distance transform to the nearest set pixel (Felzenszwalb & Huttenlocher 2012,
// "Distance transforms of sampled functions": separable lower envelope of parabolas).
void distance_transform_1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v, std::vector<double>& z) {
  const int n = int(f.size());
  const double inf = std::numeric_limits<double>::infinity();
  int k = 0;
  v[0] = 0;
  z[0] = -inf;
  z[1] = inf;
  for (int q = 1; q < n; ++q) {
    if (f[q] == inf) continue;
    if (f[v[k]] == inf) {
      v[k] = q;
      continue;
    }
    double s;
    while (true) {  // z[0] = -inf ends the loop
      s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = double(q) - v[k];
    d[q] = f[v[k]] == inf ? inf : dq * dq + f[v[k]];
  }
}

// Squared distance from every pixel to the nearest of `points`.
std::vector<double> squared_distance_to(const std::vector<std::pair<int, int>>& points, int w, int h) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> grid(std::size_t(w) * h, inf);
  for (auto [x, y] : points) grid[std::size_t(y) * w + x] = 0.0;
  const int n = std::max(w, h);
  std::vector<double> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  for (int x = 0; x < w; ++x) {  // columns
    f.resize(h); d.resize(h);
    for (int y = 0; y < h; ++y) f[y] = grid[std::size_t(y) * w + x];
    distance_transform_1d(f, d, v, z);
    for (int y = 0; y < h; ++y) grid[std::size_t(y) * w + x] = d[y];
  }
  for (int y = 0; y < h; ++y) {  // rows
    f.resize(w); d.resize(w);
    for (int x = 0; x < w; ++x) f[x] = grid[std::size_t(y) * w + x];
    distance_transform_1d(f, d, v, z);
    for (int x = 0; x < w; ++x) grid[std::size_t(y) * w + x] = d[x];
  }
  return grid;
}

}  // namespace

std::vector<std::pair<int, int>> mask_outline(const Image& mask) {
  std::vector<std::pair<int, int>> outline;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) {
      if (!covered(mask, x, y)) continue;
      const bool edge = x == 0 || y == 0 || x == mask.width - 1 || y == mask.height - 1 || !covered(mask, x - 1, y) ||
                        !covered(mask, x + 1, y) || !covered(mask, x, y - 1) || !covered(mask, x, y + 1);
      if (edge) outline.emplace_back(x, y);
    }
  return outline;
}

FidelityMetrics measure_fidelity(const Image& a, const Image& b, const Image& mask_a, const Image& mask_b, double rim_pixels) {
  if (a.width != b.width || a.height != b.height || a.channels < 3 || b.channels < 3)
    throw Error(ErrorId::ImageMismatch, "", "images to compare differ in size or have no RGB",
                "two RGB images of the same size");
  for (const Image* m : {&mask_a, &mask_b})
    if (!m->empty() && (m->width != a.width || m->height != a.height))
      throw Error(ErrorId::ImageMismatch, "", "mask size differs from the image size", "masks of the image's size");
  FidelityMetrics metrics;
  // Distance of every pixel to the nearest pixel outside both masks' intersection: the interior
  // is where that exceeds the rim width.
  std::vector<std::pair<int, int>> outside;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (!(covered(mask_a, x, y) && covered(mask_b, x, y))) outside.emplace_back(x, y);
  const auto to_outside = squared_distance_to(outside, a.width, a.height);
  std::size_t both = 0;
  double color_sum = 0.0, interior_sum = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const bool in_a = covered(mask_a, x, y), in_b = covered(mask_b, x, y);
      metrics.pixels_a += in_a;
      metrics.pixels_b += in_b;
      both += in_a && in_b;
      if (!(in_a || in_b)) continue;
      ++metrics.pixels_union;
      double e = 0.0;
      for (int c = 0; c < 3; ++c) e += std::abs(double(a.at(x, y, c)) - double(b.at(x, y, c)));
      color_sum += e / 3.0;
      if (to_outside[std::size_t(y) * a.width + x] > rim_pixels * rim_pixels) {
        ++metrics.pixels_interior;
        interior_sum += e / 3.0;
      }
    }
  metrics.pixels_rim = metrics.pixels_union - metrics.pixels_interior;
  metrics.mask_iou = metrics.pixels_union ? double(both) / double(metrics.pixels_union) : 1.0;
  metrics.mean_color_error = metrics.pixels_union ? color_sum / double(metrics.pixels_union) : 0.0;
  metrics.interior_color_error = metrics.pixels_interior ? interior_sum / double(metrics.pixels_interior) : 0.0;
  metrics.rim_color_error = metrics.pixels_rim ? (color_sum - interior_sum) / double(metrics.pixels_rim) : 0.0;

  // Symmetric outline distance: each outline pixel of one mask to the nearest outline pixel of the other.
  const auto outline_a = mask_outline(mask_a), outline_b = mask_outline(mask_b);
  if (!outline_a.empty() && !outline_b.empty() && !mask_a.empty() && !mask_b.empty()) {
    const auto to_b = squared_distance_to(outline_b, a.width, a.height);
    const auto to_a = squared_distance_to(outline_a, a.width, a.height);
    std::vector<double> distances;
    distances.reserve(outline_a.size() + outline_b.size());
    for (auto [x, y] : outline_a) distances.push_back(std::sqrt(to_b[std::size_t(y) * a.width + x]));
    for (auto [x, y] : outline_b) distances.push_back(std::sqrt(to_a[std::size_t(y) * a.width + x]));
    std::sort(distances.begin(), distances.end());
    // Nearest-rank percentile.
    const std::size_t rank = std::size_t(std::ceil(0.99 * double(distances.size()))) - 1;
    metrics.silhouette_distance_p99 = distances[std::min(rank, distances.size() - 1)];
    metrics.silhouette_distance_max = distances.back();
  } else if (outline_a.size() != outline_b.size()) {
    metrics.silhouette_distance_p99 = metrics.silhouette_distance_max = std::hypot(a.width, a.height);
  }
  return metrics;
}

std::string FidelityMetrics::to_json() const {
  // Through nlohmann-json: a metric with no pixels to measure (NaN) is written as null, never as
  // an invalid bare nan.
  const nlohmann::ordered_json j = {{"mask_iou", mask_iou},
                                    {"mean_color_error", mean_color_error},
                                    {"silhouette_distance_p99", silhouette_distance_p99},
                                    {"interior_color_error", interior_color_error},
                                    {"rim_color_error", rim_color_error},
                                    {"silhouette_distance_max", silhouette_distance_max},
                                    {"pixels_a", pixels_a},
                                    {"pixels_b", pixels_b},
                                    {"pixels_union", pixels_union},
                                    {"pixels_interior", pixels_interior},
                                    {"pixels_rim", pixels_rim}};
  return j.dump();
}

Image error_map(const Image& a, const Image& b, float gain) {
  MESOTILE_ASSERT(a.width == b.width && a.height == b.height && a.channels >= 3 && b.channels >= 3, "error map sizes");
  Image out(a.width, a.height, 3);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      float e = 0.0f;
      for (int c = 0; c < 3; ++c) e += std::abs(a.at(x, y, c) - b.at(x, y, c));
      const float v = std::min(1.0f, gain * e / 3.0f);
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = v;
    }
  return out;
}

Image contact_sheet(const std::vector<Image>& images, int gap, float background) {
  MESOTILE_ASSERT(!images.empty(), "contact sheet of nothing");
  int width = -gap;
  for (const auto& image : images) {
    MESOTILE_ASSERT(image.height == images.front().height && image.channels == 3, "contact sheet images must match");
    width += image.width + gap;
  }
  Image sheet(width, images.front().height, 3, background);
  int x0 = 0;
  for (const auto& image : images) {
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        for (int c = 0; c < 3; ++c) sheet.at(x0 + x, y, c) = image.at(x, y, c);
    x0 += image.width + gap;
  }
  return sheet;
}

}  // namespace mesotile
