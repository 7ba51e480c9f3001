#include <mesotile/core/error.h>
#include <mesotile/vdm/sampling.h>

#include <common/atlas_layout.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace mesotile::vdm {

TableDimensions table_dimensions(const BakeParameters& p, int map_width, int map_height) {
  TableDimensions d;
  d.nx = p.texels;
  d.ny = std::max(1, int(std::lround(double(p.texels) * map_height / map_width)));
  d.n_theta = p.polar_angles;
  d.n_phi = p.azimuths;
  d.n_c = p.curvatures;
  return d;
}

std::vector<double> polar_angle_samples(int n, double theta_end) {
  MESOTILE_ASSERT(n >= 1, "polar angle count");
  std::vector<double> out(std::size_t(n), 0.0);
  for (int i = 1; i < n; ++i) {
    const double u = 1.0 - double(i) / (n - 1);
    out[std::size_t(i)] = theta_end * (1.0 - u * u);
  }
  return out;
}

std::vector<double> azimuth_samples(int n) {
  std::vector<double> out(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) out[std::size_t(j)] = 2.0 * std::numbers::pi * j / n;
  return out;
}

int curvature_zero_index(int n) { return (n - 1) / 2; }

std::vector<double> curvature_samples(int n, double c_max) {
  MESOTILE_ASSERT(n >= 1, "curvature count");
  const int n_neg = curvature_zero_index(n);
  const int n_pos = n - 1 - n_neg;
  std::vector<double> out(std::size_t(n), 0.0);
  for (int j = 0; j < n; ++j) {
    if (j < n_neg) {
      const double v = double(n_neg - j) / n_neg;
      out[std::size_t(j)] = -c_max * v * v;
    } else if (j > n_neg) {
      const double v = double(j - n_neg) / n_pos;
      out[std::size_t(j)] = c_max * v * v;
    }
  }
  return out;
}

std::uint64_t bake_memory_bytes(const TableDimensions& d, int rank) {
  const double s = double(d.samples());
  const double thm = double(d.theta_max_samples());
  const double gutter = double(MT_ATLAS_PATCH_WIDTH(d.nx)) * MT_ATLAS_PATCH_HEIGHT(d.ny) / double(d.texels());
  const double table = s * (4 + 1) + thm * 4;                       // float d, u8 coverage, float theta_max
  const double file = s * gutter * (2 + 1) + thm * gutter * 2;      // 16-bit d, 8-bit coverage, 16-bit theta_max
  const double svd = double(rank) * double(d.rows()) * (4 + 4 * gutter) + double(d.columns()) * d.columns() * 8;
  return std::uint64_t(table + file + svd) + (std::uint64_t(1) << 20);
}

namespace {
std::string megabytes(std::uint64_t bytes) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << double(bytes) / (1024.0 * 1024.0) << " MiB";
  return out.str();
}
}  // namespace

void check_memory_budget(const TableDimensions& d, int rank, std::uint64_t budget, std::string_view source) {
  const std::uint64_t need = bake_memory_bytes(d, rank);
  if (need <= budget) return;
  std::ostringstream msg;
  msg << "the table of " << d.nx << "x" << d.ny << " texels x " << d.n_theta << " polar angles x " << d.n_phi
      << " azimuths x " << d.n_c << " curvatures (" << d.samples() << " samples) needs " << megabytes(need)
      << " to bake, more than the memory budget of " << megabytes(budget)
      << "; lower bake.texels (memory grows with its square), bake.azimuths, bake.polar_angles or "
         "bake.curvatures, or raise bake.memory_budget_mb";
  std::ostringstream expected;
  expected << "at most " << megabytes(budget);
  throw Error(ErrorId::MemoryBudget, std::string(source), msg.str(), expected.str());
}

}  // namespace mesotile::vdm
