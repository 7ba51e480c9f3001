// The bench's summary of repeated measurements: median and range.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace mesotile::bench {

struct Spread {
  double median = 0, min = 0, max = 0;
  std::size_t count = 0;
};

// Median (the mean of the middle two for an even count), min and max; all 0 for no values.
inline Spread spread(std::vector<double> values) {
  Spread s;
  s.count = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  s.median = n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  s.min = values.front();
  s.max = values.back();
  return s;
}

}  // namespace mesotile::bench
