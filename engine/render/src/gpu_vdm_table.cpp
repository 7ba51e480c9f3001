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

// Mip levels kept: MT_ATLAS_MAX_MIP_LEVEL (atlas_layout.h says why).
static constexpr int kMaxMipLevel = MT_ATLAS_MAX_MIP_LEVEL;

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
  const int n_neg = (d.n_c - 1) / 2;
  // Channels: W_0 .. W_{rank-1}, [8-bit: a constant 1], theta_max / (pi/2) of the convex slices.
  const vdm::GpuTableLayout layout = vdm::gpu_table_layout(d, ct);
  MESOTILE_ASSERT(layout.layers <= MT_VDM_MAX_W_LAYERS, "compressed table: too many W layers for the lookup");
  const bool eight = ct.weight_bytes == 1;
  rank_ = ct.rank;
  const int channels = layout.channels, first_theta_max = ct.rank + (eight ? 1 : 0);
  layers_ = layout.layers;
  const int width = layout.width, height = layout.height;
  std::vector<float> w(std::size_t(width) * height * layers_ * 4, 0.0f);
  for (int phi = 0; phi < d.n_phi; ++phi)
    for (int j = -MT_ATLAS_GUTTER; j < d.ny + MT_ATLAS_GUTTER; ++j)
      for (int i = -MT_ATLAS_GUTTER; i < d.nx + MT_ATLAS_GUTTER; ++i) {
        const int x = (i % d.nx + d.nx) % d.nx, y = (j % d.ny + d.ny) % d.ny;
        const std::size_t row = table.row(x, y, phi);
        const std::size_t texel = std::size_t(MT_ATLAS_ROW(j, 0, d.ny)) * width + MT_ATLAS_COLUMN(i, phi, d.nx);
        for (int ch = 0; ch < channels; ++ch) {
          float value = 1.0f;  // the constant channel
          if (ch < ct.rank) {
            value = ct.weights[std::size_t(ch) * ct.rows + row];
            // 8-bit: q / 255 exactly (the upload converts it back to q without rounding).
            if (eight) value = vdm::round_to_unorm8((value - ct.weight_offset[std::size_t(ch)]) / (255.0f * ct.weight_scale[std::size_t(ch)]));
          } else if (ch >= first_theta_max) {
            value = float(table.theta_max[table.theta_max_index(x, y, phi, n_neg + 1 + ch - first_theta_max)] / (std::numbers::pi / 2));
            value = eight ? vdm::round_to_unorm8(value) : value;
          }
          w[((std::size_t(ch / 4) * height * width) + texel) * 4 + std::size_t(ch % 4)] = value;
        }
      }
  TextureDesc wd;
  wd.kind = TextureKind::Array2D;
  wd.format = eight ? TextureFormat::RGBA8 : TextureFormat::RGBA16F;
  wd.width = width;
  wd.height = height;
  wd.depth = layers_;
  wd.mipmaps = true;
  wd.repeat = false;
  atlas_ = std::make_unique<Texture>(wd, w.data(), 4);
  glTextureParameteri(atlas_->id(), GL_TEXTURE_MAX_LEVEL, kMaxMipLevel);

  // 8-bit: d = sum_k (o_k + s_k q_k) E_k = sum_k (q_k / 255) (255 s_k E_k) + 1 (sum_k o_k E_k), the last
  // term on the constant channel. The lookup sees rank + 1 components with the same interpolation.
  std::vector<float> e(std::size_t(d.n_theta) * d.n_c * layers_ * 4, 0.0f);
  auto e_at = [&](int k, int c, int t) -> float& { return e[((std::size_t(k / 4) * d.n_c + c) * d.n_theta + t) * 4 + std::size_t(k % 4)]; };
  for (int k = 0; k < ct.rank; ++k)
    for (int c = 0; c < d.n_c; ++c)
      for (int t = 0; t < d.n_theta; ++t) {
        const float component = ct.components[std::size_t(k) * ct.columns + table.column(t, c)];
        if (!eight) {
          e_at(k, c, t) = component;
          continue;
        }
        e_at(k, c, t) = 255.0f * ct.weight_scale[std::size_t(k)] * component;
        e_at(layout.constant_channel, c, t) += ct.weight_offset[std::size_t(k)] * component;
      }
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
  base_.atlas = {float(width), float(height), float(kMaxMipLevel), float(first_theta_max)};  // components the lookup sums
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
  // Every allocated level (the lookup samples 0..kMaxMipLevel; the storage holds the full chain).
  return atlas_->gpu_bytes() + (components_ ? components_->gpu_bytes() : 0);
}

}  // namespace mesotile::render
