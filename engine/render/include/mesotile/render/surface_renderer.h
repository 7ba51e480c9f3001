// Draws meshes with a mesostructure material in one of the comparison modes of DESIGN 7.
// `normal` and `pom` need only the material's maps; `vdm` adds the baked atlas (issue 5).
#pragma once

#include <mesotile/render/gpu_mesh.h>
#include <mesotile/render/gpu_vdm_table.h>
#include <mesotile/render/shader_program.h>
#include <mesotile/render/texture.h>
#include <mesotile/render/uniforms.h>
#include <mesotile/scene/camera.h>

#include <memory>
#include <optional>
#include <span>
#include <string_view>

namespace mesotile::render {

// Reference: draw the mesh made by displaced_reference() (reference_mesh.h) with this mode.
// VdmCompressed: vdm with the SVD-compressed table (GpuViewDependentTable, compressed form).
enum class SurfaceMode { Normal, Pom, Vdm, Reference, VdmCompressed };
const char* surface_mode_name(SurfaceMode mode);
std::optional<SurfaceMode> parse_surface_mode(std::string_view name);

// Debug views. Tile ("tile"): the readable tile view of shaders/surface/tile_view.glsl, in every
// surface mode: a checkerboard of tile cells with thin borders, a ramp and an arrow along tile +x,
// n.l shading, and the draw's cones as red discs (docs/RENDERING.md). The others write raw values
// (rgb), for tests and EXR captures: TileCoordinates ("tile-coordinates") = hit tile x, y and
// depth (tile units), in every mode; Coverage, Distance (d / 4 depth), Curvature (red convex,
// green concave, c x 4), Theta (theta / 90 degrees): vdm only.
enum class DebugView { None = 0, TileCoordinates = 1, Coverage = 2, Distance = 3, Curvature = 4, Theta = 5, Tile = 6 };
const char* debug_view_name(DebugView view);
std::optional<DebugView> parse_debug_view(std::string_view name);

// Textures of a material; a missing one is replaced by a neutral 1x1 texture (white albedo, flat
// normal, height 1 = the reference surface).
struct SurfaceMaps {
  const Texture* albedo = nullptr;  // SRGB8_A8
  const Texture* normal = nullptr;  // RGBA8, glTF convention
  const Texture* height = nullptr;  // R8 / R16F / R32F, H in [0, 1]
  const GpuViewDependentTable* vdm = nullptr;  // required by SurfaceMode::Vdm
  const GpuViewDependentTable* vdm_compressed = nullptr;  // required by SurfaceMode::VdmCompressed
};

struct SurfaceParams {
  float depth = 0.05f;       // tile units (DESIGN 2)
  float repeat = 1.0f;       // tiles per UV unit
  float tile_aspect = 1.0f;  // tile height / width
  int pom_steps = 32;
  float ambient = 0.1f, specular = 0.2f, shininess = 32.0f;
  bool metallic_roughness = false;
  float metallic = 0.0f, roughness = 0.6f, normal_scale = 1.0f;
  int self_shadows = 1;      // 0 off, 1 hard, 2 soft
  float shadow_bias = 0.0f;  // tile units
  glm::vec3 albedo_factor{1.0f};
  VdmOptions vdm;
};

class SurfaceRenderer {
 public:
  SurfaceRenderer();  // throws Error when a shader does not build
  // Sets the frame block for this camera, light and viewport; clears nothing.
  void begin_frame(const scene::Camera& camera, const scene::DirectionalLight& light, int width, int height);
  void begin_frame(const FrameUniforms& frame);
  // Draws with shading (Pass::Color) or as a shadow caster (Pass::Shadow: depth only, displaced
  // for vdm and pom) into whatever framebuffer is bound. `cones`: the tiling's cones in the mesh's
  // own space (that of its positions; `model` moves them with it), marked by DebugView::Tile and
  // read by nothing else; beyond MT_MAX_CONES (64, shaders/common/bindings.h) the rest are not marked.
  enum class Pass { Color, Shadow };
  void draw(const GpuMesh& mesh, const glm::mat4& model, const SurfaceMaps& maps, const SurfaceParams& params,
            SurfaceMode mode, DebugView debug = DebugView::None, Pass pass = Pass::Color,
            std::span<const glm::vec3> cones = {});
  // Rebuilds every program from disk; failed ones keep their last good version.
  bool reload_shaders();
  ShaderProgram& program(SurfaceMode mode, Pass pass = Pass::Color);

 private:
  std::unique_ptr<ShaderProgram> normal_, pom_, vdm_, reference_, vdm_compressed_;
  std::unique_ptr<ShaderProgram> depth_caster_, pom_caster_, vdm_caster_, vdm_compressed_caster_;
  UniformBuffer frame_ubo_, object_ubo_, surface_ubo_, vdm_ubo_, cone_ubo_;
  Texture white_, flat_normal_, top_height_;
};

}  // namespace mesotile::render
