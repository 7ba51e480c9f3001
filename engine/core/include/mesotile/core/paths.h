// Where the engine finds its own files. Each can be overridden by an environment variable, so an
// installed or relocated build works; otherwise the source tree the build came from is used.
#pragma once

#include <filesystem>
#include <optional>

namespace mesotile::paths {

std::filesystem::path shader_dir();  // MESOTILE_SHADER_DIR, else <source>/shaders
std::filesystem::path asset_dir();   // MESOTILE_ASSET_DIR, else <source>/assets
std::filesystem::path material_dir();  // MESOTILE_MATERIAL_DIR, else <source>/materials
// Where baked atlases are cached (MESOTILE_ATLAS_DIR, else <build>/atlases): the build step and
// every program share it, so nothing bakes twice.
std::filesystem::path atlas_dir();
// The third-party assets beside the project (MESOTILE_SHARED_ASSETS, else <source>/../shared/assets);
// empty when the folder is absent, as in a user's fresh clone: callers skip and say so.
std::optional<std::filesystem::path> shared_asset_dir();

}  // namespace mesotile::paths
