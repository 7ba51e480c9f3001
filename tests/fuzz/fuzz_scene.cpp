// Scene files (TOML, core's ConfigReader) through scene::parse_scene_file, as if the file were
// in assets/scenes/ (so the shipped scenes' relative glTF paths resolve), then every camera.
#include "fuzz_support.h"

#include <mesotile/scene/scene_file.h>

#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mesotile::fuzz::quiet();
  static const mesotile::fs::path path = mesotile::fs::path(MESOTILE_SOURCE_DIR) / "assets/scenes/fuzz-input.toml";
  try {
    const auto scene = mesotile::scene::parse_scene_file(std::string_view(reinterpret_cast<const char*>(data), size), path);
    mesotile::geometry::Bounds bounds;
    bounds.extend(glm::vec3(-1.0f));
    bounds.extend(glm::vec3(1.0f));
    for (const auto& c : scene.cameras) (void)mesotile::scene::camera_from(c, bounds);
  } catch (const mesotile::Error&) {
  }
  return 0;
}
