// Draws meshes with a mesostructure material in one of the comparison modes of DESIGN 7.
// `normal` and `pom` need only the material's maps; `vdm` adds the baked atlas (issue 5).
#pragma once

#include <mesotile/render/gpu_mesh.h>
#include <mesotile/render/gpu_reference_mesh.h>
#include <mesotile/render/gpu_vdm_table.h>
#include <mesotile/render/shader_program.h>
#include <mesotile/render/texture.h>
#include <mesotile/render/uniforms.h>
#include <mesotile/scene/camera.h>

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string_view>

namespace mesotile::render {

// Reference: real displaced geometry, drawn from a GpuReferenceMesh (reference_mesh.h) by the
// draw() that takes one; a plain GpuMesh in this mode is shaded as the reference shades (no
// displacement).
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
  // The metallic-roughness inputs (one channel each, SurfaceParams::*_channel) and the model's
  // own normal map (SurfaceParams::normal_from_model); none: the scalars, no occlusion.
  const Texture* occlusion = nullptr;
  const Texture* roughness = nullptr;
  const Texture* metallic = nullptr;
  const Texture* model_normal = nullptr;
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
  int refine_steps = 0;      // vdm: steps refining the table's hit on the height map (0: the table alone)
  int pom_refine_steps = 0;  // pom: bisection steps after the march (0: as engines ship it; mesotile-fidelity's "exact")
  glm::vec3 albedo_factor{1.0f};
  VdmOptions vdm;
  // Maps (docs/MATERIALS.md): the channel (0 r .. 3 a; -1 none) each input reads from its texture,
  // glTF's occlusion strength; which maps are read through the model's own UVs; DirectX normals.
  int occlusion_channel = -1, roughness_channel = -1, metallic_channel = -1;
  float occlusion_strength = 1.0f;
  bool albedo_from_model = false, normal_from_model = false, orm_from_model = false;
  bool normal_directx = false;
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
  // Mode reference: the refined base tessellated for `camera` (make_reference_uniforms: the
  // camera's, in the shadow pass too, so that the shadow map holds the same displaced triangles).
  void draw(const GpuReferenceMesh& mesh, const ReferenceUniforms& camera, const glm::mat4& model, const SurfaceMaps& maps,
            const SurfaceParams& params, DebugView debug = DebugView::None, Pass pass = Pass::Color,
            std::span<const glm::vec3> cones = {});
  // Rebuilds every program from disk; failed ones keep their last good version.
  bool reload_shaders();
  // The program of a mode and pass. Vdm's colour pass has two: refined (features.refine_steps
  // > 0: the view ray's lookup reads the nearest curvature slice, the refinement on the height map
  // finds the hit) and `table_only` (refine_steps 0, the paper's method: the lookup interpolates
  // the curvature slices too). Chosen at compile time, since llvmpipe runs both sides of a branch
  // on a uniform (docs/VDM.md "The view ray's nearest slice").
  ShaderProgram& program(SurfaceMode mode, Pass pass = Pass::Color, bool table_only = false);

 private:
  // Sets the blocks and maps of one draw, then runs `draw_call` with `shader`.
  void draw_with(const std::function<void()>& draw_call, ShaderProgram& shader, const glm::mat4& model,
                 const SurfaceMaps& maps, const SurfaceParams& params, SurfaceMode mode, DebugView debug, Pass pass,
                 std::span<const glm::vec3> cones);

  std::unique_ptr<ShaderProgram> normal_, pom_, vdm_, vdm_table_only_, reference_, vdm_compressed_;
  std::unique_ptr<ShaderProgram> depth_caster_, pom_caster_, vdm_caster_, vdm_compressed_caster_;
  std::unique_ptr<ShaderProgram> reference_tessellated_, reference_tessellated_caster_;
  UniformBuffer frame_ubo_, object_ubo_, surface_ubo_, vdm_ubo_, cone_ubo_, reference_ubo_;
  Texture white_, flat_normal_, top_height_;
};

}  // namespace mesotile::render
