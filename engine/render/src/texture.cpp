#include <mesotile/core/error.h>
#include <mesotile/render/texture.h>

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace mesotile::render {
namespace {

struct FormatInfo {
  GLenum internal;
  int channels;
  int bytes_per_texel;
};

FormatInfo info(TextureFormat format) {
  switch (format) {
    case TextureFormat::R8: return {GL_R8, 1, 1};
    case TextureFormat::RG8: return {GL_RG8, 2, 2};
    case TextureFormat::RGBA8: return {GL_RGBA8, 4, 4};
    case TextureFormat::SRGB8_A8: return {GL_SRGB8_ALPHA8, 4, 4};
    case TextureFormat::R16F: return {GL_R16F, 1, 2};
    case TextureFormat::RG16F: return {GL_RG16F, 2, 4};
    case TextureFormat::RGBA16F: return {GL_RGBA16F, 4, 8};
    case TextureFormat::R32F: return {GL_R32F, 1, 4};
    case TextureFormat::RG32F: return {GL_RG32F, 2, 8};
    case TextureFormat::RGBA32F: return {GL_RGBA32F, 4, 16};
  }
  return {GL_RGBA8, 4, 4};
}

GLenum pixel_format(int channels) {
  switch (channels) {
    case 1: return GL_RED;
    case 2: return GL_RG;
    case 3: return GL_RGB;
    default: return GL_RGBA;
  }
}

int level_count(const TextureDesc& d) {
  const int largest = std::max({d.width, d.height, d.kind == TextureKind::Texture3D ? d.depth : 1});
  return d.mipmaps ? 1 + int(std::floor(std::log2(double(largest)))) : 1;
}

}  // namespace

int channel_count(TextureFormat format) { return info(format).channels; }

Texture::Texture(const TextureDesc& desc, const float* data, int channels) : desc_(desc) {
  MESOTILE_ASSERT(desc.width > 0 && desc.height > 0 && desc.depth > 0, "texture size");
  MESOTILE_ASSERT(channels >= 1 && channels <= 4, "texture channels");
  const FormatInfo f = info(desc.format);
  const GLenum target = desc.kind == TextureKind::Texture2D ? GL_TEXTURE_2D
                        : desc.kind == TextureKind::Array2D ? GL_TEXTURE_2D_ARRAY
                                                            : GL_TEXTURE_3D;
  glCreateTextures(target, 1, &texture_);
  const int levels = level_count(desc);
  if (desc.kind == TextureKind::Texture2D)
    glTextureStorage2D(texture_, levels, f.internal, desc.width, desc.height);
  else
    glTextureStorage3D(texture_, levels, f.internal, desc.width, desc.height, desc.depth);

  // Rows are uploaded as stored: texture coordinate t = 0 addresses the image's first (top) row,
  // which is glTF's UV convention (v = 0 at the top of the image).
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (data) {
    if (desc.kind == TextureKind::Texture2D)
      glTextureSubImage2D(texture_, 0, 0, 0, desc.width, desc.height, pixel_format(channels), GL_FLOAT, data);
    else
      glTextureSubImage3D(texture_, 0, 0, 0, 0, desc.width, desc.height, desc.depth, pixel_format(channels), GL_FLOAT, data);
    if (desc.mipmaps) glGenerateTextureMipmap(texture_);
  }
  const GLint wrap = desc.repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
  glTextureParameteri(texture_, GL_TEXTURE_WRAP_S, wrap);
  glTextureParameteri(texture_, GL_TEXTURE_WRAP_T, wrap);
  glTextureParameteri(texture_, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
  glTextureParameteri(texture_, GL_TEXTURE_MAG_FILTER, desc.linear ? GL_LINEAR : GL_NEAREST);
  glTextureParameteri(texture_, GL_TEXTURE_MIN_FILTER,
                      desc.mipmaps ? (desc.linear ? GL_LINEAR_MIPMAP_LINEAR : GL_NEAREST_MIPMAP_NEAREST)
                                   : (desc.linear ? GL_LINEAR : GL_NEAREST));
}

Texture::~Texture() { glDeleteTextures(1, &texture_); }

std::unique_ptr<Texture> Texture::from_image(const Image& image, TextureFormat format, bool mipmaps, bool repeat) {
  TextureDesc desc;
  desc.format = format;
  desc.width = image.width;
  desc.height = image.height;
  desc.mipmaps = mipmaps;
  desc.repeat = repeat;
  return std::make_unique<Texture>(desc, image.pixels.data(), image.channels);
}

void Texture::bind(unsigned unit) const { glBindTextureUnit(unit, texture_); }

std::size_t Texture::gpu_bytes() const {
  std::size_t total = 0;
  int w = desc_.width, h = desc_.height, d = desc_.depth;
  for (int level = 0; level < level_count(desc_); ++level) {
    total += std::size_t(w) * h * d * info(desc_.format).bytes_per_texel;
    w = std::max(1, w / 2);
    h = std::max(1, h / 2);
    if (desc_.kind == TextureKind::Texture3D) d = std::max(1, d / 2);
  }
  return total;
}

}  // namespace mesotile::render
