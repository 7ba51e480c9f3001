// Material files (TOML) through material::parse_material, as if the file were in materials/ (so
// the shipped materials' relative image paths resolve), then the table size and memory budget
// check the bake does before allocating, for a 512 x 256 height map.
#include "fuzz_support.h"

#include <mesotile/material/material.h>
#include <mesotile/vdm/sampling.h>

#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mesotile::fuzz::quiet();
  static const mesotile::fs::path path = mesotile::fs::path(MESOTILE_SOURCE_DIR) / "materials/fuzz-input.toml";
  try {
    const auto m = mesotile::material::parse_material(std::string_view(reinterpret_cast<const char*>(data), size), path);
    const auto dims = mesotile::vdm::table_dimensions(m.bake.parameters, 512, 256);
    mesotile::vdm::check_memory_budget(dims, m.bake.parameters.compression_rank, m.bake.memory_budget_mb << 20, path.string());
    (void)mesotile::material::explain_material(m);
  } catch (const mesotile::Error&) {
  }
  return 0;
}
