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
  int weight_bytes = 4;  // how W is stored where it is used: 4 (float), 2 (half: the GPU's RGBA16F)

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
  bool half_weights = true;                            // round W to half precision (what the GPU stores)
};
// The compression the renderer uses (8x smaller than raw at <= 1% RMS of depth on the default
// table: docs/PERFORMANCE.md). Deterministic.
CompressedTable compress_table(const ViewDependentTable& table, const CompressionOptions& options);
// Round to the nearest IEEE half and back (what an RGBA16F texel holds).
float round_to_half(float value);

struct CompressionReport {
  int rank = 0;
  std::uint64_t raw_bytes = 0;         // raw atlas as the GPU holds it (d 16-bit, coverage 8-bit, gutters)
  std::uint64_t compressed_bytes = 0;  // W (weight_bytes each, gutters) + E (float)
  std::uint64_t theta_max_bytes = 0;   // theta_max (16-bit, gutters), kept raw by both forms
  double rms_error = 0, max_error = 0; // tile units, over every sample
  double rms_fraction = 0, max_fraction = 0;  // the same as a fraction of depth
  double energy_kept = 0;              // sum of kept sigma^2 / total
};

CompressionReport measure_compression(const ViewDependentTable& table, const CompressedTable& compressed);
// Memory of the raw form alone (for rank 0).
std::uint64_t raw_atlas_bytes(const TableDimensions& dims);

}  // namespace mesotile::vdm
