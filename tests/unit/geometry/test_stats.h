// Error statistics for the geometry tests: median and 95th percentile of |error|.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace mesotile::test {

struct ErrorStats {
  double median = 0, p95 = 0, max = 0;
};

inline ErrorStats error_stats(std::vector<double> errors) {
  ErrorStats s;
  if (errors.empty()) return s;
  for (double& e : errors) e = std::abs(e);
  std::sort(errors.begin(), errors.end());
  s.median = errors[errors.size() / 2];
  s.p95 = errors[std::min(errors.size() - 1, std::size_t(0.95 * double(errors.size())))];
  s.max = errors.back();
  return s;
}

}  // namespace mesotile::test
