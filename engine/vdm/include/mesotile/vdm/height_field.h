// A periodic height field in tile space (DESIGN section 2): H in [0, 1], white = high, the tile
// spans x in [0, 1) and y in [0, height/width) tile units, and every lookup wraps.
#pragma once

#include <mesotile/core/file.h>
#include <mesotile/image/image.h>

#include <cstdint>
#include <string>
#include <vector>

namespace mesotile::vdm {

enum class HeightChannel { Luminance, R, G, B, A };

struct HeightMapOptions {
  HeightChannel channel = HeightChannel::Luminance;  // luminance: Rec. 709 weights of R, G, B
  bool invert = false;                               // H -> 1 - H (recessed grout, ...)
};

class HeightField {
 public:
  HeightField() = default;
  // `values` is row-major, top row first (image row j is tile y = (j + 0.5) / width).
  HeightField(int width, int height, std::vector<float> values);

  int width() const { return width_; }
  int height() const { return height_; }
  // Tile extent along y in tile units (1 for a square map).
  double aspect() const { return double(height_) / double(width_); }
  float min_value() const { return min_; }
  float max_value() const { return max_; }
  const std::vector<float>& values() const { return values_; }

  // Pixel (i, j), wrapped.
  float at(int i, int j) const {
    i %= width_;
    j %= height_;
    if (i < 0) i += width_;
    if (j < 0) j += height_;
    return values_[std::size_t(j) * std::size_t(width_) + std::size_t(i)];
  }
  // Bilinear, periodic, at tile coordinates (x, y); pixel (i, j) has its centre at
  // ((i + 0.5) / width, (j + 0.5) / width).
  double sample(double x, double y) const;

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<float> values_;
  float min_ = 0.0f;
  float max_ = 0.0f;
};

// Builds the field from a decoded image. `source` names the file in errors. Throws
// Error(HeightMapInvalid) for NaN/infinite values or a missing channel; float values outside
// [0, 1] are clamped with a warning.
HeightField height_field_from_image(const Image& image, const HeightMapOptions& options, const std::string& source);
// Reads through engine/image (OpenImageIO: 8/16-bit or float, any format it reads), then
// checks the wrap edges (a warning when the tile is visibly discontinuous there).
HeightField load_height_field(const fs::path& path, const HeightMapOptions& options);

struct WrapCheck {
  double edge_step = 0;      // mean |H| jump across the wrap edges (last column/row to the first)
  double interior_step = 0;  // mean |H| jump between neighbouring pixels inside the tile
  bool discontinuous = false;
};
WrapCheck check_wrap(const HeightField& field);

// A tangent-space normal map (glTF convention: +X right, +Y up in the image, RGB = n * 0.5 + 0.5)
// of the displaced surface depth * H, by periodic central differences.
Image normal_map_from_height(const HeightField& field, double depth);

// 64-bit hash of the field's size and values (the height-map part of the atlas cache key).
std::uint64_t content_hash(const HeightField& field);

}  // namespace mesotile::vdm
