// Height-map images through vdm::load_height_field (engine/image's read_image on OpenImageIO,
// then the NaN, channel and wrap checks), and the derived normal map for small fields. The file
// extension follows the input's magic, as OpenImageIO picks its reader by extension first.
#include "fuzz_support.h"

#include <mesotile/vdm/height_field.h>

#include <cstring>

namespace {

const char* extension_of(const std::uint8_t* d, std::size_t n) {
  auto starts = [&](const char* magic, std::size_t m) { return n >= m && std::memcmp(d, magic, m) == 0; };
  if (starts("\x89PNG", 4)) return ".png";
  if (starts("\x76\x2f\x31\x01", 4)) return ".exr";
  if (starts("II*\0", 4) || starts("MM\0*", 4)) return ".tif";
  if (starts("\xff\xd8", 2)) return ".jpg";
  if (starts("#?", 2)) return ".hdr";
  if (starts("P5", 2) || starts("P6", 2) || starts("P2", 2) || starts("P3", 2)) return ".pnm";
  if (starts("BM", 2)) return ".bmp";
  return ".png";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = mesotile::fuzz::write_input(data, size, std::string("input") + extension_of(data, size));
  try {
    mesotile::vdm::HeightMapOptions options;
    options.channel = size > 0 && (data[size - 1] & 1) ? mesotile::vdm::HeightChannel::A : mesotile::vdm::HeightChannel::Luminance;
    const mesotile::vdm::HeightField field = mesotile::vdm::load_height_field(path, options);
    if (field.values().size() <= 4096) (void)mesotile::vdm::normal_map_from_height(field, 0.05);
    (void)mesotile::vdm::content_hash(field);
  } catch (const mesotile::Error&) {
  }
  return 0;
}
