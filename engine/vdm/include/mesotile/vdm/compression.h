// SVD compression of the distance table (DESIGN section 4, as in the paper):
// d(x, y, theta, phi, c) ~ sum_k W_k(x, y, phi) E_k(theta, c).
//
// Column weighting (docs/PERFORMANCE.md has the measurements): the plain SVD of d spends its rank
// on grazing angles, where d = delta / cos(theta) reaches ~29 depth at 88 degrees. With
// ColumnWeighting::CosTheta the SVD factors the hit depth d cos(theta) (bounded by depth) instead:
// A diag(cos theta) = U S V^T, W = U S, and E_k(theta, c) = V_k(theta, c) / cos(theta), so the
// renderer still reconstructs d = sum_k W_k E_k with the same structure and the same lookup.
#pragma once

#include <mesotile/vdm/view_dependent_table.h>

#include <cstdint>
#include <vector>

namespace mesotile::vdm {

struct CompressedTable {
  int rank = 0;
  std::size_t rows = 0, columns = 0;
  std::vector<float> weights;     // [k][row], row as ViewDependentTable::row
  std::vector<float> components;  // [k][column], column as ViewDependentTable::column
  std::vector<double> singular_values;  // all of them, largest first (of the weighted matrix)
  // How W is stored where it is used: 4 (float), 2 (half: the GPU's RGBA16F), 1 (8 bits: RGBA8,
  // W_k = weight_offset[k] + weight_scale[k] * q with q in {0, .., 255}; `weights` holds those values).
  int weight_bytes = 4;
  std::vector<float> weight_offset, weight_scale;  // per component, 8-bit weights only

  float reconstruct(std::size_t row, std::size_t column) const {
    float sum = 0.0f;
    for (int k = 0; k < rank; ++k) sum += weights[std::size_t(k) * rows + row] * components[std::size_t(k) * columns + column];
    return sum;
  }
};

// Keeps the `rank` largest singular components (rank <= columns) of d itself (no weighting, float
// weights; the components E_k are orthonormal). Deterministic.
CompressedTable compress_table(const ViewDependentTable& table, int rank);

enum class ColumnWeighting { None, CosTheta };
struct CompressionOptions {
  int rank = 8;                                        // what meets 1% RMS of depth on the shipped materials
  ColumnWeighting weighting = ColumnWeighting::CosTheta;
  // Bits per stored weight: 32 (float), 16 (IEEE half, what an RGBA16F texel holds) or 8 (an affine
  // map per component over its range, round trip error at most (max - min) / 510 of that component).
  int weight_bits = 16;
};
// The compression the renderer uses (8x smaller than raw at <= 1% RMS of depth on the default
// table: docs/PERFORMANCE.md). Deterministic.
CompressedTable compress_table(const ViewDependentTable& table, const CompressionOptions& options);
// A compression for the renderer's vdm-compressed mode (docs/PERFORMANCE.md, "Compression", has
// the image changes per layer count): cos(theta) weighting, 8-bit weights, and the largest rank
// whose W channels (rank, the constant, theta_max of the convex slices) fit `layers` RGBA layers
// (a lookup fetches 3 per layer; the raw lookup fetches 8). At least rank 1.
CompressionOptions gpu_compression_options(const TableDimensions& dims, int layers);
// Round to the nearest IEEE half and back (what an RGBA16F texel holds).
float round_to_half(float value);
// Round v in [0, 1] (clamped) to the nearest of the 256 values q / 255 (what an RGBA8 texel holds):
// error at most 1/510.
float round_to_unorm8(float value);

// ---- What the GPU holds for a table, everything counted (render/gpu_vdm_table.cpp builds exactly
// these textures; tests/gl/vdm_memory_test.cpp checks the count against the textures it made).
// Raw: the atlas of shaders/common/atlas_layout.h as an RG16F 2D array (d, coverage), one layer per
// curvature slice. Compressed: the W layers (RGBA16F or RGBA8, 4 channels a layer: the rank's
// components, for 8-bit weights one constant channel that carries the offsets, then theta_max of
// each convex slice), and E (RGBA32F, n_theta x n_c per layer). The atlas / W images with their
// full mip chain as allocated (the lookup samples levels 0..MT_ATLAS_MAX_MIP_LEVEL); E has none.
struct GpuTableLayout {
  int width = 0, height = 0;  // one layer, level 0, texels
  int layers = 0;             // raw: n_c; compressed: W layers
  int bytes_per_texel = 0;    // raw 4 (RG16F); compressed 8 (RGBA16F) or 4 (RGBA8)
  int channels = 0;           // compressed: W channels used (rank [+ 1] + convex slices)
  int constant_channel = -1;  // compressed 8-bit: the channel that is 1 everywhere (its E holds sum_k offset_k E_k)
  std::uint64_t table_bytes = 0;       // atlas or W, every allocated mip level
  std::uint64_t components_bytes = 0;  // E
  std::uint64_t total_bytes() const { return table_bytes + components_bytes; }
};
GpuTableLayout gpu_table_layout(const TableDimensions& dims);
GpuTableLayout gpu_table_layout(const TableDimensions& dims, const CompressedTable& compressed);
// Total GPU bytes of the raw table / of the compressed one (W, theta_max, E, every mip level).
std::uint64_t gpu_table_bytes(const TableDimensions& dims);
std::uint64_t gpu_table_bytes(const TableDimensions& dims, const CompressedTable& compressed);

struct CompressionReport {
  int rank = 0;
  std::uint64_t raw_bytes = 0;         // raw atlas as the GPU holds it (d 16-bit, coverage 8-bit, gutters)
  std::uint64_t compressed_bytes = 0;  // W (weight_bytes each, gutters) + E (float)
  std::uint64_t theta_max_bytes = 0;   // theta_max (16-bit, gutters), kept raw by both forms
  std::uint64_t gpu_raw_bytes = 0;         // gpu_table_bytes(dims): everything the raw form holds on the GPU
  std::uint64_t gpu_compressed_bytes = 0;  // gpu_table_bytes(dims, compressed): W, theta_max, E, mips
  double rms_error = 0, max_error = 0; // tile units, over every sample
  double rms_fraction = 0, max_fraction = 0;  // the same as a fraction of depth
  double energy_kept = 0;              // sum of kept sigma^2 / total
};

CompressionReport measure_compression(const ViewDependentTable& table, const CompressedTable& compressed);
// Memory of the raw form alone (for rank 0).
std::uint64_t raw_atlas_bytes(const TableDimensions& dims);

}  // namespace mesotile::vdm
