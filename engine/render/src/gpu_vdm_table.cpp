#include <mesotile/core/error.h>
#include <mesotile/render/gpu_vdm_table.h>
#include <mesotile/render/texture.h>
#include <mesotile/vdm/compression.h>
#include <mesotile/vdm/view_dependent_table.h>

#include <common/atlas_layout.h>
#include <common/bindings.h>
#include <epoxy/gl.h>

#include <numbers>
#include <vector>

namespace mesotile::render {

// Mip levels kept: the gutter of MT_ATLAS_GUTTER texels halves with each level, so beyond
// log2(gutter) levels neighbouring patches would bleed into each other. Farther away the
// material fades to normal mapping.
static constexpr int kMaxMipLevel = 1;

GpuViewDependentTable::GpuViewDependentTable(const vdm::ViewDependentTable& table) {
  const auto& d = table.dims;
  MESOTILE_ASSERT(d.nx > 0 && d.ny > 0 && d.n_theta > 0 && d.n_phi > 0 && d.n_c > 0, "empty table");
  const int width = MT_ATLAS_SLICE_WIDTH(d.nx, d.n_phi), height = MT_ATLAS_SLICE_HEIGHT(d.ny, d.n_theta);
  std::vector<float> texels(std::size_t(width) * height * d.n_c * 2);
  for (int c = 0; c < d.n_c; ++c)
    for (int theta = 0; theta < d.n_theta; ++theta)
      for (int phi = 0; phi < d.n_phi; ++phi)
        for (int j = -MT_ATLAS_GUTTER; j < d.ny + MT_ATLAS_GUTTER; ++j)
          for (int i = -MT_ATLAS_GUTTER; i < d.nx + MT_ATLAS_GUTTER; ++i) {
            const int x = (i % d.nx + d.nx) % d.nx, y = (j % d.ny + d.ny) % d.ny;  // the wrapped gutter
            const std::size_t source = table.index(x, y, theta, phi, c);
            const std::size_t texel =
                (std::size_t(c) * height + MT_ATLAS_ROW(j, theta, d.ny)) * width + MT_ATLAS_COLUMN(i, phi, d.nx);
            texels[texel * 2 + 0] = table.distance[source];
            texels[texel * 2 + 1] = float(table.coverage[source]);
          }
  TextureDesc desc;
  desc.kind = TextureKind::Array2D;
  desc.format = TextureFormat::RG16F;
  desc.width = width;
  desc.height = height;
  desc.depth = d.n_c;
  desc.mipmaps = true;
  desc.repeat = false;
  atlas_ = std::make_unique<Texture>(desc, texels.data(), 2);
  glTextureParameteri(atlas_->id(), GL_TEXTURE_MAX_LEVEL, kMaxMipLevel);

  base_.dims = {float(d.nx), float(d.ny), float(d.n_theta), float(d.n_phi)};
  base_.sampling = {float(d.n_c), float(table.max_polar_angle), float(table.curvature_max), float(table.aspect)};
  base_.atlas = {float(width), float(height), float(kMaxMipLevel), 0.0f};
}

GpuViewDependentTable::GpuViewDependentTable(const vdm::ViewDependentTable& table, const vdm::CompressedTable& ct) {
  const auto& d = table.dims;
  MESOTILE_ASSERT(d.nx > 0 && d.ny > 0 && d.n_theta > 0 && d.n_phi > 0 && d.n_c > 0, "empty table");
  MESOTILE_ASSERT(ct.rows == d.rows() && ct.columns == d.columns() && ct.rank > 0, "compressed table of another table");
  const int n_neg = (d.n_c - 1) / 2, convex = d.n_c - 1 - n_neg;
  rank_ = ct.rank;
  const int channels = ct.rank + convex;
  layers_ = (channels + 3) / 4;
  const int width = MT_ATLAS_SLICE_WIDTH(d.nx, d.n_phi), height = MT_ATLAS_PATCH_HEIGHT(d.ny);
  std::vector<float> w(std::size_t(width) * height * layers_ * 4, 0.0f);
  for (int phi = 0; phi < d.n_phi; ++phi)
    for (int j = -MT_ATLAS_GUTTER; j < d.ny + MT_ATLAS_GUTTER; ++j)
      for (int i = -MT_ATLAS_GUTTER; i < d.nx + MT_ATLAS_GUTTER; ++i) {
        const int x = (i % d.nx + d.nx) % d.nx, y = (j % d.ny + d.ny) % d.ny;
        const std::size_t row = table.row(x, y, phi);
        const std::size_t texel = std::size_t(MT_ATLAS_ROW(j, 0, d.ny)) * width + MT_ATLAS_COLUMN(i, phi, d.nx);
        for (int ch = 0; ch < channels; ++ch) {
          const float value = ch < ct.rank ? ct.weights[std::size_t(ch) * ct.rows + row]
                                           : float(table.theta_max[table.theta_max_index(x, y, phi, n_neg + 1 + ch - ct.rank)] /
                                                   (std::numbers::pi / 2));
          w[((std::size_t(ch / 4) * height * width) + texel) * 4 + std::size_t(ch % 4)] = value;
        }
      }
  TextureDesc wd;
  wd.kind = TextureKind::Array2D;
  wd.format = TextureFormat::RGBA16F;
  wd.width = width;
  wd.height = height;
  wd.depth = layers_;
  wd.mipmaps = true;
  wd.repeat = false;
  atlas_ = std::make_unique<Texture>(wd, w.data(), 4);
  glTextureParameteri(atlas_->id(), GL_TEXTURE_MAX_LEVEL, kMaxMipLevel);

  std::vector<float> e(std::size_t(d.n_theta) * d.n_c * layers_ * 4, 0.0f);
  for (int k = 0; k < ct.rank; ++k)
    for (int c = 0; c < d.n_c; ++c)
      for (int t = 0; t < d.n_theta; ++t)
        e[((std::size_t(k / 4) * d.n_c + c) * d.n_theta + t) * 4 + std::size_t(k % 4)] =
            ct.components[std::size_t(k) * ct.columns + table.column(t, c)];
  TextureDesc ed;
  ed.kind = TextureKind::Array2D;
  ed.format = TextureFormat::RGBA32F;
  ed.width = d.n_theta;
  ed.height = d.n_c;
  ed.depth = layers_;
  ed.repeat = false;
  components_ = std::make_unique<Texture>(ed, e.data(), 4);

  base_.dims = {float(d.nx), float(d.ny), float(d.n_theta), float(d.n_phi)};
  base_.sampling = {float(d.n_c), float(table.max_polar_angle), float(table.curvature_max), float(table.aspect)};
  base_.atlas = {float(width), float(height), float(kMaxMipLevel), float(ct.rank)};
}

int GpuViewDependentTable::fetches_per_lookup() const { return compressed() ? 3 * layers_ : 8; }

GpuViewDependentTable::~GpuViewDependentTable() = default;

VdmUniforms GpuViewDependentTable::uniforms(const VdmOptions& o) const {
  VdmUniforms u = base_;
  u.options = {float(o.silhouettes), o.curvature ? 1.0f : 0.0f, o.lod_fade_distance, o.lod_fade_band};
  return u;
}

void GpuViewDependentTable::bind() const {
  atlas_->bind(MT_TEX_VDM);
  if (components_) components_->bind(MT_TEX_VDM_AUX);
}

std::size_t GpuViewDependentTable::gpu_bytes() const {
  // Levels 0..kMaxMipLevel only.
  std::size_t total = 0;
  int w = atlas_->desc().width, h = atlas_->desc().height;
  for (int level = 0; level <= kMaxMipLevel; ++level, w = std::max(1, w / 2), h = std::max(1, h / 2))
    total += std::size_t(w) * h * atlas_->desc().depth * (compressed() ? 8 : 4);
  if (components_) total += std::size_t(components_->desc().width) * components_->desc().height * layers_ * 16;
  return total;
}

}  // namespace mesotile::render
