// A material ready to draw: its maps and baked table on the GPU and its parameters in the form
// the surface shaders take. Built from a material file through the bake cache, so loading an
// unchanged material never rebakes.
#pragma once

#include <mesotile/render/gpu_vdm_table.h>
#include <mesotile/render/surface_renderer.h>
#include <mesotile/render/texture.h>

#include <memory>
#include <string>

namespace mesotile::material {
struct Material;
}
namespace mesotile::scene {
struct Scene;
}
namespace mesotile::vdm {
class HeightField;
}

namespace mesotile::render {

class GpuMaterial {
 public:
  // Bakes the material into `atlas_dir` unless its cached atlas is valid, reads the atlas and
  // the maps, and uploads them. Throws Error naming the file at fault.
  static std::unique_ptr<GpuMaterial> load(const material::Material& material, const fs::path& atlas_dir);
  ~GpuMaterial();

  const std::string& name() const { return name_; }
  SurfaceMaps maps() const;
  const SurfaceParams& params() const { return params_; }
  SurfaceParams& params() { return params_; }
  const vdm::HeightField& height_field() const { return *height_field_; }
  std::size_t gpu_bytes() const;  // raw atlas and maps
  std::size_t compressed_gpu_bytes() const;  // the compressed table alone
  const GpuViewDependentTable& table() const { return *table_; }
  const GpuViewDependentTable& compressed_table() const { return *compressed_table_; }

 private:
  GpuMaterial() = default;
  std::string name_;
  SurfaceParams params_;
  std::unique_ptr<vdm::HeightField> height_field_;
  std::unique_ptr<Texture> albedo_, normal_, height_;
  std::unique_ptr<Texture> occlusion_, roughness_, metallic_;  // one texture may serve several (orm_map): see maps()
  std::unique_ptr<Texture> orm_;
  const Texture* occlusion_map_ = nullptr;  // what each input reads: its own texture or orm_
  const Texture* roughness_map_ = nullptr;
  const Texture* metallic_map_ = nullptr;
  std::unique_ptr<GpuViewDependentTable> table_;
  std::unique_ptr<GpuViewDependentTable> compressed_table_;  // vdm-compressed (gpu_vdm_table.h)
};

// The surface parameters a material file asks for (depth, repeat, shading, features, maps).
SurfaceParams surface_params_of(const material::Material& material, double tile_aspect);

// The glTF model's own textures and factors, for a material that takes its albedo, normal map or
// ORM from the model (textures.albedo = "model", ...): one per (object, glTF material), since
// the material file is shared by every model it is bound to.
struct ModelLook {
  std::unique_ptr<Texture> albedo, normal, occlusion, metallic_roughness;
  glm::vec3 base_color{1.0f};
  float metallic = 1.0f, roughness = 1.0f, occlusion_strength = 1.0f;
  bool albedo_from_model = false, normal_from_model = false, orm_from_model = false;
};
// The look of glTF material `material_index` of `gltf` for `material`; null when the material
// takes nothing from the model. A model that lacks a texture asked for: its factors alone (warned).
std::shared_ptr<const ModelLook> load_model_look(const material::Material& material, const scene::Scene& gltf,
                                                 int material_index, const std::string& what);
// Puts the model's textures and factors into a draw's maps and parameters, for the inputs the
// parameters (the material bound now) take from the model.
void apply_model_look(const ModelLook& look, SurfaceMaps& maps, SurfaceParams& params);

}  // namespace mesotile::render
