// SVD by the Gram matrix: the table matrix A (rows (x, y, phi), columns (theta, c)) is tall and
// thin (columns = n_theta * n_c <= a few hundred), so the right singular vectors are the
// eigenvectors of A^T A (accumulated in double over blocks of rows) and W = A E. This is the
// same factorisation as a thin SVD, much cheaper, and deterministic.
#include <mesotile/core/error.h>
#include <mesotile/vdm/compression.h>

#include <common/atlas_layout.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace mesotile::vdm {

namespace {

// The SVD of A diag(w): E_k = V_k / w, W = A diag(w) V = A diag(w^2) E. With w = 1 this is the
// plain factorisation of DESIGN 4.
CompressedTable factorise(const ViewDependentTable& table, int rank, const Eigen::VectorXd& w) {
  const std::size_t rows = table.dims.rows(), cols = table.dims.columns();
  MESOTILE_ASSERT(rank >= 0 && std::size_t(rank) <= cols, "compression rank must be in [0, columns]");
  MESOTILE_ASSERT(table.distance.size() == rows * cols, "table size");
  const Eigen::Map<const Eigen::MatrixXf> A(table.distance.data(), Eigen::Index(rows), Eigen::Index(cols));

  constexpr Eigen::Index kBlock = 4096;
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(Eigen::Index(cols), Eigen::Index(cols));
  for (Eigen::Index r0 = 0; r0 < Eigen::Index(rows); r0 += kBlock) {
    const Eigen::Index n = std::min(kBlock, Eigen::Index(rows) - r0);
    const Eigen::MatrixXd block = A.middleRows(r0, n).cast<double>();
    gram.selfadjointView<Eigen::Lower>().rankUpdate(block.transpose());
  }
  gram = gram.selfadjointView<Eigen::Lower>();
  gram = w.asDiagonal() * gram * w.asDiagonal();  // (A diag(w))^T (A diag(w))
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram);
  const Eigen::VectorXd values = eigen.eigenvalues();  // ascending
  Eigen::MatrixXd E(Eigen::Index(cols), rank);
  CompressedTable out;
  out.rank = rank;
  out.rows = rows;
  out.columns = cols;
  for (Eigen::Index i = Eigen::Index(cols) - 1; i >= 0; --i) out.singular_values.push_back(std::sqrt(std::max(0.0, values(i))));
  for (int k = 0; k < rank; ++k) {
    Eigen::VectorXd v = eigen.eigenvectors().col(Eigen::Index(cols) - 1 - k);
    Eigen::Index arg;
    v.cwiseAbs().maxCoeff(&arg);
    if (v(arg) < 0) v = -v;  // a fixed sign, so the same table always gives the same bytes
    E.col(k) = v;
  }
  // W = A diag(w) V; E_k = V_k / w (the components the renderer multiplies by).
  const Eigen::MatrixXd projector = w.asDiagonal() * E;
  out.components.resize(std::size_t(rank) * cols);
  for (int k = 0; k < rank; ++k)
    for (std::size_t c = 0; c < cols; ++c)
      out.components[std::size_t(k) * cols + c] = float(E(Eigen::Index(c), k) / w(Eigen::Index(c)));
  out.weights.resize(std::size_t(rank) * rows);
  for (Eigen::Index r0 = 0; r0 < Eigen::Index(rows); r0 += kBlock) {
    const Eigen::Index n = std::min(kBlock, Eigen::Index(rows) - r0);
    const Eigen::MatrixXd W = A.middleRows(r0, n).cast<double>() * projector;
    for (int k = 0; k < rank; ++k)
      for (Eigen::Index r = 0; r < n; ++r) out.weights[std::size_t(k) * rows + std::size_t(r0 + r)] = float(W(r, k));
  }
  return out;
}

}  // namespace

CompressedTable compress_table(const ViewDependentTable& table, int rank) {
  return factorise(table, rank, Eigen::VectorXd::Ones(Eigen::Index(table.dims.columns())));
}

CompressedTable compress_table(const ViewDependentTable& table, const CompressionOptions& options) {
  const TableDimensions& d = table.dims;
  Eigen::VectorXd w = Eigen::VectorXd::Ones(Eigen::Index(d.columns()));
  if (options.weighting == ColumnWeighting::CosTheta)
    for (int c = 0; c < d.n_c; ++c)
      for (int t = 0; t < d.n_theta; ++t) w(Eigen::Index(table.column(t, c))) = std::cos(table.theta[std::size_t(t)]);
  CompressedTable out = factorise(table, std::min(options.rank, int(d.columns())), w);
  MESOTILE_ASSERT(options.weight_bits == 32 || options.weight_bits == 16 || options.weight_bits == 8, "weight bits: 32, 16 or 8");
  if (options.weight_bits == 16) {
    for (float& v : out.weights) v = round_to_half(v);
    out.weight_bytes = 2;
  } else if (options.weight_bits == 8) {
    // Per component an affine map of its range onto 0..255: W = offset + scale q.
    out.weight_bytes = 1;
    for (int k = 0; k < out.rank; ++k) {
      float* w = out.weights.data() + std::size_t(k) * out.rows;
      const auto [lo, hi] = std::minmax_element(w, w + out.rows);
      const float offset = *lo, scale = *hi > *lo ? (*hi - *lo) / 255.0f : 1.0f;
      for (std::size_t r = 0; r < out.rows; ++r) {
        const float q = std::clamp(std::nearbyint((w[r] - offset) / scale), 0.0f, 255.0f);
        w[r] = offset + scale * q;
      }
      out.weight_offset.push_back(offset);
      out.weight_scale.push_back(scale);
    }
  }
  return out;
}

float round_to_unorm8(float value) { return std::nearbyint(std::clamp(value, 0.0f, 1.0f) * 255.0f) / 255.0f; }

namespace {
// Bytes of a 2D array of width x height x layers texels with its full mip chain (1 + floor(log2 of
// the larger side) levels): what the renderer's textures allocate, though the lookup samples
// levels 0..MT_ATLAS_MAX_MIP_LEVEL only (GL_TEXTURE_MAX_LEVEL does not free the rest).
std::uint64_t mipped_bytes(int width, int height, int layers, int bytes_per_texel) {
  const int levels = 1 + int(std::floor(std::log2(double(std::max(width, height)))));
  std::uint64_t total = 0;
  for (int level = 0; level < levels; ++level, width = std::max(1, width / 2), height = std::max(1, height / 2))
    total += std::uint64_t(width) * std::uint64_t(height) * std::uint64_t(layers) * std::uint64_t(bytes_per_texel);
  return total;
}
int convex_slices(int n_c) { return n_c - 1 - (n_c - 1) / 2; }
}  // namespace

CompressionOptions gpu_compression_options(const TableDimensions& d, int layers) {
  CompressionOptions o;
  o.weighting = ColumnWeighting::CosTheta;
  o.weight_bits = 8;
  o.rank = std::clamp(4 * layers - 1 - convex_slices(d.n_c), 1, int(d.columns()));
  return o;
}

GpuTableLayout gpu_table_layout(const TableDimensions& d) {
  GpuTableLayout g;
  g.width = MT_ATLAS_SLICE_WIDTH(d.nx, d.n_phi);
  g.height = MT_ATLAS_SLICE_HEIGHT(d.ny, d.n_theta);
  g.layers = d.n_c;
  g.bytes_per_texel = 4;
  g.table_bytes = mipped_bytes(g.width, g.height, g.layers, g.bytes_per_texel);
  return g;
}

GpuTableLayout gpu_table_layout(const TableDimensions& d, const CompressedTable& ct) {
  GpuTableLayout g;
  g.width = MT_ATLAS_SLICE_WIDTH(d.nx, d.n_phi);
  g.height = MT_ATLAS_PATCH_HEIGHT(d.ny);
  const bool eight = ct.weight_bytes == 1;
  if (eight) g.constant_channel = ct.rank;
  g.channels = ct.rank + (eight ? 1 : 0) + convex_slices(d.n_c);
  g.layers = (g.channels + 3) / 4;
  g.bytes_per_texel = eight ? 4 : 8;
  g.table_bytes = mipped_bytes(g.width, g.height, g.layers, g.bytes_per_texel);
  g.components_bytes = std::uint64_t(d.n_theta) * std::uint64_t(d.n_c) * std::uint64_t(g.layers) * 16;
  return g;
}

std::uint64_t gpu_table_bytes(const TableDimensions& d) { return gpu_table_layout(d).total_bytes(); }
std::uint64_t gpu_table_bytes(const TableDimensions& d, const CompressedTable& ct) { return gpu_table_layout(d, ct).total_bytes(); }

float round_to_half(float value) {
  // IEEE 754 binary16: 1 sign, 5 exponent, 10 mantissa bits; round to nearest even.
  if (!std::isfinite(value)) return value;
  const float magnitude = std::abs(value);
  if (magnitude >= 65520.0f) return std::copysign(INFINITY, value);
  int exponent = 0;
  std::frexp(magnitude, &exponent);          // magnitude = m 2^e, m in [0.5, 1)
  exponent = std::max(exponent, -13);        // subnormal halves below 2^-14 keep a fixed quantum
  const float quantum = std::ldexp(1.0f, exponent - 11);  // 10 mantissa bits after the leading one
  return std::copysign(std::nearbyint(magnitude / quantum) * quantum, value);
}

std::uint64_t raw_atlas_bytes(const TableDimensions& d) {
  return std::uint64_t(d.n_c) * MT_ATLAS_SLICE_WIDTH(d.nx, d.n_phi) * MT_ATLAS_SLICE_HEIGHT(d.ny, d.n_theta) * (2 + 1);
}

CompressionReport measure_compression(const ViewDependentTable& table, const CompressedTable& compressed) {
  const TableDimensions& d = table.dims;
  CompressionReport rep;
  rep.rank = compressed.rank;
  rep.raw_bytes = raw_atlas_bytes(d);
  rep.theta_max_bytes = std::uint64_t(d.n_c) * MT_ATLAS_SLICE_WIDTH(d.nx, d.n_phi) * MT_ATLAS_PATCH_HEIGHT(d.ny) * 2;
  rep.compressed_bytes = std::uint64_t(compressed.rank) * MT_ATLAS_SLICE_WIDTH(d.nx, d.n_phi) * MT_ATLAS_PATCH_HEIGHT(d.ny) * std::uint64_t(compressed.weight_bytes) +
                         std::uint64_t(compressed.rank) * compressed.columns * 4;
  rep.gpu_raw_bytes = gpu_table_bytes(d);
  rep.gpu_compressed_bytes = gpu_table_bytes(d, compressed);
  double sum2 = 0, worst = 0;
  for (std::size_t c = 0; c < compressed.columns; ++c)
    for (std::size_t r = 0; r < compressed.rows; ++r) {
      const double e = double(compressed.reconstruct(r, c)) - table.distance[c * compressed.rows + r];
      sum2 += e * e;
      worst = std::max(worst, std::abs(e));
    }
  const double n = double(compressed.rows * compressed.columns);
  rep.rms_error = n > 0 ? std::sqrt(sum2 / n) : 0;
  rep.max_error = worst;
  rep.rms_fraction = rep.rms_error / table.depth;
  rep.max_fraction = rep.max_error / table.depth;
  double total = 0, kept = 0;
  for (std::size_t k = 0; k < compressed.singular_values.size(); ++k) {
    const double e = compressed.singular_values[k] * compressed.singular_values[k];
    total += e;
    if (int(k) < compressed.rank) kept += e;
  }
  rep.energy_kept = total > 0 ? kept / total : 1.0;
  return rep;
}

}  // namespace mesotile::vdm
