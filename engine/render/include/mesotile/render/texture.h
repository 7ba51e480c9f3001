// GL textures made from images or raw float data: 2D (albedo, normal, height maps), 2D arrays and
// 3D textures (VDM atlases: curvature slices as layers or depth).
#pragma once

#include <mesotile/image/image.h>

#include <cstdint>
#include <memory>

namespace mesotile::render {

enum class TextureKind { Texture2D, Array2D, Texture3D };

enum class TextureFormat {
  R8, RG8, RGBA8, SRGB8_A8,  // 8-bit normalised (SRGB8_A8: colour decoded to linear by the sampler)
  R16F, RG16F, RGBA16F,
  R32F, RG32F, RGBA32F,
};

struct TextureDesc {
  TextureKind kind = TextureKind::Texture2D;
  TextureFormat format = TextureFormat::RGBA8;
  int width = 0, height = 0, depth = 1;  // depth: layers (Array2D) or slices (Texture3D)
  bool mipmaps = false;                  // full chain, generated from level 0
  bool repeat = true;                    // wrap S and T (R always clamps)
  bool linear = true;                    // bilinear (trilinear with mipmaps); false: nearest
};

class Texture {
 public:
  // `data`: width * height * depth texels of `channels` floats each, layer after layer, rows
  // top first as in Image, uploaded as stored (t = 0 is the top row, as glTF's UVs expect).
  Texture(const TextureDesc& desc, const float* data, int channels);
  ~Texture();
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;

  static std::unique_ptr<Texture> from_image(const Image& image, TextureFormat format, bool mipmaps = true, bool repeat = true);

  void bind(unsigned unit) const;
  unsigned id() const { return texture_; }
  const TextureDesc& desc() const { return desc_; }
  std::size_t gpu_bytes() const;  // storage of all levels

 private:
  TextureDesc desc_;
  unsigned texture_ = 0;
};

int channel_count(TextureFormat format);

}  // namespace mesotile::render
