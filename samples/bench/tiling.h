// The tiling section of mesotile-bench (tiling.cpp).
#pragma once

#include <nlohmann/json.hpp>

namespace mesotile::bench {

// tiling::parametrize (never the cache) on procedural meshes of about 10k to 400k triangles (and
// Spot, Loop-subdivided, when ../shared/assets is there): `repetitions` runs each, median and
// min/max, the size-to-size growth exponent, cones and quality per size. Prints a table and
// returns the runs as a JSON array. A run over 20 s is not repeated, and a family's next size is
// skipped (listed with its predicted time) when it would take over 240 s. quick: up to 100k
// triangles, one run each.
nlohmann::ordered_json run_tiling(bool quick);

}  // namespace mesotile::bench
