// Google Benchmark measurements of the bench (micro.cpp).
#pragma once

#include <mesotile/vdm/sampling.h>

#include <string>

namespace mesotile::bench {

// A table's sampling for the bench: texels x azimuths x polar angles x curvatures, the rest the defaults.
inline vdm::BakeParameters table_sampling(int texels, int azimuths, int polar_angles, int curvatures) {
  vdm::BakeParameters p;
  p.texels = texels;
  p.azimuths = azimuths;
  p.polar_angles = polar_angles;
  p.curvatures = curvatures;
  return p;
}

// Runs the registered benchmarks (each at least min_time seconds, 3 repetitions, aggregates), prints
// Google Benchmark's table and, when json_path is not empty, writes its JSON there.
int run_micro(const std::string& json_path, double min_time);

}  // namespace mesotile::bench
