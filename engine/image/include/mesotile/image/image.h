// Images in and out of mesotile, all through OpenImageIO (kept out of this header: it is costly
// to compile). In memory an image is float, row-major, top row first, interleaved channels.
#pragma once

#include <mesotile/core/file.h>

#include <cstdint>
#include <vector>

namespace mesotile {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> pixels;  // width * height * channels values

  Image() = default;
  Image(int w, int h, int c, float fill = 0.0f) : width(w), height(h), channels(c), pixels(std::size_t(w) * h * c, fill) {}

  bool empty() const { return pixels.empty(); }
  float& at(int x, int y, int c) { return pixels[(std::size_t(y) * width + x) * channels + c]; }
  float at(int x, int y, int c) const { return pixels[(std::size_t(y) * width + x) * channels + c]; }
};

// Reads any format OpenImageIO reads; values are converted to float in [0, 1] for integer formats
// (8/16-bit), unchanged for float formats. No colour-space conversion is applied: the caller says
// what the values mean. Throws Error (FileNotFound, ImageRead) naming the file.
//
// What a file may make it allocate is checked on the header before any pixel is read: at most
// `max_bytes` of float pixels (width x height x channels x 4), 1 GiB by default (16384 x 16384
// grey, 8192 x 8192 RGBA; docs/ERRORS.md, "Limits"). A caller with a smaller budget (a fuzzer, a
// tool that only needs small maps) passes its own.
inline constexpr std::uint64_t kMaxImageBytes = std::uint64_t(1) << 30;
Image read_image(const fs::path& path, std::uint64_t max_bytes = kMaxImageBytes);

// sRGB transfer function (IEC 61966-2-1), per channel.
float linear_to_srgb(float linear);
float srgb_to_linear(float encoded);

// Writes 8-bit PNG. The values are stored as given (already encoded), clamped to [0, 1] and
// rounded; use encode_srgb first for linear colour. Atomic (temp file, then rename).
void write_png8(const fs::path& path, const Image& image);
// Writes a float (32-bit, lossless) OpenEXR. Atomic.
void write_exr(const fs::path& path, const Image& image);
// Chooses by extension: .png -> 8-bit, .exr -> float. Other extensions are an error.
void write_image(const fs::path& path, const Image& image);

// Linear colour -> sRGB-encoded values (alpha untouched when channels == 4).
Image encode_srgb(const Image& linear);

}  // namespace mesotile
