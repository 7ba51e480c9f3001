#include <mesotile/core/error.h>
#include <mesotile/image/image.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

namespace mesotile {

namespace {
// What an image file may make read_image allocate, checked on the header before any pixel is
// read (docs/ERRORS.md, "Limits"): 1 GiB of float pixels (16384 x 16384 grey, 8192 x 8192 RGBA).
constexpr std::uint64_t kMaxImageBytes = std::uint64_t(1) << 30;
constexpr int kMaxImageChannels = 64;
// OpenEXR 3.1 (Debian 12) allocates and fills each header attribute at the size the file claims
// before it compares that size with the file: a 600-byte file claiming a 2 GB string attribute
// costs gigabytes and seconds (found by fuzzing, tests/fuzz/regressions/height_map/timeout-*).
// So an EXR header is walked here first: every attribute must fit in the file.
void check_exr_header(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char head[8];
  if (!in.read(reinterpret_cast<char*>(head), 8) || head[0] != 0x76 || head[1] != 0x2f || head[2] != 0x31 || head[3] != 0x01) return;
  std::error_code ec;
  const std::uint64_t file_size = fs::file_size(path, ec);
  const bool multipart = (head[5] & 0x10) != 0;  // version flags, bit 12
  auto read_name = [&](std::string& out) {
    out.clear();
    for (char c; in.get(c);) {
      if (c == '\0') return true;
      if (out.size() >= 256) return false;
      out += c;
    }
    return false;
  };
  bool previous_empty = false;
  for (int attributes = 0; attributes < 100000; ++attributes) {
    std::string name, type;
    if (!read_name(name)) return;  // truncated: OpenEXR reports it
    if (name.empty()) {
      if (!multipart || previous_empty) return;
      previous_empty = true;
      continue;
    }
    previous_empty = false;
    unsigned char size_bytes[4];
    if (!read_name(type) || !in.read(reinterpret_cast<char*>(size_bytes), 4)) return;
    const std::int32_t size = std::int32_t(std::uint32_t(size_bytes[0]) | std::uint32_t(size_bytes[1]) << 8 |
                                           std::uint32_t(size_bytes[2]) << 16 | std::uint32_t(size_bytes[3]) << 24);
    const std::uint64_t at = std::uint64_t(in.tellg());
    if (size < 0 || std::uint64_t(size) > file_size - std::min(at, file_size)) {
      std::ostringstream msg;
      msg << "EXR header attribute '" << name << "' claims " << size << " bytes, the file has " << file_size - std::min(at, file_size)
          << " left";
      throw Error(ErrorId::ImageRead, path.string(), msg.str(), "a complete OpenEXR file");
    }
    in.seekg(size, std::ios::cur);
  }
}

}  // namespace

Image read_image(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(ErrorId::FileNotFound, path.string(), "image file does not exist");
  check_exr_header(path);
  auto input = OIIO::ImageInput::open(path.string());
  if (!input) throw Error(ErrorId::ImageRead, path.string(), "cannot read image: " + OIIO::geterror(), "an image file OpenImageIO can read (PNG, JPEG, EXR, TIFF, ...)");
  const OIIO::ImageSpec& spec = input->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    throw Error(ErrorId::ImageRead, path.string(), "image has no pixels", "width, height and channels > 0");
  if (spec.deep) throw Error(ErrorId::ImageRead, path.string(), "deep image (several samples per pixel)", "a flat image");
  const std::uint64_t bytes = std::uint64_t(spec.width) * std::uint64_t(spec.height) * std::uint64_t(spec.nchannels) * sizeof(float);
  if (spec.nchannels > kMaxImageChannels || bytes > kMaxImageBytes) {
    std::ostringstream msg;
    msg << "image of " << spec.width << " x " << spec.height << " pixels, " << spec.nchannels << " channel(s) would need "
        << (bytes >> 20) << " MiB as float";
    std::ostringstream expected;
    expected << "at most " << (kMaxImageBytes >> 20) << " MiB (width x height x channels x 4 bytes) and " << kMaxImageChannels
             << " channels";
    throw Error(ErrorId::ImageRead, path.string(), msg.str(), expected.str());
  }
  Image image(spec.width, spec.height, spec.nchannels);
  if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()))
    throw Error(ErrorId::ImageRead, path.string(), "cannot decode pixels: " + input->geterror());
  input->close();
  return image;
}

float linear_to_srgb(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

float srgb_to_linear(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f);
}

Image encode_srgb(const Image& linear) {
  Image out = linear;
  for (std::size_t i = 0; i < out.pixels.size(); ++i) {
    const bool alpha = linear.channels == 4 && i % 4 == 3;
    if (!alpha) out.pixels[i] = linear_to_srgb(out.pixels[i]);
  }
  return out;
}

static void write_with_oiio(const fs::path& path, const Image& image, OIIO::TypeDesc format) {
  MESOTILE_ASSERT(image.width > 0 && image.height > 0 && image.channels > 0, "writing an empty image");
  MESOTILE_ASSERT(image.pixels.size() == std::size_t(image.width) * image.height * image.channels, "pixel count");
  write_file_atomic_with(path, [&](const fs::path& temp) {
    auto output = OIIO::ImageOutput::create(temp.string());
    if (!output) throw Error(ErrorId::ImageWrite, path.string(), "no writer for this extension: " + OIIO::geterror());
    OIIO::ImageSpec spec(image.width, image.height, image.channels, format);
    if (format == OIIO::TypeDesc::FLOAT) spec.attribute("compression", "zip");
    if (!output->open(temp.string(), spec) ||
        !output->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data()) || !output->close())
      throw Error(ErrorId::ImageWrite, path.string(), "cannot write image: " + output->geterror());
  });
}

void write_png8(const fs::path& path, const Image& image) { write_with_oiio(path, image, OIIO::TypeDesc::UINT8); }
void write_exr(const fs::path& path, const Image& image) { write_with_oiio(path, image, OIIO::TypeDesc::FLOAT); }

void write_image(const fs::path& path, const Image& image) {
  const std::string ext = path.extension().string();
  if (ext == ".png") return write_png8(path, image);
  if (ext == ".exr") return write_exr(path, image);
  throw Error(ErrorId::UnsupportedFormat, path.string(), "unsupported image extension '" + ext + "'", ".png or .exr");
}

}  // namespace mesotile
