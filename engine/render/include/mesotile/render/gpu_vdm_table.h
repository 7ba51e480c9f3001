// The baked VDM table on the GPU: the raw atlas of shaders/common/atlas_layout.h as a 2D array
// texture (RG16F: d in tile units, coverage), one layer per curvature slice, and its uniform block.
//
// Why a 2D array and not a 3D texture: a 3D texture would interpolate c in hardware (4 fetches
// instead of 8), but its mip chain halves the curvature axis too, averaging slices of different
// curvature; minification needs mips in (x, y) only. Layers keep c exact at every mip level.
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <memory>

namespace mesotile::vdm {
struct ViewDependentTable;
struct CompressedTable;
}

namespace mesotile::render {

struct VdmUniforms {  // std140, block "ViewDependentTable", binding MT_UBO_VDM (shaders/surface/vdm_lookup.glsl)
  glm::vec4 dims;      // nx, ny, n_theta, n_phi
  glm::vec4 sampling;  // n_c, theta_end (radians), c_max (tile units), tile aspect
  glm::vec4 atlas;     // slice width, slice height (texels), max mip level, compressed: components summed (0 raw)
  glm::vec4 options;   // silhouettes (0 off, 1 hard, 2 soft), curvature on, LOD fade distance (m), fade band (m)
};
static_assert(sizeof(VdmUniforms) == 64, "VdmUniforms must match the std140 block ViewDependentTable");

struct VdmOptions {
  int silhouettes = 1;           // 0 off, 1 hard (discard), 2 soft (coverage as alpha)
  bool curvature = true;         // use the curvature slices (false: the c = 0 slice only)
  float lod_fade_distance = 0;   // metres; 0: never fade to normal mapping
  float lod_fade_band = 1.0f;    // metres over which the fade happens
};

class Texture;

// Raw: the atlas above. Compressed (DESIGN 4, mode vdm-compressed): d = sum_k W_k(x, y, phi)
// E_k(theta, c), with
// * W: a 2D array texture RGBA16F (RGBA8 for 8-bit weights), one layer per 4 channels; each layer
//   is one row of n_phi patches (atlas_layout.h with n_theta = 1, gutters, mips as the raw atlas).
//   The channels are W_0 .. W_{rank-1}, for 8-bit weights a constant 1 (its E is
//   sum_k offset_k E_k, and E_k carries 255 scale_k), then theta_max / (pi/2) of each convex
//   curvature slice (c > 0; the others are pi/2: every ray hits), so silhouettes cost no extra fetch;
// * E: a 2D array texture RGBA32F of n_theta x n_c texels, one layer per 4 channels (zero for
//   the theta_max channels), bilinear: one fetch interpolates theta and c.
// A lookup fetches W at the two azimuths and E once per layer: 3 x ceil((rank + convex slices) / 4).
class GpuViewDependentTable {
 public:
  explicit GpuViewDependentTable(const vdm::ViewDependentTable& table);
  GpuViewDependentTable(const vdm::ViewDependentTable& table, const vdm::CompressedTable& compressed);
  ~GpuViewDependentTable();
  GpuViewDependentTable(const GpuViewDependentTable&) = delete;
  GpuViewDependentTable& operator=(const GpuViewDependentTable&) = delete;

  VdmUniforms uniforms(const VdmOptions& options) const;
  void bind() const;
  // From the textures made; equals vdm::gpu_table_bytes of the same table (tested).
  std::size_t gpu_bytes() const;
  bool compressed() const { return components_ != nullptr; }
  int rank() const { return rank_; }
  // Texture fetches of one lookup interpolating every axis (raw: 8, or 4 for the nearest curvature
  // slice, which the refined view ray, the light ray and the casters read; compressed: 3 per W layer).
  int fetches_per_lookup() const;

 private:
  VdmUniforms base_{};
  int rank_ = 0, layers_ = 0;
  std::unique_ptr<Texture> atlas_;       // raw atlas, or the W layers
  std::unique_ptr<Texture> components_;  // E (compressed only)
};

}  // namespace mesotile::render
