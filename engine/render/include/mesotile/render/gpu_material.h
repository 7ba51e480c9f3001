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
  std::unique_ptr<GpuViewDependentTable> table_;
  std::unique_ptr<GpuViewDependentTable> compressed_table_;  // vdm-compressed (gpu_vdm_table.h)
};

// The surface parameters a material file asks for (depth, repeat, shading, features).
SurfaceParams surface_params_of(const material::Material& material, double tile_aspect);

}  // namespace mesotile::render
