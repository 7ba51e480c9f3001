// The baked atlas file (DESIGN section 4): a self-describing text header (key = value lines,
// magic, format version, dimensions, samples, depth, curvature range, cache key, checksums),
// then binary sections in the raw atlas layout of shaders/common/atlas_layout.h.
// Written atomically; a truncated, corrupt or wrong-version file is detected, never half-read.
#pragma once

#include <mesotile/core/file.h>
#include <mesotile/vdm/compression.h>
#include <mesotile/vdm/height_field.h>
#include <mesotile/vdm/view_dependent_table.h>

#include <cstdint>
#include <optional>
#include <string>

namespace mesotile::vdm {

// Bumped whenever the bake's output for the same input changes (part of the cache key).
inline constexpr int kBakerVersion = 3;  // 3: the closed-form crossing (crossing.h), 2026-12-20

// Hash of the height field's content, every bake parameter and the baker version.
std::uint64_t bake_cache_key(const HeightField& field, const BakeParameters& params);

struct AtlasFile {
  std::string name;
  std::uint64_t cache_key = 0;
  int baker_version = 0;
  ViewDependentTable table;                 // distance dequantized from 16 bits
  std::optional<CompressedTable> compressed;
  double distance_scale = 0;                // d = value / 65535 * distance_scale
};

void write_atlas_file(const fs::path& path, const std::string& name, std::uint64_t cache_key,
                      const ViewDependentTable& table, const CompressedTable* compressed);
// Throws FileNotFound, AtlasVersion (another format version), AtlasCorrupt (bad magic, header,
// size or checksum), naming the file.
AtlasFile read_atlas_file(const fs::path& path);
// The cache key in a file's header if the header is intact, without reading the data.
std::optional<std::uint64_t> peek_atlas_cache_key(const fs::path& path);

// The tiled patches of curvature slice `c_index` (like the original write-up's Figure 9):
// red = d / max d of the patches of its polar angle, green = miss, with the gutters. 8-bit PNG, atomic.
void write_atlas_preview(const fs::path& path, const ViewDependentTable& table, int c_index);

}  // namespace mesotile::vdm
