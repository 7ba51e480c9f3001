// glTF and glb through scene::load_gltf with the engine's default options (images decoded,
// every mesh prepared: welded topology, curvature, tangents). The input is a .glb when it starts
// with the glb magic, else a .gltf.
#include "fuzz_support.h"

#include <mesotile/scene/gltf.h>

#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const auto path = mesotile::fuzz::write_input(data, size, binary ? "input.glb" : "input.gltf");
  try {
    const mesotile::scene::Scene scene = mesotile::scene::load_gltf(path);
    (void)scene.bounds();
  } catch (const mesotile::Error&) {
  }
  return 0;
}
