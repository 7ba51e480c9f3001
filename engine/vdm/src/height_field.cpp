#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/core/hash.h>
#include <mesotile/vdm/height_field.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mesotile::vdm {

HeightField::HeightField(int width, int height, std::vector<float> values)
    : width_(width), height_(height), values_(std::move(values)) {
  MESOTILE_ASSERT(width > 0 && height > 0, "height field size");
  MESOTILE_ASSERT(values_.size() == std::size_t(width) * std::size_t(height), "height field value count");
  const auto [lo, hi] = std::minmax_element(values_.begin(), values_.end());
  min_ = *lo;
  max_ = *hi;
}

double HeightField::sample(double x, double y) const {
  const double fx = x * width_ - 0.5;
  const double fy = y * width_ - 0.5;
  const double ix = std::floor(fx);
  const double iy = std::floor(fy);
  const double ax = fx - ix;
  const double ay = fy - iy;
  // Wrap once with a floating modulo, so huge coordinates cannot overflow an int.
  int i0 = int(ix - width_ * std::floor(ix / width_));
  int j0 = int(iy - height_ * std::floor(iy / height_));
  if (i0 >= width_) i0 -= width_;
  if (j0 >= height_) j0 -= height_;
  const int i1 = i0 + 1 == width_ ? 0 : i0 + 1;
  const int j1 = j0 + 1 == height_ ? 0 : j0 + 1;
  const float* r0 = values_.data() + std::size_t(j0) * width_;
  const float* r1 = values_.data() + std::size_t(j1) * width_;
  const double top = r0[i0] + ax * (double(r0[i1]) - r0[i0]);
  const double bottom = r1[i0] + ax * (double(r1[i1]) - r1[i0]);
  return top + ay * (bottom - top);
}

HeightField height_field_from_image(const Image& image, const HeightMapOptions& options, const std::string& source) {
  if (image.width <= 0 || image.height <= 0 || image.channels <= 0)
    throw Error(ErrorId::HeightMapInvalid, source, "height map has no pixels");
  int channel = -1;
  switch (options.channel) {
    case HeightChannel::Luminance: channel = -1; break;
    case HeightChannel::R: channel = 0; break;
    case HeightChannel::G: channel = 1; break;
    case HeightChannel::B: channel = 2; break;
    case HeightChannel::A: channel = 3; break;
  }
  if (channel >= image.channels) {
    std::ostringstream msg;
    msg << "height map has " << image.channels << " channel(s), channel " << "RGBA"[channel] << " asked for";
    throw Error(ErrorId::HeightMapInvalid, source, msg.str(), "a channel the image has, or \"luminance\"");
  }
  std::vector<float> values(std::size_t(image.width) * image.height);
  std::size_t clamped = 0;
  for (int j = 0; j < image.height; ++j)
    for (int i = 0; i < image.width; ++i) {
      float h;
      if (channel >= 0) {
        h = image.at(i, j, channel);
      } else if (image.channels >= 3) {
        h = 0.2126f * image.at(i, j, 0) + 0.7152f * image.at(i, j, 1) + 0.0722f * image.at(i, j, 2);
      } else {
        h = image.at(i, j, 0);  // grey or grey + alpha
      }
      if (!std::isfinite(h)) {
        std::ostringstream msg;
        msg << "height map has a non-finite value at pixel (" << i << ", " << j << ")";
        throw Error(ErrorId::HeightMapInvalid, source, msg.str(), "finite heights in [0, 1]");
      }
      if (h < 0.0f || h > 1.0f) {
        ++clamped;
        h = std::clamp(h, 0.0f, 1.0f);
      }
      values[std::size_t(j) * image.width + i] = options.invert ? 1.0f - h : h;
    }
  if (clamped) log::warn(source, ": ", clamped, " height value(s) outside [0, 1] clamped");
  return HeightField(image.width, image.height, std::move(values));
}

HeightField load_height_field(const fs::path& path, const HeightMapOptions& options) {
  HeightField field = height_field_from_image(read_image(path), options, path.string());
  const WrapCheck wrap = check_wrap(field);
  if (wrap.discontinuous)
    log::warn(path.string(), ": the height map is not tileable: the mean jump across its wrap edges is ",
              wrap.edge_step, " against ", wrap.interior_step,
              " between neighbouring pixels inside; seams will show at tile borders");
  return field;
}

WrapCheck check_wrap(const HeightField& f) {
  WrapCheck result;
  const int w = f.width(), h = f.height();
  double edge = 0, interior = 0;
  std::size_t n_edge = 0, n_interior = 0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double right = std::abs(double(f.at(i + 1, j)) - f.at(i, j));
      const double down = std::abs(double(f.at(i, j + 1)) - f.at(i, j));
      if (w > 1) {
        if (i == w - 1) { edge += right; ++n_edge; } else { interior += right; ++n_interior; }
      }
      if (h > 1) {
        if (j == h - 1) { edge += down; ++n_edge; } else { interior += down; ++n_interior; }
      }
    }
  result.edge_step = n_edge ? edge / n_edge : 0;
  result.interior_step = n_interior ? interior / n_interior : 0;
  // A wrap edge jumping 3x more than the typical neighbour step (and visibly, > 2% of the range).
  result.discontinuous = result.edge_step > 3.0 * result.interior_step + 0.02;
  return result;
}

Image normal_map_from_height(const HeightField& f, double depth) {
  Image out(f.width(), f.height(), 3);
  const double scale = depth * f.width() * 0.5;  // dH/dpixel -> d(height in tile units)/d(tile units)
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i) {
      const double dx = (double(f.at(i + 1, j)) - f.at(i - 1, j)) * scale;
      const double drow = (double(f.at(i, j + 1)) - f.at(i, j - 1)) * scale;
      // Image +Y is up, i.e. toward decreasing rows: n = (-dh/dx, +dh/drow, 1).
      const double nx = -dx, ny = drow, nz = 1.0;
      const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
      out.at(i, j, 0) = float(nx / len * 0.5 + 0.5);
      out.at(i, j, 1) = float(ny / len * 0.5 + 0.5);
      out.at(i, j, 2) = float(nz / len * 0.5 + 0.5);
    }
  return out;
}

std::uint64_t content_hash(const HeightField& f) {
  Hasher h;
  h.u64(std::uint64_t(f.width())).u64(std::uint64_t(f.height()));
  h.bytes(f.values().data(), f.values().size() * sizeof(float));
  return h.digest();
}

}  // namespace mesotile::vdm
