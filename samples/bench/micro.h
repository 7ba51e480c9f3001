// Google Benchmark measurements of the bench (micro.cpp).
#pragma once

#include <string>

namespace mesotile::bench {

// Runs the registered benchmarks (each at least min_time seconds, 3 repetitions, aggregates), prints
// Google Benchmark's table and, when json_path is not empty, writes its JSON there.
int run_micro(const std::string& json_path, double min_time);

}  // namespace mesotile::bench
