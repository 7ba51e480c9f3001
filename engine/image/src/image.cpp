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
constexpr int kMaxImageChannels = 64;
// No side longer than any GPU texture (GL_MAX_TEXTURE_SIZE is 16384 on llvmpipe and most GPUs,
// 32768 on the largest): within the pixel budget a 16777216 x 1 EXR made OpenImageIO 2.4's
// scanline reader allocate 16 GiB for one zip block (found by fuzzing,
// tests/fuzz/regressions/height_map/oom-f74bf194*).
constexpr int kMaxImageSide = 32768;
// OpenEXR 3.1 (Debian 12) allocates and fills each header attribute at the size the file claims
// before it compares that size with the file: a 600-byte file claiming a 2 GB string attribute
// costs gigabytes and seconds (found by fuzzing, tests/fuzz/regressions/height_map/timeout-*).
// A part's data window and chunk offset table are held to the file the same way: the window must
// fit the pixel limit of read_image, and the offset table (which the file stores, 8 bytes per
// scanline block or tile) must fit in the file, so a 300-byte file cannot claim a 2^28-line
// window and have OpenEXR walk or reconstruct 2^28 chunk offsets. OpenEXR file layout:
// https://openexr.com/en/latest/OpenEXRFileLayout.html
struct ExrPart {
  std::int64_t width = 0, height = 0;  // of the data window; 0 = no dataWindow attribute yet
  std::uint32_t tile_x = 0, tile_y = 0;  // 0 = scanline part
  int lines_per_chunk = 1;               // scanline blocks: by compression
  std::int64_t chunk_count = -1;         // multipart files declare it
};

std::uint32_t little_endian_u32(const unsigned char* b) {
  return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
}

[[noreturn]] void exr_refused(const fs::path& path, const std::string& what) {
  throw Error(ErrorId::ImageRead, path.string(), what, "a complete OpenEXR file within the read limit");
}

void check_exr_part(const fs::path& path, const ExrPart& part, std::uint64_t file_size, std::uint64_t max_bytes) {
  if (part.width <= 0 || part.height <= 0) return;  // OpenEXR reports a missing or empty window
  if (std::uint64_t(part.width) * std::uint64_t(part.height) * sizeof(float) > max_bytes) {
    std::ostringstream msg;
    msg << "EXR data window of " << part.width << " x " << part.height << " pixels would need "
        << ((std::uint64_t(part.width) * std::uint64_t(part.height) * sizeof(float)) >> 20) << " MiB per channel as float, over the "
        << (max_bytes >> 20) << " MiB read limit";
    exr_refused(path, msg.str());
  }
  // The side limit before OpenEXR opens the file: its line buffers alone take width x lines per
  // block x 4 bytes a channel (1 GiB for a 16777216 x 1 zip part).
  if (part.width > kMaxImageSide || part.height > kMaxImageSide) {
    std::ostringstream msg;
    msg << "EXR data window of " << part.width << " x " << part.height << " pixels";
    throw Error(ErrorId::ImageRead, path.string(), msg.str(), "at most " + std::to_string(kMaxImageSide) + " pixels a side (no GPU texture is larger)");
  }
  std::uint64_t chunks = 0;
  if (part.chunk_count >= 0) chunks = std::uint64_t(part.chunk_count);
  else if (part.tile_x > 0 && part.tile_y > 0)  // level 0 alone; mip levels only add to it
    chunks = ((std::uint64_t(part.width) + part.tile_x - 1) / part.tile_x) * ((std::uint64_t(part.height) + part.tile_y - 1) / part.tile_y);
  else
    chunks = (std::uint64_t(part.height) + part.lines_per_chunk - 1) / std::uint64_t(part.lines_per_chunk);
  if (chunks > file_size / 8) {
    std::ostringstream msg;
    msg << "EXR part of " << part.width << " x " << part.height << " pixels claims " << chunks
        << " chunks, whose offset table alone (8 bytes each) is larger than the file (" << file_size << " bytes)";
    exr_refused(path, msg.str());
  }
}

void check_exr_header(const fs::path& path, std::uint64_t max_bytes) {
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
  // Scanlines per chunk by compression (NONE RLE ZIPS ZIP PIZ PXR24 B44 B44A DWAA DWAB); the
  // smallest block a compression could use is what a claim is held to, so 1 for unknown codes.
  constexpr int kLinesPerChunk[] = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};
  ExrPart part;
  bool previous_empty = false;
  for (int attributes = 0; attributes < 100000; ++attributes) {
    std::string name, type;
    if (!read_name(name)) return;  // truncated: OpenEXR reports it
    if (name.empty()) {            // the end of one part's header
      check_exr_part(path, part, file_size, max_bytes);
      part = ExrPart{};
      if (!multipart || previous_empty) return;
      previous_empty = true;
      continue;
    }
    previous_empty = false;
    unsigned char size_bytes[4];
    if (!read_name(type) || !in.read(reinterpret_cast<char*>(size_bytes), 4)) return;
    const std::int32_t size = std::int32_t(little_endian_u32(size_bytes));
    const std::uint64_t at = std::uint64_t(in.tellg());
    if (size < 0 || std::uint64_t(size) > file_size - std::min(at, file_size)) {
      std::ostringstream msg;
      msg << "EXR header attribute '" << name << "' claims " << size << " bytes, the file has " << file_size - std::min(at, file_size)
          << " left";
      throw Error(ErrorId::ImageRead, path.string(), msg.str(), "a complete OpenEXR file");
    }
    unsigned char value[16];
    const bool known = (name == "dataWindow" && type == "box2i" && size == 16) || (name == "tiles" && type == "tiledesc" && size == 9) ||
                       (name == "compression" && type == "compression" && size == 1) || (name == "chunkCount" && type == "int" && size == 4);
    if (!known) {
      in.seekg(size, std::ios::cur);
      continue;
    }
    if (!in.read(reinterpret_cast<char*>(value), size)) return;
    if (name == "dataWindow") {
      const auto x0 = std::int32_t(little_endian_u32(value)), y0 = std::int32_t(little_endian_u32(value + 4));
      const auto x1 = std::int32_t(little_endian_u32(value + 8)), y1 = std::int32_t(little_endian_u32(value + 12));
      part.width = std::int64_t(x1) - x0 + 1;
      part.height = std::int64_t(y1) - y0 + 1;
    } else if (name == "tiles") {
      part.tile_x = little_endian_u32(value);
      part.tile_y = little_endian_u32(value + 4);
    } else if (name == "compression") {
      part.lines_per_chunk = value[0] < std::size(kLinesPerChunk) ? kLinesPerChunk[value[0]] : 1;
    } else {
      part.chunk_count = std::int32_t(little_endian_u32(value));
    }
  }
}

}  // namespace

Image read_image(const fs::path& path, std::uint64_t max_bytes) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(ErrorId::FileNotFound, path.string(), "image file does not exist");
  check_exr_header(path, max_bytes);
  auto input = OIIO::ImageInput::open(path.string());
  if (!input) throw Error(ErrorId::ImageRead, path.string(), "cannot read image: " + OIIO::geterror(), "an image file OpenImageIO can read (PNG, JPEG, EXR, TIFF, ...)");
  const OIIO::ImageSpec& spec = input->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    throw Error(ErrorId::ImageRead, path.string(), "image has no pixels", "width, height and channels > 0");
  if (spec.deep) throw Error(ErrorId::ImageRead, path.string(), "deep image (several samples per pixel)", "a flat image");
  const std::uint64_t bytes = std::uint64_t(spec.width) * std::uint64_t(spec.height) * std::uint64_t(spec.nchannels) * sizeof(float);
  if (spec.nchannels > kMaxImageChannels || bytes > max_bytes) {
    std::ostringstream msg;
    msg << "image of " << spec.width << " x " << spec.height << " pixels, " << spec.nchannels << " channel(s) would need "
        << (bytes >> 20) << " MiB as float";
    std::ostringstream expected;
    expected << "at most " << (max_bytes >> 20) << " MiB (width x height x channels x 4 bytes) and " << kMaxImageChannels
             << " channels";
    throw Error(ErrorId::ImageRead, path.string(), msg.str(), expected.str());
  }
  if (spec.width > kMaxImageSide || spec.height > kMaxImageSide) {
    std::ostringstream msg;
    msg << "image of " << spec.width << " x " << spec.height << " pixels";
    throw Error(ErrorId::ImageRead, path.string(), msg.str(), "at most " + std::to_string(kMaxImageSide) + " pixels a side (no GPU texture is larger)");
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
