// The bake against the analytic cases of DESIGN section 3 and the test list.
#include "test_fields.h"

#include <mesotile/core/error.h>
#include <mesotile/vdm/bake.h>

#include "test_search_slices.h"
#include "theta_max_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

using namespace mesotile;
using namespace mesotile::vdm;

namespace {
BakeParameters small_params() {
  BakeParameters p;
  p.texels = 8;
  p.polar_angles = 6;
  p.azimuths = 8;
  p.curvatures = 1;
  p.depth = 0.1;
  p.compression_rank = 0;
  return p;
}
constexpr double kHalfPi = std::numbers::pi / 2;
}  // namespace

TEST(Sampling, ThetaDenseTowardGrazingCurvatureIncludesZeroDenserNearZero) {
  const auto theta = polar_angle_samples(8, 88.0 * std::numbers::pi / 180);
  EXPECT_EQ(theta.front(), 0.0);
  EXPECT_NEAR(theta.back(), 88.0 * std::numbers::pi / 180, 1e-15);
  for (std::size_t i = 2; i < theta.size(); ++i) EXPECT_LT(theta[i] - theta[i - 1], theta[i - 1] - theta[i - 2]);
  for (int n : {1, 2, 5, 16, 17}) {
    const auto c = curvature_samples(n, 0.5);
    EXPECT_EQ(c[std::size_t(curvature_zero_index(n))], 0.0) << n;
    for (std::size_t j = 1; j < c.size(); ++j) EXPECT_LT(c[j - 1], c[j]);
    if (n >= 5) {
      EXPECT_LT(c[std::size_t(curvature_zero_index(n)) + 1], 0.5 / (n / 2));  // denser near 0
    }
    if (n >= 2) {
      EXPECT_EQ(c.back(), 0.5);
    }
  }
  const auto phi = azimuth_samples(4);
  EXPECT_NEAR(phi[1], kHalfPi, 1e-15);
}

TEST(Bake, FlatConstantDepthIsDeltaOverCosTheta) {
  const HeightField field = test::constant_field(16, 16, 0.4f);
  const BakeParameters p = small_params();
  const ViewDependentTable t = bake_table(field, p, test::threads(2));
  const double delta = 0.1 * (1 - double(0.4f));
  for (int ti = 0; ti < t.dims.n_theta; ++ti)
    for (int pi = 0; pi < t.dims.n_phi; ++pi)
      for (int y = 0; y < t.dims.ny; ++y)
        for (int x = 0; x < t.dims.nx; ++x) {
          const std::size_t i = t.index(x, y, ti, pi, 0);
          ASSERT_EQ(t.coverage[i], 1);
          // Regula falsi is exact on a linear crossing; float storage leaves 1e-7 relative.
          ASSERT_NEAR(t.distance[i], delta / std::cos(t.theta[std::size_t(ti)]), 2e-7 * t.distance[i] + 1e-9)
              << "theta " << t.theta[std::size_t(ti)];
        }
  for (float v : t.theta_max) EXPECT_FLOAT_EQ(v, float(kHalfPi));
}

TEST(ReferenceMarcher, FlatConstantDepthIsExact) {
  const HeightField field = test::constant_field(8, 8, 0.25f);
  const double delta = 0.2 * (1 - double(0.25f));
  for (double theta : {0.0, 0.3, 1.0, 1.5})
    for (double phi : {0.0, 1.0, 4.0}) {
      const RayResult r = march_reference(field, 0.2, 0.3, 0.7, theta, phi, 0.0, 1e-3);
      EXPECT_TRUE(r.hit);
      EXPECT_NEAR(r.distance, delta / std::cos(theta), 1e-11);
    }
}

TEST(Bake, ConvexConstantDepthMissesBeyondAsinOneMinusDeltaC) {
  const HeightField field = test::constant_field(16, 16, 0.0f);  // delta = depth everywhere
  BakeParameters p = small_params();
  p.curvatures = 3;           // -c_max, 0, c_max
  p.curvature_max = 0.8;
  p.polar_angles = 12;
  const ViewDependentTable t = bake_table(field, p, test::threads(2));
  const double delta = p.depth, c = t.curvature[2];
  const double expected = std::asin(1 - delta * c);
  // theta_max is the largest angle under which the texel sees the surface, sampled every half
  // pixel of arc and refined by a parabola: at constant depth the maximum is a smooth peak.
  const double tolerance = 1e-5;
  for (int pi = 0; pi < t.dims.n_phi; ++pi)
    for (int y = 0; y < t.dims.ny; ++y)
      for (int x = 0; x < t.dims.nx; ++x) {
        ASSERT_NEAR(t.theta_max[t.theta_max_index(x, y, pi, 2)], expected, tolerance);
        EXPECT_FLOAT_EQ(t.theta_max[t.theta_max_index(x, y, pi, 0)], float(kHalfPi));  // concave
        for (int ti = 0; ti < t.dims.n_theta; ++ti) {
          const double theta = t.theta[std::size_t(ti)];
          EXPECT_EQ(t.coverage[t.index(x, y, ti, pi, 0)], 1) << "concave rays always hit";
          EXPECT_EQ(t.coverage[t.index(x, y, ti, pi, 2)], theta < expected ? 1 : 0) << theta;
        }
      }
  // The circle geometry directly: hits just below the angle, misses just above.
  for (double phi : {0.0, 2.0}) {
    EXPECT_TRUE(march_reference(field, delta, 0.5, 0.5, expected - 0.002, phi, c, 1e-4).hit);
    EXPECT_FALSE(march_reference(field, delta, 0.5, 0.5, expected + 0.002, phi, c, 1e-4).hit);
    EXPECT_TRUE(march_reference(field, delta, 0.5, 0.5, 1.5, phi, -c, 1e-4).hit);
  }
  // A convex hit at constant depth: the first t with R - r = delta.
  const double R = 1 / c, theta = 0.6;
  const double t_hit = R * std::cos(theta) - std::sqrt(R * R * std::cos(theta) * std::cos(theta) - 2 * R * delta + delta * delta);
  EXPECT_NEAR(march_reference(field, delta, 0.1, 0.1, theta, 0.5, c, 1e-4).distance, t_hit, 1e-10);
  for (int pi = 0; pi < t.dims.n_phi; ++pi) {
    const int ti = 4;
    EXPECT_NEAR(t.distance[t.index(3, 3, ti, pi, 2)],
                R * std::cos(t.theta[ti]) - std::sqrt(std::pow(R * std::cos(t.theta[ti]), 2) - 2 * R * delta + delta * delta), 1e-6);
  }
}

TEST(Bake, BoxHeightFieldMatchesAFineReferenceMarcher) {
  const HeightField field = test::box_field(32, 0.2f);
  BakeParameters p = small_params();
  p.curvatures = 3;
  p.curvature_max = 1.0;
  p.depth = 0.08;
  const ViewDependentTable t = bake_table(field, p, test::threads(2));
  const double pixel = 1.0 / field.width();
  std::size_t n = 0, close = 0;
  double worst = 0;
  for (int ci = 0; ci < t.dims.n_c; ++ci)
    for (int ti = 0; ti < t.dims.n_theta; ++ti)
      for (int pi = 0; pi < t.dims.n_phi; ++pi)
        for (int y = 0; y < t.dims.ny; y += 2)
          for (int x = 0; x < t.dims.nx; x += 2) {
            const std::size_t i = t.index(x, y, ti, pi, ci);
            const RayResult r = march_reference(field, p.depth, t.texel_x(x), t.texel_y(y), t.theta[ti], t.phi[pi],
                                                t.curvature[ci], pixel * 0.02);
            ASSERT_EQ(t.coverage[i] == 1, r.hit) << "theta " << t.theta[ti] << " c " << t.curvature[ci];
            if (!r.hit) continue;
            ++n;
            const double err = std::abs(t.distance[i] - r.distance);
            worst = std::max(worst, err);
            if (err < 1e-6) ++close;
            // The production step is half a pixel of travel: an edge corner can at most be
            // stepped over by that much travel along the ray.
            ASSERT_LT(err, 0.5 * pixel / std::max(std::sin(t.theta[ti]), 0.05) + 1e-6);
          }
  EXPECT_GT(double(close) / double(n), 0.97) << "worst " << worst;
}

TEST(Bake, PeriodicShiftedFieldGivesShiftedTableAndNoMissesWhereCurvatureIsNotConvex) {
  BakeParameters p = small_params();
  p.texels = 16;  // texel = pixel, so a whole-pixel shift is a whole-texel shift
  p.curvatures = 3;
  p.polar_angles = 5;
  const ViewDependentTable a = bake_table(test::wavy_field(16, 16), p, test::threads(2));
  const ViewDependentTable b = bake_table(test::wavy_field(16, 16, 5, 3), p, test::threads(2));
  for (int ci = 0; ci < 3; ++ci)
    for (int ti = 0; ti < a.dims.n_theta; ++ti)
      for (int pi = 0; pi < a.dims.n_phi; ++pi)
        for (int y = 0; y < 16; ++y)
          for (int x = 0; x < 16; ++x) {
            const std::size_t ia = a.index((x + 5) % 16, (y + 3) % 16, ti, pi, ci), ib = b.index(x, y, ti, pi, ci);
            ASSERT_EQ(a.coverage[ia], b.coverage[ib]);
            ASSERT_NEAR(a.distance[ia], b.distance[ib], 1e-5);
            if (a.curvature[ci] <= 0) {
              ASSERT_EQ(a.coverage[ia], 1) << "no false silhouettes at tile borders";
            }
          }
}

TEST(Bake, RayLeavingTheTileContinuesInTheNeighbour) {
  // A flat low field with a high wall at pixel column 0: a ray starting at pixel 30.5 and
  // travelling +x must hit the wall after wrapping across the tile border (the original
  // write-up's Figure 25 problem), not the floor far away.
  const double depth = 0.1;
  std::vector<float> w(32 * 32, 0.0f);
  for (int j = 0; j < 32; ++j) w[std::size_t(j) * 32 + 0] = 1.0f;
  const HeightField wall(32, 32, w);
  const RayResult hit = march_reference(wall, depth, 30.5 / 32, 0.5, 1.4, 0.0, 0.0, 1e-5);
  EXPECT_TRUE(hit.hit);
  const double travel = hit.distance * std::sin(1.4);
  EXPECT_GT(30.5 / 32 + travel, 31.0 / 32) << "it reached the wall across the border";
  EXPECT_LT(30.5 / 32 + travel, 32.5 / 32);
  BakeParameters p = small_params();
  p.texels = 32;
  const ViewDependentTable t = bake_table(wall, p, test::threads(1));
  const int ti = 5;  // theta_end
  EXPECT_NEAR(t.distance[t.index(30, 16, ti, 0, 0)], march_reference(wall, p.depth, t.texel_x(30), t.texel_y(16),
                                                                     t.theta[ti], 0.0, 0.0, 1e-5).distance, 1e-6);
  EXPECT_LT(t.distance[t.index(30, 16, ti, 0, 0)], 0.9 * p.depth / std::cos(t.theta[ti]));
}

TEST(Bake, SameBytesForAnyThreadCount) {
  BakeParameters p = small_params();
  p.curvatures = 3;
  const HeightField field = test::wavy_field(24, 12);  // rectangular: ny = 4
  const ViewDependentTable one = bake_table(field, p, test::threads(1));
  EXPECT_EQ(one.dims.ny, 4);
  for (int threads : {2, 3, 7}) {
    const ViewDependentTable many = bake_table(field, p, test::threads(threads));
    ASSERT_EQ(many.distance.size(), one.distance.size());
    EXPECT_EQ(std::memcmp(many.distance.data(), one.distance.data(), one.distance.size() * 4), 0) << threads;
    EXPECT_EQ(many.coverage, one.coverage);
    EXPECT_EQ(std::memcmp(many.theta_max.data(), one.theta_max.data(), one.theta_max.size() * 4), 0);
  }
}

TEST(Bake, RefusesATableOverTheMemoryBudgetBeforeAllocating) {
  BakeParameters p;
  p.texels = 4096;
  p.azimuths = 64;
  p.polar_angles = 16;
  p.curvatures = 17;
  try {
    bake_table(test::constant_field(8, 8, 0.5f), p, test::budget(std::uint64_t(1) << 30));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::MemoryBudget);
    EXPECT_NE(e.message().find("MiB"), std::string::npos) << e.message();  // it says how much
    EXPECT_NE(e.message().find("lower bake.texels"), std::string::npos) << e.message();
  }
}

TEST(Bake, CancelThrowsAndReturnsNothing) {
  std::atomic<bool> cancel{true};
  EXPECT_THROW(
      {
        try {
          bake_table(test::wavy_field(16, 16), small_params(), test::cancelled_by(cancel));
        } catch (const Error& e) {
          EXPECT_EQ(e.id(), ErrorId::Cancelled);
          throw;
        }
      },
      Error);
}

TEST(Bake, ProgressReachesTheTotal) {
  std::uint64_t last = 0, total = 0;
  BakeOptions options;
  options.progress = [&](const BakeProgress& pr) {
    last = pr.rays_done;
    total = pr.rays_total;
  };
  bake_table(test::wavy_field(16, 16), small_params(), options);
  EXPECT_EQ(last, total);
  EXPECT_EQ(total, 8u * 8 * 6 * 8);
}

namespace {

// A periodic height field h(x, y) of n x n texels as the SIMD search reads it: depths (tile
// units) in the bake's DeltaField layout, rows of `stride` floats, the columns past n wrapped,
// one row past n.
struct SearchCase {
  static constexpr int n = 64, stride = n + 65;
  static constexpr double depth = 0.05, ds = 0.5 / n;
  std::vector<float> values;
  template <class Height>
  explicit SearchCase(Height h) : values(std::size_t(stride) * std::size_t(n + 1)) {
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i < stride; ++i) values[std::size_t(j) * std::size_t(stride) + std::size_t(i)] = float(depth * (1.0 - h(i % n, j % n)));
  }
  mesotile::vdm::detail::SearchField field() const { return {values.data(), stride, n - 1, n - 1}; }
};

}  // namespace

TEST(FastBake, SearchedSlicesDropOutInAnyOrder) {
  // The SIMD theta_max search of several convex slices at once drops a slice from its list when
  // all its lanes are done, putting the list's last slice in its place (theta_max_search.cpp). In
  // the bake the slices come in rising curvature, so the last ones end first; here the first
  // ones end first (the shortest searches listed first), and each slice's best tangent and sample
  // must still be those of its own search. (Dropping the slices after a finished one instead of
  // moving the last one made this fail, checked, then undone.)
  using namespace mesotile::vdm::detail;
  const SearchCase field([](int x, int y) { return ((x / 16 + y / 16) % 2 == 0 ? 0.8 : 0.2) + 0.15 * std::sin(0.9 * x) * std::cos(1.3 * y); });
  const SearchField f = field.field();
  constexpr int n = SearchCase::n;
  constexpr double depth = SearchCase::depth, ds = SearchCase::ds;
  const test::TestSearchSlices built = test::search_slices({2.0, 1.0, 0.5, 0.06, 0.2}, depth, ds);  // search lengths: short first, the longest fourth
  const std::vector<SearchSlice>& slices = built.slices;
  constexpr int count = 21;  // full vectors and a partly filled one on every vector target (4, 8, 16 lanes)
  std::size_t found = 0;
  for (const double phi : {0.3, 2.0, 4.4}) {
    SCOPED_TRACE("phi " + std::to_string(phi));
    const float step_x = float(std::cos(phi) * n * ds), step_y = float(std::sin(phi) * n * ds);
    std::vector<float> x0(count), y0(count);
    for (int i = 0; i < count; ++i) x0[std::size_t(i)] = float(2.5 * i + 0.25), y0[std::size_t(i)] = 17.5f;
    std::vector<float> together_tan(slices.size() * count);
    std::vector<int> together_k(together_tan.size());
    search_theta_max(f, slices.data(), int(slices.size()), x0.data(), y0.data(), step_x, step_y, count, together_tan.data(),
                     together_k.data());
    found += test::expect_each_slice_alone_gives(f, slices, x0, y0, step_x, step_y, count, together_tan, together_k);
  }
  EXPECT_GT(found, 3 * slices.size() * count / 2);  // most searches found a point above tan_lo
}

TEST(FastBake, GroupBoundsChangeNoSearchResult) {
  // The SIMD search passes over a group of kSearchGroup samples where a bound from the group's
  // extreme sin, vers, cos and bound_tan and each lane's smallest delta shows that no lane can
  // improve (theta_max_search.h). Exact, not a heuristic: every slice's best tangent and sample
  // must be bit for bit those of the search that tests every sample (null bounds). The kept
  // samples, stored 8 x 8 at a time on AVX2, must be the same as well. (A bound from the group's
  // smallest sin instead of its largest made this fail, checked, then undone.)
  using namespace mesotile::vdm::detail;
  const SearchCase field([](int x, int y) { return ((x / 8 + y / 12) % 3 == 0 ? 0.9 : 0.3) + 0.1 * std::sin(0.7 * x) * std::cos(1.1 * y); });
  const SearchField f = field.field();
  constexpr int n = SearchCase::n;
  constexpr double depth = SearchCase::depth, ds = SearchCase::ds;
  const test::TestSearchSlices built = test::search_slices({0.06, 0.2, 0.5, 1.0, 2.0}, depth, ds);
  const std::vector<SearchSlice>& plain = built.slices;
  std::vector<std::vector<float>> bounds(plain.size());
  std::vector<SearchSlice> grouped = plain;
  std::size_t groups = 0;
  for (std::size_t q = 0; q < plain.size(); ++q) {
    search_group_bounds(plain[q], bounds[q]);
    grouped[q].group_bounds = bounds[q].data();
    groups += bounds[q].size() / 4;
  }
  ASSERT_GT(groups, 40u);  // long enough searches for many groups (46)
  const int lanes = search_lanes();
  const std::size_t kept_stride = 4000;
  std::size_t found = 0;
  for (const double phi : {0.0, 0.3, 2.0, 4.4}) {
    SCOPED_TRACE("phi " + std::to_string(phi));
    const float step_x = float(std::cos(phi) * n * ds), step_y = float(std::sin(phi) * n * ds);
    for (const int count : {lanes, 21}) {  // a full vector (kept samples), and full and partly filled ones
      SCOPED_TRACE("count " + std::to_string(count));
      std::vector<float> x0(static_cast<std::size_t>(count)), y0(static_cast<std::size_t>(count));
      for (int i = 0; i < count; ++i) x0[std::size_t(i)] = float(2.5 * i + 0.25), y0[std::size_t(i)] = 17.5f;
      std::vector<float> tan_a(plain.size() * std::size_t(count)), tan_b(tan_a.size());
      std::vector<int> k_a(tan_a.size()), k_b(tan_a.size());
      std::vector<float> kept_a(std::size_t(lanes) * kept_stride, -1.0f), kept_b(kept_a.size(), -2.0f);
      const SearchSamples keep_a{kept_a.data(), kept_stride}, keep_b{kept_b.data(), kept_stride};
      const bool keep = count <= lanes;
      const int end_a = search_theta_max(f, plain.data(), int(plain.size()), x0.data(), y0.data(), step_x, step_y, count,
                                         tan_a.data(), k_a.data(), keep ? &keep_a : nullptr);
      const int end_b = search_theta_max(f, grouped.data(), int(grouped.size()), x0.data(), y0.data(), step_x, step_y, count,
                                         tan_b.data(), k_b.data(), keep ? &keep_b : nullptr);
      for (std::size_t i = 0; i < tan_a.size(); ++i) {
        EXPECT_EQ(std::memcmp(&tan_a[i], &tan_b[i], sizeof(float)), 0) << "slice " << i / std::size_t(count) << " walk " << i % std::size_t(count);
        EXPECT_EQ(k_a[i], k_b[i]) << "slice " << i / std::size_t(count) << " walk " << i % std::size_t(count);
        found += k_a[i] >= 1;
      }
      if (keep) {
        ASSERT_EQ(end_a, end_b);
        ASSERT_GT(end_a, 2 * kSearchGroup);
        for (int i = 0; i < count; ++i)
          for (int k = 1; k <= end_a; ++k) {
            const std::size_t at = std::size_t(i) * kept_stride + std::size_t(k);
            ASSERT_EQ(kept_a[at], kept_b[at]) << "walk " << i << " sample " << k;
            // The sample itself, as the walks' bilinear sample takes it (bake.cpp's DeltaField::sample).
            const float px = x0[std::size_t(i)] + float(k) * step_x, py = y0[std::size_t(i)] + float(k) * step_y;
            const int ix = int(px) - (px < 0.0f), iy = int(py) - (py < 0.0f);
            const float ax = px - float(ix), ay = py - float(iy);
            const float* r0 = field.values.data() + std::size_t(iy & (n - 1)) * SearchCase::stride + std::size_t(ix & (n - 1));
            const float* r1 = r0 + SearchCase::stride;
            const float top = r0[0] + ax * (r0[1] - r0[0]), bottom = r1[0] + ax * (r1[1] - r1[0]);
            ASSERT_EQ(kept_a[at], top + ay * (bottom - top)) << "walk " << i << " sample " << k;
          }
      }
    }
  }
  EXPECT_GT(found, plain.size() * 2);  // searches found points above tan_lo
}
