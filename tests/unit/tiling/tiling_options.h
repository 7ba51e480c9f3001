// Tiling options by their three most-used fields, for the tiling tests (tiling_test.cpp,
// shared_models_tiling_test.cpp); every other field keeps TilingOptions' default.
#pragma once

#include <mesotile/tiling/tiling.h>

namespace mesotile::tiling::test {

inline TilingOptions with(double tile_size, int symmetry, Alignment align) {
  TilingOptions o;
  o.tile_size = tile_size;
  o.symmetry = symmetry;
  o.align = align;
  return o;
}

}  // namespace mesotile::tiling::test
