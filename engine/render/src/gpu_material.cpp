#include <mesotile/core/log.h>
#include <mesotile/image/image.h>
#include <mesotile/material/bake_material.h>
#include <mesotile/material/material.h>
#include <mesotile/render/gpu_material.h>
#include <mesotile/vdm/atlas_file.h>
#include <mesotile/vdm/compression.h>
#include <mesotile/vdm/height_field.h>

#include <mesotile/core/error.h>
#include <mesotile/scene/gltf.h>

#include <algorithm>
#include <map>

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
  p.refine_steps = m.features.refine_steps;
  p.albedo_factor = {float(m.textures.base_color[0]), float(m.textures.base_color[1]), float(m.textures.base_color[2])};
  p.vdm.silhouettes = m.features.silhouettes ? (m.features.soft_silhouettes ? 2 : 1) : 0;
  p.vdm.curvature = true;
  p.vdm.lod_fade_distance = float(m.features.lod_fade_distance);
  p.vdm.lod_fade_band = std::max(1.0f, 0.2f * p.vdm.lod_fade_distance);
  const material::PbrInput inputs[3] = {material::PbrInput::Occlusion, material::PbrInput::Roughness, material::PbrInput::Metallic};
  int* const channels[3] = {&p.occlusion_channel, &p.roughness_channel, &p.metallic_channel};
  for (int i = 0; i < 3; ++i) {
    const material::PbrMap map = material::pbr_map(m, inputs[i]);
    *channels[i] = map.present() ? map.channel : -1;
  }
  p.occlusion_strength = float(m.textures.occlusion_strength);
  p.albedo_from_model = m.textures.albedo_from_model;
  p.normal_from_model = m.textures.normal_from_model;
  p.orm_from_model = m.textures.orm_from_model;
  p.normal_directx = m.textures.normal_convention == material::NormalConvention::DirectX;
  return p;
}

namespace {
// A glTF image as a texture: colour (sRGB) or data (linear); null when the reference is absent.
std::unique_ptr<Texture> gltf_texture(const scene::Scene& gltf, const scene::TextureRef& ref, TextureFormat format,
                                      const std::string& what, const char* slot) {
  if (!ref.present()) return nullptr;
  const scene::Image& src = gltf.images[std::size_t(ref.image)];
  if (src.pixels.empty() || src.components < 1) {
    log::warn(what, ": the model's ", slot, " image '", src.uri, "' was not decoded; its factors alone");
    return nullptr;
  }
  if (ref.has_transform || ref.tex_coord != 0)
    log::warn(what, ": the model's ", slot, " uses KHR_texture_transform or TEXCOORD_", ref.tex_coord,
              "; read through TEXCOORD_0 untransformed");
  Image image(src.width, src.height, 4, 1.0f);
  const float scale = src.bits == 16 ? 1.0f / 65535.0f : 1.0f / 255.0f;
  for (std::size_t i = 0; i < std::size_t(src.width) * std::size_t(src.height); ++i)
    for (int c = 0; c < 4; ++c) {
      const int from = src.components >= 3 ? c : (c < 3 ? 0 : 1);  // grey (+ alpha) fills rgb
      if (from >= src.components) continue;
      const std::size_t at = (i * std::size_t(src.components) + std::size_t(from)) * (src.bits == 16 ? 2 : 1);
      const float v = src.bits == 16 ? float(src.pixels[at] | (src.pixels[at + 1] << 8)) : float(src.pixels[at]);
      image.pixels[i * 4 + std::size_t(c)] = v * scale;
    }
  return Texture::from_image(image, format);
}
}  // namespace

std::shared_ptr<const ModelLook> load_model_look(const material::Material& m, const scene::Scene& gltf, int index,
                                                 const std::string& what) {
  const auto& tx = m.textures;
  if (!tx.albedo_from_model && !tx.normal_from_model && !tx.orm_from_model) return nullptr;
  auto look = std::make_shared<ModelLook>();
  look->albedo_from_model = tx.albedo_from_model;
  look->normal_from_model = tx.normal_from_model;
  look->orm_from_model = tx.orm_from_model;
  if (index < 0 || std::size_t(index) >= gltf.materials.size()) {
    log::warn(what, ": textures = \"model\" in ", m.file.string(), ", but the model has no material here; glTF's default (white, rough)");
    return look;
  }
  const scene::Material& g = gltf.materials[std::size_t(index)];
  if (tx.albedo_from_model) {
    look->albedo = gltf_texture(gltf, g.base_color_texture, TextureFormat::SRGB8_A8, what, "baseColorTexture");
    look->base_color = glm::vec3(g.base_color);
  }
  if (tx.normal_from_model) look->normal = gltf_texture(gltf, g.normal_texture, TextureFormat::RGBA8, what, "normalTexture");
  if (tx.orm_from_model) {
    look->occlusion = gltf_texture(gltf, g.occlusion_texture, TextureFormat::RGBA8, what, "occlusionTexture");
    look->metallic_roughness = gltf_texture(gltf, g.metallic_roughness_texture, TextureFormat::RGBA8, what, "metallicRoughnessTexture");
    look->metallic = g.metallic;
    look->roughness = g.roughness;
    look->occlusion_strength = g.occlusion_strength;
  }
  return look;
}

void apply_model_look(const ModelLook& look, SurfaceMaps& maps, SurfaceParams& p) {
  if (p.albedo_from_model) {
    maps.albedo = look.albedo.get();
    p.albedo_factor *= look.base_color;
  }
  if (p.normal_from_model) maps.model_normal = look.normal.get();
  if (p.orm_from_model) {
    // glTF: occlusion in R of its texture, roughness G and metallic B of metallicRoughnessTexture;
    // the material's roughness and metallic (1 by default) multiply the model's factors.
    maps.occlusion = look.occlusion.get();
    maps.roughness = maps.metallic = look.metallic_roughness.get();
    p.occlusion_channel = look.occlusion ? 0 : -1;
    p.roughness_channel = look.metallic_roughness ? 1 : -1;
    p.metallic_channel = look.metallic_roughness ? 2 : -1;
    p.occlusion_strength = look.occlusion_strength;
    p.roughness *= look.roughness;
    p.metallic *= look.metallic;
  }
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
  // The metallic-roughness inputs: one texture per image (an orm_map serves all three), linear.
  std::map<fs::path, Texture*> uploaded;
  std::unique_ptr<Texture>* const slots[3] = {&gpu->occlusion_, &gpu->roughness_, &gpu->metallic_};
  const material::PbrInput inputs[3] = {material::PbrInput::Occlusion, material::PbrInput::Roughness, material::PbrInput::Metallic};
  const Texture** const bound[3] = {&gpu->occlusion_map_, &gpu->roughness_map_, &gpu->metallic_map_};
  for (int i = 0; i < 3; ++i) {
    const material::PbrMap map = material::pbr_map(material, inputs[i]);
    if (!map.present()) continue;
    auto it = uploaded.find(*map.file);
    if (it == uploaded.end()) {
      Image image = read_image(*map.file);
      if (map.channel >= image.channels && image.channels != 1)
        throw Error(ErrorId::ImageMismatch, material.file.string(), material.line_of(i == 0 ? "textures.occlusion_map" : i == 1 ? "textures.roughness_map" : "textures.metallic_map"),
                    map.file->string() + " has " + std::to_string(image.channels) + " channels, no channel " + "rgba"[map.channel],
                    "a channel the image has");
      if (map.file == material.textures.orm_map) gpu->orm_ = Texture::from_image(image, TextureFormat::RGBA8);
      else *slots[i] = Texture::from_image(image, TextureFormat::RGBA8);
      it = uploaded.emplace(*map.file, map.file == material.textures.orm_map ? gpu->orm_.get() : slots[i]->get()).first;
    }
    *bound[i] = it->second;
  }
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
  return {albedo_.get(), normal_.get(), height_.get(), table_.get(), compressed_table_.get(), occlusion_map_, roughness_map_, metallic_map_,
          nullptr};
}

std::size_t GpuMaterial::compressed_gpu_bytes() const { return compressed_table_->gpu_bytes(); }

std::size_t GpuMaterial::gpu_bytes() const {
  std::size_t total = table_->gpu_bytes() + height_->gpu_bytes();
  if (albedo_) total += albedo_->gpu_bytes();
  if (normal_) total += normal_->gpu_bytes();
  for (const auto* t : {occlusion_.get(), roughness_.get(), metallic_.get(), orm_.get()})
    if (t) total += t->gpu_bytes();
  return total;
}

}  // namespace mesotile::render
