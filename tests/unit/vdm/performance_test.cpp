// The fast paths of issue 8 against their references: the production bake (float coarse march,
// Lipschitz skipping) against march_reference, and the cos(theta)-weighted compression.
#include "test_fields.h"

#include <mesotile/vdm/bake.h>
#include <mesotile/vdm/compression.h>

#include "test_search_slices.h"
#include "theta_max_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

using namespace mesotile::vdm;

namespace {
constexpr double kHalfPi = std::numbers::pi / 2;
}  // namespace

namespace {
// A rough field: sharp box edges plus fine waves, so Lipschitz steps are short in places and
// long in others.
HeightField rough_field(int n) {
  std::vector<float> v(std::size_t(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const bool box = (i / (n / 4) + j / (n / 4)) % 2 == 0;
      v[std::size_t(j) * n + i] = float((box ? 0.8 : 0.2) + 0.15 * std::sin(0.9 * i) * std::cos(1.3 * j));
    }
  return HeightField(n, n, std::move(v));
}
}  // namespace

TEST(FastBake, MatchesTheReferenceMarcherOnARoughField) {
  const HeightField field = rough_field(64);
  const BakeParameters p = test::table_params({});
  const ViewDependentTable t = bake_table(field, p, test::threads(2));
  const double pixel = 1.0 / field.width();
  std::size_t n = 0, close = 0, coverage_differs = 0, within_step = 0;
  for (int ci = 0; ci < t.dims.n_c; ++ci)
    for (int ti = 0; ti < t.dims.n_theta; ++ti)
      for (int pi = 0; pi < t.dims.n_phi; ++pi)
        for (int y = 0; y < t.dims.ny; y += 3)
          for (int x = 0; x < t.dims.nx; x += 3) {
            const std::size_t i = t.index(x, y, ti, pi, ci);
            const RayResult r = march_reference(field, p.depth, t.texel_x(x), t.texel_y(y), t.theta[ti], t.phi[pi],
                                                t.curvature[ci], pixel * 0.05);
            if ((t.coverage[i] == 1) != r.hit) {
              ++coverage_differs;  // a grazing ray touching a crest between two samples
              continue;
            }
            if (!r.hit) continue;
            ++n;
            const double err = std::abs(t.distance[i] - r.distance);
            if (err < 1e-6) ++close;
            // Half a pixel of travel per step: an edge is stepped over by at most that much; a
            // crest thinner than a step can be stepped over entirely (rare, counted).
            if (err < 0.5 * pixel / std::max(std::sin(t.theta[ti]), 0.05) + 1e-6) ++within_step;
          }
  EXPECT_GT(double(close) / double(n), 0.95);
  EXPECT_GT(double(within_step) / double(n), 0.99);
  EXPECT_LT(double(coverage_differs) / double(n), 0.005);
}

TEST(FastBake, ThetaMaxSeparatesHitsFromMissesOfTheReferenceMarcher) {
  // The walk's largest angle that hits, on convex slices of the rough field: the reference
  // marcher (1/200-pixel steps) must hit just below it and miss just above it.
  const HeightField field = rough_field(64);
  const BakeParameters p = test::table_params({.polar_angles = 4, .curvatures = 5, .curvature_max = 2.0});
  const ViewDependentTable t = bake_table(field, p, test::threads(2));
  const double pixel = 1.0 / field.width();
  // Radians either side: the walk samples every half pixel of arc, where the angle at the circle's
  // centre moves by alpha = c ds, so a crest between two samples can hide up to one sample of it
  // (0.016 rad at c = 2 here, 0.004 at c = 0.5), plus 0.001 for the crest's own curvature. Every
  // Theta the walk keeps is a true value, so it must never exceed the reference's theta_max.
  const double arc_step = p.march_step / field.width();
  std::size_t checked = 0, agree = 0, too_high = 0;
  for (int ci = 0; ci < t.dims.n_c; ++ci) {
    if (t.curvature[ci] <= 0) continue;
    for (int pi = 0; pi < t.dims.n_phi; ++pi)
      for (int y = 0; y < t.dims.ny; y += 3)
        for (int x = 0; x < t.dims.nx; x += 3) {
          const double theta_max = t.theta_max[t.theta_max_index(x, y, pi, ci)];
          ASSERT_GE(theta_max, std::asin(1 - p.depth * (1 - field.min_value()) * t.curvature[ci]) - 1e-9);
          ASSERT_LT(theta_max, kHalfPi);
          const double margin = t.curvature[ci] * arc_step + 0.001;
          if (theta_max + margin >= kHalfPi) continue;
          auto hit = [&](double theta) {
            return march_reference(field, p.depth, t.texel_x(x), t.texel_y(y), theta, t.phi[pi], t.curvature[ci], pixel * 0.005).hit;
          };
          ++checked;
          const bool below = hit(theta_max - margin), above = hit(theta_max + margin);
          if (below && !above) ++agree;
          if (!below) ++too_high;
        }
  }
  ASSERT_GT(checked, 100u);
  EXPECT_GT(double(agree) / double(checked), 0.99) << agree << " of " << checked;
  EXPECT_EQ(too_high, 0u);
}

TEST(Compression, CosThetaWeightingBoundsTheHitDepthErrorAndKeepsTheStructure) {
  const BakeParameters p = test::table_params({.depth = 0.08});
  const ViewDependentTable t = bake_table(test::wavy_field(32, 32), p, test::threads(2));
  auto hit_depth_rms = [&](const CompressedTable& c) {
    double sum2 = 0;
    for (std::size_t col = 0; col < c.columns; ++col) {
      const double ct = std::cos(t.theta[col % std::size_t(t.dims.n_theta)]);
      for (std::size_t r = 0; r < c.rows; ++r) {
        const double e = (double(c.reconstruct(r, col)) - t.distance[col * c.rows + r]) * ct;
        sum2 += e * e;
      }
    }
    return std::sqrt(sum2 / double(c.rows * c.columns));
  };
  CompressionOptions weighted;
  weighted.rank = 4;
  weighted.weight_bits = 32;
  const CompressedTable w = compress_table(t, weighted);
  const CompressedTable plain = compress_table(t, 4);
  EXPECT_LT(hit_depth_rms(w), hit_depth_rms(plain));  // the weighted SVD is optimal for d cos(theta)
  // Full rank is exact either way: d = sum_k W_k E_k still holds with E_k = V_k / cos(theta).
  weighted.rank = int(t.dims.columns());
  EXPECT_LT(measure_compression(t, compress_table(t, weighted)).max_fraction, 1e-4);
  // Half weights halve W's bytes and add little error.
  weighted.rank = 6;
  const CompressionReport f32 = measure_compression(t, compress_table(t, weighted));
  weighted.weight_bits = 16;
  const CompressionReport f16 = measure_compression(t, compress_table(t, weighted));
  EXPECT_LT(f16.compressed_bytes, f32.compressed_bytes);
  EXPECT_NEAR(f16.rms_fraction, f32.rms_fraction, 2e-3);
}

TEST(Compression, RoundToHalfIsIeeeBinary16) {
  EXPECT_EQ(round_to_half(1.0f), 1.0f);
  EXPECT_EQ(round_to_half(1.0f + 1.0f / 4096), 1.0f);           // below half a quantum (2^-10)
  EXPECT_EQ(round_to_half(1.0f + 3.0f / 2048), 1.0f + 1.0f / 512);  // 1.5 quanta: to even (2)
  EXPECT_EQ(round_to_half(-2049.0f), -2048.0f);                   // quantum 2 above 2048, ties to even
  EXPECT_EQ(round_to_half(65504.0f), 65504.0f);
  EXPECT_TRUE(std::isinf(round_to_half(1e6f)));
  EXPECT_EQ(round_to_half(std::ldexp(1.0f, -24)), std::ldexp(1.0f, -24));  // smallest subnormal
}

TEST(FastBake, SimdThetaMaxSearchGivesTheScalarWalksResult) {
  // The search across a row's texels in SIMD lanes (theta_max_search.cpp) does the scalar walk's
  // float arithmetic in the same order (no fused multiply-add) and ends on a bound rounded up, so
  // it finds the same best sample: the tables are the same bytes. Convex slices of the rough field,
  // rows whose vectors of texels span different widths of pixels: on a 256-pixel map 16 texels
  // (16 pixels apart: more than four vectors of pixels, the gathers); on a 64-pixel map 20 (3.2
  // apart, a partly filled vector: four row loads and permutes on AVX-512), 32 and 64 (2 and 1
  // apart: two), across the map's edge too.
  for (const auto& [size, texels] : {std::pair{256, 16}, std::pair{64, 20}, std::pair{64, 32}, std::pair{64, 64}}) {
    SCOPED_TRACE("map " + std::to_string(size) + ", texels " + std::to_string(texels));
    const HeightField field = rough_field(size);
    const BakeParameters p =
        test::table_params({.texels = texels, .polar_angles = 6, .azimuths = 8, .curvatures = 7, .curvature_max = 2.0});
    BakeOptions scalar = test::threads(2);
    scalar.simd_theta_max_search = false;
    const ViewDependentTable a = bake_table(field, p, scalar);
    const ViewDependentTable b = bake_table(field, p, test::threads(2));
    ASSERT_EQ(a.theta_max.size(), b.theta_max.size());
    std::size_t differ = 0, below_half_pi = 0;
    for (std::size_t i = 0; i < a.theta_max.size(); ++i) {
      differ += a.theta_max[i] != b.theta_max[i];
      below_half_pi += a.theta_max[i] < float(kHalfPi);
    }
    EXPECT_EQ(differ, 0u);
    EXPECT_GT(below_half_pi, a.theta_max.size() / 3);  // the convex slices (3 of 7) were searched
    EXPECT_EQ(a.distance, b.distance);
    EXPECT_EQ(a.coverage, b.coverage);
  }
}

TEST(FastBake, SearchOfAllConvexSlicesAtOnceGivesEachSlicesOwnSearchAndItsSamples) {
  // Issue 14: the convex slices of a row are searched together (each step's bilinear sample
  // taken once for all of them) and the samples kept for the walks. Each slice's best tangent and
  // sample must be those of its own search, and each kept sample the walk's float bilinear sample
  // (bake.cpp's DeltaField::sample, the same operations). A 64-pixel map (65 wrapped columns and
  // one row appended, as the bake lays it out), 13 walks (a partly filled vector on every target),
  // three curvatures with searches of different lengths.
  using namespace mesotile::vdm::detail;
  constexpr int n = 64, extra = 65, stride = n + extra;
  const HeightField field = rough_field(n);
  const double depth = 0.05, ds = 0.5 / n;
  std::vector<float> values(std::size_t(stride) * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i < stride; ++i) values[std::size_t(j) * stride + i] = float(depth * (1.0 - double(field.at(i, j))));
  const SearchField f{values.data(), stride, n - 1, n - 1};
  const test::TestSearchSlices built = test::search_slices({0.06, 0.5, 2.0}, depth, ds);
  const std::vector<SearchSlice>& slices = built.slices;
  ASSERT_GT(slices[0].search_end, 2 * slices[1].search_end);  // lengths differ: slices drop out at different steps
  constexpr int count = 13;
  for (const double phi : {0.3, 2.0, 4.4}) {
    SCOPED_TRACE("phi " + std::to_string(phi));
    const float step_x = float(std::cos(phi) * n * ds), step_y = float(std::sin(phi) * n * ds);
    std::vector<float> x0(count), y0(count);
    for (int i = 0; i < count; ++i) x0[std::size_t(i)] = float(2.5 * i + 0.25), y0[std::size_t(i)] = 17.5f;
    const int lanes = search_lanes();
    std::vector<float> together_tan(slices.size() * count);
    std::vector<int> together_k(slices.size() * count);
    int checked_samples = 0;
    for (int g = 0; g < count; g += lanes) {
      const int gn = std::min(lanes, count - g);
      const std::size_t kept_stride = 200;
      std::vector<float> kept(std::size_t(lanes) * kept_stride, -1.0f);
      const SearchSamples keep{kept.data(), kept_stride};
      std::vector<float> bt(slices.size() * std::size_t(gn));
      std::vector<int> bk(bt.size());
      const int kept_end = search_theta_max(f, slices.data(), int(slices.size()), x0.data() + g, y0.data() + g, step_x, step_y, gn,
                                            bt.data(), bk.data(), &keep);
      EXPECT_GE(kept_end, 1);
      EXPECT_LT(kept_end, int(kept_stride));
      for (std::size_t q = 0; q < slices.size(); ++q)
        for (int i = 0; i < gn; ++i)
          together_tan[q * count + std::size_t(g + i)] = bt[q * std::size_t(gn) + std::size_t(i)],
                                         together_k[q * count + std::size_t(g + i)] = bk[q * std::size_t(gn) + std::size_t(i)];
      for (int i = 0; i < gn; ++i)
        for (int k = 1; k <= kept_end; ++k) {
          // The walk's sample (bake.cpp DeltaField::sample), in float.
          const float px = x0[std::size_t(g + i)] + float(k) * step_x, py = y0[std::size_t(g + i)] + float(k) * step_y;
          const int ix = int(px) - (px < 0.0f), iy = int(py) - (py < 0.0f);
          const float ax = px - float(ix), ay = py - float(iy);
          const float* r0 = values.data() + std::size_t(iy & (n - 1)) * stride + std::size_t(ix & (n - 1));
          const float* r1 = r0 + stride;
          const float top = r0[0] + ax * (r0[1] - r0[0]), bottom = r1[0] + ax * (r1[1] - r1[0]);
          const float want = top + ay * (bottom - top);
          ASSERT_EQ(kept[std::size_t(i) * kept_stride + std::size_t(k)], want) << "walk " << g + i << " sample " << k;
          ++checked_samples;
        }
    }
    EXPECT_GT(checked_samples, count * 50);
    const std::size_t improved = test::expect_each_slice_alone_gives(f, slices, x0, y0, step_x, step_y, count, together_tan, together_k);
    EXPECT_GT(improved, slices.size() * count / 2);  // most searches found a point above tan_lo
  }
}
