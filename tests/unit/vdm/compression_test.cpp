#include "test_fields.h"

#include <mesotile/vdm/bake.h>
#include <mesotile/vdm/compression.h>

#include <gtest/gtest.h>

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
