#include <mesotile/core/paths.h>

#include <cstdlib>

namespace mesotile::paths {
namespace {
std::filesystem::path from_environment(const char* variable, const char* fallback) {
  const char* value = std::getenv(variable);
  return (value && *value) ? std::filesystem::path(value) : std::filesystem::path(fallback);
}
}  // namespace

std::filesystem::path shader_dir() { return from_environment("MESOTILE_SHADER_DIR", MESOTILE_DEFAULT_SHADER_DIR); }
std::filesystem::path asset_dir() { return from_environment("MESOTILE_ASSET_DIR", MESOTILE_DEFAULT_ASSET_DIR); }
std::filesystem::path material_dir() { return from_environment("MESOTILE_MATERIAL_DIR", MESOTILE_DEFAULT_MATERIAL_DIR); }
std::filesystem::path atlas_dir() { return from_environment("MESOTILE_ATLAS_DIR", MESOTILE_DEFAULT_ATLAS_DIR); }

std::optional<std::filesystem::path> shared_asset_dir() {
  auto dir = from_environment("MESOTILE_SHARED_ASSETS", MESOTILE_DEFAULT_SHARED_ASSET_DIR);
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return std::nullopt;
  return std::filesystem::weakly_canonical(dir, ec);
}

}  // namespace mesotile::paths
