// Search slices (theta_max_search.h) for the tests of the SIMD theta_max search, built as the bake
// builds them: per curvature c its arc tables for steps of ds tile units (sin, cos and versine of
// the arc angle k ds c, the bound on tan Theta past sample k) and its start tan(asin(1 - depth c)).
#pragma once

#include "theta_max_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <vector>

namespace mesotile::vdm::test {

struct TestSearchSlices {
  struct Tables {
    std::vector<float> sin_a, cos_a, vers_a, bound;
  };
  std::vector<Tables> tables;               // owned here; the slices point into them
  std::vector<detail::SearchSlice> slices;  // one per curvature, in the order given
};

inline TestSearchSlices search_slices(std::initializer_list<double> curvatures, double depth, double ds) {
  TestSearchSlices out;
  for (const double c : curvatures) {
    const double theta_lo = std::asin(1.0 - depth * c);
    const int end = int(std::ceil((std::numbers::pi - 2.0 * theta_lo) / c / ds));
    TestSearchSlices::Tables t;
    for (int k = 0; k <= end; ++k) {
      const double a = k * ds * c, h = std::sin(0.5 * a);
      t.sin_a.push_back(float(std::sin(a)));
      t.cos_a.push_back(float(std::cos(a)));
      t.vers_a.push_back(float(2.0 * h * h));
      t.bound.push_back(k == 0 ? std::numeric_limits<float>::infinity() : std::nextafter(float(1.0 / std::tan(0.5 * a)), 1e30f));
    }
    out.tables.push_back(std::move(t));
    out.slices.push_back({nullptr, nullptr, nullptr, nullptr, end, float(c), float(std::tan(theta_lo))});
  }
  for (std::size_t q = 0; q < out.slices.size(); ++q) {
    const TestSearchSlices::Tables& t = out.tables[q];
    out.slices[q].sin_a = t.sin_a.data(), out.slices[q].cos_a = t.cos_a.data(), out.slices[q].vers_a = t.vers_a.data();
    out.slices[q].bound_tan = t.bound.data();
  }
  return out;
}

// Each slice searched alone gives what the search of all slices at once gave it (tan and sample
// per walk, `together_*` laid out slice by slice); returns how many searches found a sample above
// the slice's start (k >= 1).
inline std::size_t expect_each_slice_alone_gives(const detail::SearchField& f, const std::vector<detail::SearchSlice>& slices,
                                                 const std::vector<float>& x0, const std::vector<float>& y0, float step_x,
                                                 float step_y, int count, const std::vector<float>& together_tan,
                                                 const std::vector<int>& together_k) {
  std::size_t improved = 0;
  for (std::size_t q = 0; q < slices.size(); ++q) {
    std::vector<float> alone_tan(static_cast<std::size_t>(count));
    std::vector<int> alone_k(static_cast<std::size_t>(count));
    detail::search_theta_max(f, slices[q], x0.data(), y0.data(), step_x, step_y, count, alone_tan.data(), alone_k.data());
    for (int i = 0; i < count; ++i) {
      EXPECT_EQ(together_tan[q * std::size_t(count) + std::size_t(i)], alone_tan[std::size_t(i)]) << "slice " << q << " walk " << i;
      EXPECT_EQ(together_k[q * std::size_t(count) + std::size_t(i)], alone_k[std::size_t(i)]) << "slice " << q << " walk " << i;
      improved += alone_k[std::size_t(i)] >= 1;
    }
  }
  return improved;
}

}  // namespace mesotile::vdm::test
