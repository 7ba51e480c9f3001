// Small height fields for the VDM tests.
#pragma once

#include <mesotile/vdm/bake.h>
#include <mesotile/vdm/height_field.h>

#include <cmath>
#include <numbers>

namespace mesotile::vdm::test {

inline BakeOptions threads(int n) {
  BakeOptions o;
  o.threads = n;
  return o;
}
inline BakeOptions budget(std::uint64_t bytes) {
  BakeOptions o;
  o.memory_budget_bytes = bytes;
  return o;
}
inline BakeOptions cancelled_by(const std::atomic<bool>& flag) {
  BakeOptions o;
  o.cancel = &flag;
  return o;
}

// A table's sampling: texels x polar angles x azimuths x curvatures, depth (tile units), the rest
// the defaults.
struct TableSize {
  int texels = 16, polar_angles = 8, azimuths = 8, curvatures = 3;
  double depth = 0.06, curvature_max = 0.5;
};
inline BakeParameters table_params(const TableSize& size) {
  BakeParameters p;
  p.texels = size.texels;
  p.polar_angles = size.polar_angles;
  p.azimuths = size.azimuths;
  p.curvatures = size.curvatures;
  p.depth = size.depth;
  p.curvature_max = size.curvature_max;
  return p;
}

inline HeightField constant_field(int w, int h, float value) {
  return HeightField(w, h, std::vector<float>(std::size_t(w) * h, value));
}

// A smooth periodic field (sums of whole-period sinusoids), values in [0, 1].
inline HeightField wavy_field(int w, int h, int shift_x = 0, int shift_y = 0) {
  std::vector<float> v(std::size_t(w) * h);
  const double tau = 2.0 * std::numbers::pi;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double x = double(i + shift_x) / w, y = double(j + shift_y) / h;
      const double value = 0.5 + 0.25 * std::sin(tau * x) * std::cos(tau * 2 * y) + 0.2 * std::sin(tau * (3 * x + y));
      v[std::size_t(j) * w + i] = float(value);
    }
  return HeightField(w, h, std::move(v));
}

// A box: high (1) in the middle square, low (`low`) around it: sharp step edges.
inline HeightField box_field(int n, float low) {
  std::vector<float> v(std::size_t(n) * n, low);
  for (int j = n / 4; j < 3 * n / 4; ++j)
    for (int i = n / 4; i < 3 * n / 4; ++i) v[std::size_t(j) * n + i] = 1.0f;
  return HeightField(n, n, std::move(v));
}

}  // namespace mesotile::vdm::test
