// The 5D VDM function d(x, y, theta, phi, c) of DESIGN section 3, sampled, with coverage and the
// maximal view angle. In memory the distance array is exactly the matrix of DESIGN section 4,
// column-major: rows (x, y, phi) (x fastest), columns (theta, c) (theta fastest).
#pragma once

#include <mesotile/vdm/sampling.h>

#include <cstdint>
#include <vector>

namespace mesotile::vdm {

struct ViewDependentTable {
  TableDimensions dims;
  double aspect = 1.0;        // tile extent along y
  double depth = 0.0;         // tile units
  double max_polar_angle = 0; // radians, = theta.back()
  double curvature_max = 0;   // tile units
  std::vector<double> theta, phi, curvature;

  std::vector<float> distance;          // tile units, along the ray; misses filled (closest approach)
  std::vector<std::uint8_t> coverage;   // 1 hit, 0 miss
  std::vector<float> theta_max;         // radians, [c][phi][y][x]; pi/2 where every angle hits

  std::size_t row(int x, int y, int phi_index) const {
    return (std::size_t(phi_index) * dims.ny + y) * dims.nx + x;
  }
  std::size_t column(int theta_index, int c_index) const { return std::size_t(c_index) * dims.n_theta + theta_index; }
  std::size_t index(int x, int y, int theta_index, int phi_index, int c_index) const {
    return column(theta_index, c_index) * dims.rows() + row(x, y, phi_index);
  }
  std::size_t theta_max_index(int x, int y, int phi_index, int c_index) const {
    return std::size_t(c_index) * dims.rows() + row(x, y, phi_index);
  }
  // Texel centre in tile units.
  double texel_x(int x) const { return (x + 0.5) / dims.nx; }
  double texel_y(int y) const { return (y + 0.5) / dims.ny * aspect; }
};

}  // namespace mesotile::vdm
