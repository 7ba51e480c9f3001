// Bake parameters and the sample positions of the VDM table (DESIGN section 3).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace mesotile::vdm {

struct BakeParameters {
  int texels = 64;                   // table texels along x (ny follows the map's aspect)
  int polar_angles = 8;              // theta samples, 0 .. max_polar_angle
  int azimuths = 16;                 // phi samples, uniform and periodic
  int curvatures = 5;                // c samples over [-curvature_max, curvature_max], 0 included
  double curvature_max = 0.5;        // tile units (c = k * s); depth * curvature_max < 1
  double max_polar_angle_deg = 88.0; // last theta sample, near grazing
  double depth = 0.05;               // tile units
  double march_step = 0.5;           // ray-march step, in height-map pixels of travel
  int compression_rank = 16;         // SVD components kept; 0 = raw only
};

struct TableDimensions {
  int nx = 0, ny = 0, n_theta = 0, n_phi = 0, n_c = 0;
  std::size_t texels() const { return std::size_t(nx) * std::size_t(ny); }
  std::size_t samples() const { return texels() * std::size_t(n_phi) * std::size_t(n_theta) * std::size_t(n_c); }
  std::size_t theta_max_samples() const { return texels() * std::size_t(n_phi) * std::size_t(n_c); }
  // The matrix of DESIGN 4: rows (x, y, phi), columns (theta, c).
  std::size_t rows() const { return texels() * std::size_t(n_phi); }
  std::size_t columns() const { return std::size_t(n_theta) * std::size_t(n_c); }
};

// ny = max(1, round(texels * map_height / map_width)).
TableDimensions table_dimensions(const BakeParameters& params, int map_width, int map_height);

// theta_i = theta_end * (1 - (1 - i/(n-1))^2), radians: spacing shrinks linearly toward grazing,
// where d = delta / cos(theta) curves fastest (docs/VDM.md has the measurements).
// Inverse: i = (n-1) * (1 - sqrt(1 - theta/theta_end)).
std::vector<double> polar_angle_samples(int n, double theta_end);
// phi_j = 2 pi j / n.
std::vector<double> azimuth_samples(int n);
// n_neg = (n-1)/2 samples below 0, n_pos = n-1-n_neg above: c = +-c_max ((j - n_neg)/side)^2.
// Inverse: j = n_neg + n_pos sqrt(c/c_max) for c >= 0, n_neg - n_neg sqrt(-c/c_max) otherwise.
std::vector<double> curvature_samples(int n, double c_max);
int curvature_zero_index(int n);

// Bytes a bake of these dimensions needs at its peak (table, file buffers, compression).
std::uint64_t bake_memory_bytes(const TableDimensions& dims, int compression_rank);
// Throws Error(MemoryBudget) before anything is allocated, saying what it needs and what to lower.
void check_memory_budget(const TableDimensions& dims, int compression_rank, std::uint64_t budget_bytes,
                         const std::string_view source = {});

}  // namespace mesotile::vdm
