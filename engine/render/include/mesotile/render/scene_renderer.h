// Renders a set of objects, each a mesh with a mesostructure material, in one of the modes of
// DESIGN 7, with a shadow map so that objects shadow each other (displaced surfaces cast and
// receive with their displaced depth). Shared by mesotile-capture and mesotile-game.
#pragma once

#include <mesotile/render/gpu_material.h>
#include <mesotile/render/reference_mesh.h>
#include <mesotile/render/shadow_map.h>
#include <mesotile/render/surface_renderer.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mesotile::render {

// What a capture or the game asks for: a surface mode, POM's step count, a debug view.
struct RenderMode {
  SurfaceMode surface = SurfaceMode::Vdm;
  int pom_steps = 32;
  DebugView debug = DebugView::None;
  std::string name() const;
};
// "vdm", "normal", "pom" (32 steps), "pom-16" / "pom-32" / "pom-64" / "pom-N", "reference", the
// vdm debug views "coverage", "distance", "curvature", "theta", "tile-coordinates", and the tile
// view "tile" (in vdm) or "tile-MODE" in any other surface mode: "tile-pom", "tile-pom-N",
// "tile-normal", "tile-reference", "tile-vdm-compressed".
std::optional<RenderMode> parse_render_mode(std::string_view name);
const char* render_mode_names();  // for help texts

struct SceneObject {
  std::string name;
  geometry::TriangleMesh mesh;  // world space, prepared (tangents, curvature, tile scale)
  const GpuMaterial* material = nullptr;
  glm::mat4 model{1.0f};
  // "World" as `mesh` is: the space of its positions, so `model` moves the cones with the mesh.
  // The tile view marks the first 64 (MT_MAX_CONES); add() warns about the rest. `{}` keeps
  // aggregate initialisers that stop at `model` free of -Wmissing-field-initializers.
  std::vector<glm::vec3> cones{};  // world positions of tiling cones, shown by the tile view
  // The model's own look (textures = "model" in the material, gpu_material.h) and its own UVs
  // per vertex of `mesh` (render::carried_uvs; empty: mesh.uvs).
  std::shared_ptr<const ModelLook> model_look{};
  std::vector<glm::vec2> model_uvs{};
};

// How wide the tiles of `mesh` (positions moved by `model`, uvs times `repeat` tiles) come out on
// screen from `camera` in a width x height frame: the mesh's median tile width in metres
// (geometry::TriangleMesh::tile_scales over `repeat`, times the model matrix's scale; the median,
// since a cone's vertices can have any scale) over a pixel's width at the view depth of the
// nearest vertex in front of the camera and inside the frame. 0 where no vertex is in view or the
// mesh has no tile scales. Below MT_VDM_FADED_PIXELS (shaders/common/bindings.h) vdm is normal
// mapping there (the minification fade, DESIGN 5.8) and the relief cannot show at all, a model
// in centimetres with tiles in metres, say: mesotile-capture and the game's panel (the selected
// object) say so.
float largest_tile_pixels(const geometry::TriangleMesh& mesh, const glm::mat4& model, double repeat,
                          const scene::Camera& camera, int width, int height);
// What a user is told where an object's tiles are under MT_VDM_FADE_PIXELS, where vdm starts
// fading (else nothing; nothing for an object without a material): the object, its tiles' width
// on screen and in metres, its size, and what to change.
std::optional<std::string> minified_relief_warning(const SceneObject& object, const scene::Camera& camera, int width,
                                                   int height);

class SceneRenderer {
 public:
  SceneRenderer();
  ~SceneRenderer();

  void add(SceneObject object);
  std::size_t object_count() const { return objects_.size(); }
  const SceneObject& object(std::size_t index) const;
  // Rebinds an object's material (null: plain geometry); its reference mesh is rebuilt on demand.
  void set_material(std::size_t index, const GpuMaterial* material);
  // Replaces an object's mesh (same space as add()'s) and its tiling cones, e.g. after its tile
  // coordinates were rebuilt: uploads the new vertex stream, drops its reference mesh (rebuilt on
  // demand from the new mesh) and the cached shadow map, and recomputes the scene bounds.
  // `source`: the mesh the new one was tiled from (render::ObjectTiling::source), whose UVs a
  // model look reads (carried_uvs, through any refinement).
  void set_mesh(std::size_t index, geometry::TriangleMesh mesh, std::vector<glm::vec3> cones, const geometry::TriangleMesh& source);
  // Drops every cached reference mesh (after a material's depth or repeat changed).
  void invalidate_references();
  const geometry::Bounds& bounds() const { return bounds_; }
  SurfaceRenderer& surfaces() { return surfaces_; }
  void set_clear_color(const glm::vec3& linear) { clear_color_ = linear; }
  void set_shadows(bool on) { shadows_enabled_ = on; }
  // Reuse the shadow map while the light direction, the mode's casters and the objects stay the
  // same (a walk only moves the camera; the displaced casters are most of a frame's cost). Off by
  // default. Whoever edits a material's parameters in place calls invalidate_shadows().
  void set_shadow_caching(bool on) { shadow_caching_ = on; }
  void invalidate_shadows() { shadow_valid_ = false; }
  void set_reference_params(const ReferenceParams& params) { reference_params_ = params; }
  const ReferenceParams& reference_params() const { return reference_params_; }
  // The reference meshes built so far (on first use of the mode): refined triangles, the highest
  // base level, and the CPU time of the builds (render::build_reference and the upload).
  struct ReferenceStats {
    std::size_t base_triangles = 0;
    int level = 0;
    double build_seconds = 0.0;
  };
  const ReferenceStats& reference_stats() const { return reference_stats_; }

  // Clears the bound framebuffer (alpha 0, so alpha is the coverage mask) and draws every object.
  void render(const scene::Camera& camera, const scene::DirectionalLight& light, int width, int height,
              const RenderMode& mode);

 private:
  struct Entry;
  const GpuReferenceMesh* reference_for(Entry& entry, SurfaceMode mode);  // null unless mode reference with a material
  // Draws with its reference mesh in mode reference, else with its base mesh.
  void draw_entry(Entry& entry, const RenderMode& mode, const FrameUniforms& camera_frame, const SurfaceMaps& maps,
                  const SurfaceParams& params, SurfaceRenderer::Pass pass);
  SurfaceParams params_for(const Entry& entry, const RenderMode& mode) const;
  SurfaceMaps maps_for(const Entry& entry, SurfaceParams& params) const;  // with the model's look

  SurfaceRenderer surfaces_;
  ShadowMap shadow_map_;
  std::vector<std::unique_ptr<Entry>> objects_;
  geometry::Bounds bounds_;
  glm::vec3 clear_color_{0.020f, 0.024f, 0.030f};
  bool shadows_enabled_ = true;
  bool shadow_caching_ = false;
  bool shadow_valid_ = false;
  glm::vec3 shadow_light_{0.0f};
  SurfaceMode shadow_mode_ = SurfaceMode::Normal;
  int shadow_pom_steps_ = 0;
  ReferenceParams reference_params_;
  ReferenceStats reference_stats_;
};

}  // namespace mesotile::render
