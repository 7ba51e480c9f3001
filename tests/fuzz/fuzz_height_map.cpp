// Height-map images through the steps of vdm::load_height_field (engine/image's read_image on
// OpenImageIO, then the NaN, channel and wrap checks), and the derived normal map for small fields. The file
// extension follows the input's magic, as OpenImageIO picks its reader by extension first.
#include "fuzz_support.h"

#include <mesotile/image/image.h>
#include <mesotile/vdm/height_field.h>

#include <cstring>

namespace {

constexpr std::uint64_t kFuzzImageBytes = std::uint64_t(64) << 20;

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
    // load_height_field's steps (read, convert, wrap check) with a 64 MiB read budget instead of
    // the default 1 GiB: every header check is exercised the same, but a file that legitimately
    // claims 1 GiB of pixels would spend seconds and gigabytes per input under ASan (a 16384 x
    // 16384 grey map peaks at 2.2 GB without it), which is the limit working, not a finding.
    const mesotile::Image image = mesotile::read_image(path, kFuzzImageBytes);
    const mesotile::vdm::HeightField field = mesotile::vdm::height_field_from_image(image, options, path.string());
    (void)mesotile::vdm::check_wrap(field);
    if (field.values().size() <= 4096) (void)mesotile::vdm::normal_map_from_height(field, 0.05);
    (void)mesotile::vdm::content_hash(field);
  } catch (const mesotile::Error&) {
  }
  return 0;
}
