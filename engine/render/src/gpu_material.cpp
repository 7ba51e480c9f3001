#include <mesotile/core/log.h>
#include <mesotile/image/image.h>
#include <mesotile/material/bake_material.h>
#include <mesotile/material/material.h>
#include <mesotile/render/gpu_material.h>
#include <mesotile/vdm/atlas_file.h>
#include <mesotile/vdm/compression.h>
#include <mesotile/vdm/height_field.h>

#include <algorithm>

namespace mesotile::render {

SurfaceParams surface_params_of(const material::Material& m, double tile_aspect) {
  SurfaceParams p;
  p.depth = float(m.mesostructure.depth);
  p.repeat = float(m.tiling.repeat);
  p.tile_aspect = float(tile_aspect);
  p.ambient = float(m.shading.ambient);
  p.specular = float(m.shading.specular);
  p.shininess = float(m.shading.shininess);
  p.metallic_roughness = m.shading.model == material::ShadingModel::MetallicRoughness;
  p.metallic = float(m.textures.metallic);
  p.roughness = float(m.textures.roughness);
  p.self_shadows = m.features.shadows ? (m.features.soft_shadows ? 2 : 1) : 0;
  p.shadow_bias = float(m.features.shadow_bias);
  p.albedo_factor = {float(m.textures.base_color[0]), float(m.textures.base_color[1]), float(m.textures.base_color[2])};
  p.vdm.silhouettes = m.features.silhouettes ? (m.features.soft_silhouettes ? 2 : 1) : 0;
  p.vdm.curvature = true;
  p.vdm.lod_fade_distance = float(m.features.lod_fade_distance);
  p.vdm.lod_fade_band = std::max(1.0f, 0.2f * p.vdm.lod_fade_distance);
  return p;
}

std::unique_ptr<GpuMaterial> GpuMaterial::load(const material::Material& material, const fs::path& atlas_dir) {
  material::BakeRequest request;
  request.out_dir = atlas_dir;
  const material::BakeOutcome outcome = material::bake_material(material, request);
  log::debug("material '", material.name, "': ", outcome.cache_hit ? "cached atlas " : "baked ", outcome.atlas.string());
  const vdm::AtlasFile atlas = vdm::read_atlas_file(outcome.atlas);

  std::unique_ptr<GpuMaterial> gpu(new GpuMaterial());
  gpu->name_ = material.name;
  gpu->height_field_ = std::make_unique<vdm::HeightField>(
      vdm::load_height_field(material.mesostructure.height_map, material.mesostructure.height));
  const vdm::HeightField& field = *gpu->height_field_;
  gpu->params_ = surface_params_of(material, field.aspect());

  TextureDesc height_desc;
  height_desc.format = TextureFormat::R32F;
  height_desc.width = field.width();
  height_desc.height = field.height();
  height_desc.mipmaps = true;
  gpu->height_ = std::make_unique<Texture>(height_desc, field.values().data(), 1);
  if (material.textures.albedo)
    gpu->albedo_ = Texture::from_image(read_image(*material.textures.albedo), TextureFormat::SRGB8_A8);
  const fs::path normal_path = material.textures.normal_map ? *material.textures.normal_map : outcome.normal_map;
  if (!normal_path.empty())
    gpu->normal_ = Texture::from_image(read_image(normal_path), TextureFormat::RGBA8);
  gpu->table_ = std::make_unique<GpuViewDependentTable>(atlas.table);
  // The compressed form for vdm-compressed: cos(theta)-weighted SVD (vdm/compression.h) with as many
  // components as fit in 2 RGBA layers beside theta_max of the convex slices (6 fetches a lookup,
  // under the raw path's 8). Computed here (a fraction of a second) rather than read from the
  // file, whose stored SVD is the unweighted one.
  {
    const auto& d = atlas.table.dims;
    const int convex = d.n_c - 1 - (d.n_c - 1) / 2;
    vdm::CompressionOptions options;
    options.rank = std::clamp(8 - convex, 1, int(d.columns()));
    gpu->compressed_table_ = std::make_unique<GpuViewDependentTable>(atlas.table, vdm::compress_table(atlas.table, options));
  }
  return gpu;
}

GpuMaterial::~GpuMaterial() = default;

SurfaceMaps GpuMaterial::maps() const {
  return {albedo_.get(), normal_.get(), height_.get(), table_.get(), compressed_table_.get()};
}

std::size_t GpuMaterial::compressed_gpu_bytes() const { return compressed_table_->gpu_bytes(); }

std::size_t GpuMaterial::gpu_bytes() const {
  std::size_t total = table_->gpu_bytes() + height_->gpu_bytes();
  if (albedo_) total += albedo_->gpu_bytes();
  if (normal_) total += normal_->gpu_bytes();
  return total;
}

}  // namespace mesotile::render
