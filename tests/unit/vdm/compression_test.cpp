#include "test_fields.h"

#include <mesotile/vdm/bake.h>
#include <mesotile/vdm/compression.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace mesotile::vdm;

namespace {
ViewDependentTable small_table() {
  BakeParameters p;
  p.texels = 16;
  p.polar_angles = 6;
  p.azimuths = 8;
  p.curvatures = 3;
  p.depth = 0.08;
  return bake_table(test::wavy_field(32, 32), p, test::threads(2));
}
}  // namespace

TEST(Compression, ErrorFallsAsTheRankGrowsAndFullRankIsExact) {
  const ViewDependentTable t = small_table();
  double previous = 1e300;
  for (int rank : {1, 2, 4, 8, 12}) {
    const CompressionReport r = measure_compression(t, compress_table(t, rank));
    EXPECT_LE(r.rms_error, previous * (1 + 1e-9)) << rank;
    EXPECT_LE(r.rms_error, r.max_error);
    previous = r.rms_error;
  }
  const CompressionReport full = measure_compression(t, compress_table(t, int(t.dims.columns())));
  EXPECT_LT(full.max_fraction, 1e-4);
  EXPECT_NEAR(full.energy_kept, 1.0, 1e-12);
}

TEST(Compression, ReportMatchesAnIndependentRecomputation) {
  const ViewDependentTable t = small_table();
  const int rank = 4;
  const CompressedTable c = compress_table(t, rank);
  const CompressionReport r = measure_compression(t, c);
  double sum2 = 0, worst = 0;
  std::size_t n = 0;
  for (int ci = 0; ci < t.dims.n_c; ++ci)
    for (int ti = 0; ti < t.dims.n_theta; ++ti)
      for (int pi = 0; pi < t.dims.n_phi; ++pi)
        for (int y = 0; y < t.dims.ny; ++y)
          for (int x = 0; x < t.dims.nx; ++x) {
            double d = 0;  // sum_k W_k(x, y, phi) E_k(theta, c)
            for (int k = 0; k < rank; ++k)
              d += double(c.weights[std::size_t(k) * c.rows + t.row(x, y, pi)]) * c.components[std::size_t(k) * c.columns + t.column(ti, ci)];
            const double e = d - t.distance[t.index(x, y, ti, pi, ci)];
            sum2 += e * e;
            worst = std::max(worst, std::abs(e));
            ++n;
          }
  EXPECT_NEAR(r.rms_error, std::sqrt(sum2 / n), 1e-6 * r.rms_error + 1e-9);
  EXPECT_NEAR(r.max_error, worst, 1e-6 * worst + 1e-9);
  EXPECT_NEAR(r.rms_fraction, r.rms_error / 0.08, 1e-12);
  // Components are orthonormal.
  for (int a = 0; a < rank; ++a)
    for (int b = 0; b < rank; ++b) {
      double dot = 0;
      for (std::size_t k = 0; k < c.columns; ++k) dot += double(c.components[a * c.columns + k]) * c.components[b * c.columns + k];
      EXPECT_NEAR(dot, a == b ? 1.0 : 0.0, 1e-5);
    }
  EXPECT_LT(r.compressed_bytes, r.raw_bytes);
}

TEST(Compression, DeterministicBytes) {
  const ViewDependentTable t = small_table();
  const CompressedTable a = compress_table(t, 3), b = compress_table(t, 3);
  EXPECT_EQ(a.weights, b.weights);
  EXPECT_EQ(a.components, b.components);
}

TEST(Compression, RoundToUnorm8IsWithinHalfAQuantumAndExactOnItsValues) {
  double worst = 0;
  for (int i = 0; i <= 100000; ++i) {
    const float v = float(i) / 100000.0f;
    worst = std::max(worst, std::abs(double(round_to_unorm8(v)) - v));
  }
  EXPECT_LE(worst, 1.0 / 510 + 1e-7);
  EXPECT_GT(worst, 0.99 / 510);  // the bound is reached: it is the quantum's half, not less
  for (int q = 0; q <= 255; ++q) EXPECT_EQ(round_to_unorm8(float(q) / 255.0f), float(q) / 255.0f);
  EXPECT_EQ(round_to_unorm8(-0.3f), 0.0f);
  EXPECT_EQ(round_to_unorm8(1.7f), 1.0f);
}

TEST(Compression, EightBitWeightsStayWithinHalfAStepOfTheirComponentsRange) {
  const ViewDependentTable t = small_table();
  CompressionOptions o;
  o.rank = 6;
  o.weight_bits = 32;
  const CompressedTable exact = compress_table(t, o);
  o.weight_bits = 8;
  const CompressedTable q = compress_table(t, o);
  ASSERT_EQ(q.weight_bytes, 1);
  ASSERT_EQ(q.weight_offset.size(), 6u);
  ASSERT_EQ(q.components, exact.components);  // only W is quantised
  // Round trip: |W8 - W| <= scale / 2 (scale = range / 255), up to float rounding of offset + scale q.
  for (int k = 0; k < q.rank; ++k) {
    const float* a = exact.weights.data() + std::size_t(k) * exact.rows;
    const auto [lo, hi] = std::minmax_element(a, a + exact.rows);
    EXPECT_FLOAT_EQ(q.weight_offset[std::size_t(k)], *lo);
    EXPECT_FLOAT_EQ(q.weight_scale[std::size_t(k)], (*hi - *lo) / 255.0f);
    const double bound = 0.5 * q.weight_scale[std::size_t(k)] * (1 + 1e-4) + 1e-6 * std::max(std::abs(*lo), std::abs(*hi));
    for (std::size_t r = 0; r < q.rows; ++r) {
      const float w = q.weights[std::size_t(k) * q.rows + r];
      ASSERT_LE(std::abs(double(w) - a[r]), bound) << "component " << k;
      // On the grid: an integer level between 0 and 255.
      const double level = (double(w) - q.weight_offset[std::size_t(k)]) / q.weight_scale[std::size_t(k)];
      ASSERT_NEAR(level, std::round(level), 1e-3);
      ASSERT_GE(std::round(level), 0.0);
      ASSERT_LE(std::round(level), 255.0);
    }
  }
  // d changes by at most sum_k |E_k| scale_k / 2 at every sample.
  for (std::size_t c = 0; c < q.columns; ++c) {
    double bound = 0;
    for (int k = 0; k < q.rank; ++k) bound += std::abs(q.components[std::size_t(k) * q.columns + c]) * 0.5 * q.weight_scale[std::size_t(k)];
    for (std::size_t r = 0; r < q.rows; ++r)
      ASSERT_LE(std::abs(double(q.reconstruct(r, c)) - exact.reconstruct(r, c)), bound * (1 + 1e-3) + 1e-6);
  }
}

TEST(Compression, GpuBytesCountEveryTextureTheRendererMakes) {
  // The paper's table: 128 x 128 texels, 8 polar angles, 32 azimuths, 16 curvatures (8 convex).
  TableDimensions d;
  d.nx = d.ny = 128;
  d.n_theta = 8;
  d.n_phi = 32;
  d.n_c = 16;
  const std::uint64_t w = 32 * 132, h = 132;  // one W layer: n_phi patches of 128 + 2 gutters each side
  // The full mip chain as allocated: 1 + floor(log2(4224)) = 13 levels, each side halved (at least 1).
  auto chain = [](std::uint64_t width, std::uint64_t height) {
    std::uint64_t texels = 0;
    for (int level = 0; level < 13; ++level, width = std::max<std::uint64_t>(1, width / 2), height = std::max<std::uint64_t>(1, height / 2))
      texels += width * height;
    return texels;
  };
  // Raw: RG16F, 16 layers of 32 x 8 patches.
  EXPECT_EQ(gpu_table_bytes(d), 16 * 4 * chain(w, 8 * h));
  EXPECT_GT(gpu_table_bytes(d), 16 * 4 * (w * 8 * h + (w / 2) * (8 * h / 2)));  // more than levels 0 and 1
  CompressedTable ct;
  ct.rank = 24;
  ct.rows = d.rows();
  ct.columns = d.columns();
  ct.weight_bytes = 2;
  // Half: 24 components + 8 theta_max = 8 RGBA16F layers, plus E (8 x 16 RGBA32F per layer).
  GpuTableLayout g = gpu_table_layout(d, ct);
  EXPECT_EQ(g.layers, 8);
  EXPECT_EQ(g.channels, 32);
  EXPECT_EQ(g.constant_channel, -1);
  EXPECT_EQ(g.table_bytes, 8 * 8 * chain(w, h));
  EXPECT_EQ(g.components_bytes, 8u * 16 * 8 * 16);
  EXPECT_EQ(gpu_table_bytes(d, ct), g.table_bytes + g.components_bytes);
  // 8-bit: one more channel (the offsets' constant), 4 bytes a texel: 9 RGBA8 layers.
  ct.weight_bytes = 1;
  g = gpu_table_layout(d, ct);
  EXPECT_EQ(g.channels, 33);
  EXPECT_EQ(g.constant_channel, 24);
  EXPECT_EQ(g.layers, 9);
  EXPECT_EQ(g.table_bytes, 9 * 4 * chain(w, h));
  // The renderer's setting for the shipped tables (64 x 64, 5 curvatures: 2 convex): rank 5 + the
  // constant + 2 theta_max = 8 channels, 2 RGBA8 layers.
  TableDimensions shipped{64, 64, 8, 16, 5};
  const CompressionOptions production = gpu_compression_options(shipped, 2);
  EXPECT_EQ(production.rank, 5);
  EXPECT_EQ(production.weight_bits, 8);
  EXPECT_EQ(gpu_compression_options(d, 10).rank, 31);  // paper: 40 channels - 1 - 8
  // measure_compression reports the same counts.
  const ViewDependentTable t = small_table();
  CompressionOptions o;
  o.rank = 4;
  const CompressedTable c = compress_table(t, o);
  const CompressionReport r = measure_compression(t, c);
  EXPECT_EQ(r.gpu_raw_bytes, gpu_table_bytes(t.dims));
  EXPECT_EQ(r.gpu_compressed_bytes, gpu_table_bytes(t.dims, c));
  EXPECT_GT(r.gpu_compressed_bytes, r.compressed_bytes);  // theta_max and mips counted too
}
