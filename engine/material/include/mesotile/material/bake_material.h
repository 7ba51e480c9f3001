// Baking a material into its atlas file, with the cache of DESIGN section 4: the file's header
// carries a hash of the height-map content, the bake parameters and the baker version; an
// unchanged material never rebakes, a changed one always does, a corrupt file is rebaked.
#pragma once

#include <mesotile/material/material.h>
#include <mesotile/vdm/bake.h>
#include <mesotile/vdm/compression.h>

#include <atomic>
#include <functional>
#include <optional>
#include <string>

namespace mesotile::material {

struct BakeRequest {
  fs::path out_dir;       // <out_dir>/<name>.vdm, <name>.preview.png, <name>.normal.png
  int threads = 0;        // 0: all cores
  bool force = false;     // rebake even when the cache is valid
  std::function<void(const vdm::BakeProgress&)> progress;
  const std::atomic<bool>* cancel = nullptr;
};

struct BakeOutcome {
  std::string name;
  fs::path atlas, preview, normal_map;  // normal_map: derived one, empty when the material names one
  bool cache_hit = false;
  std::string reason;                   // why it was (re)baked: "no atlas yet", "inputs changed", ...
  std::uint64_t cache_key = 0;
  vdm::TableDimensions dims;
  std::uint64_t rays = 0;
  std::uint64_t memory_bytes = 0;       // peak estimate of the bake
  double bake_seconds = 0;              // the ray march alone
  double total_seconds = 0;
  std::optional<vdm::CompressionReport> compression;
};

// Paths of a material's outputs in `out_dir`.
fs::path atlas_path(const Material& material, const fs::path& out_dir);

// Bakes (or finds in the cache) one material. Throws Error: MemoryBudget (before allocating),
// Cancelled (nothing written, the previous file kept), HeightMapInvalid, FileNotFound, ...
BakeOutcome bake_material(const Material& material, const BakeRequest& request);

}  // namespace mesotile::material
