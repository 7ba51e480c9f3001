// Loads what the programs draw: a scene file (scene/scene_file.h) or a glTF file with one material
// bound to every primitive, into a SceneRenderer with its materials (each baked at most once,
// through the bake cache) and cameras.
#pragma once

#include <mesotile/geometry/surface.h>
#include <mesotile/material/material.h>
#include <mesotile/render/gpu_material.h>
#include <mesotile/render/scene_renderer.h>
#include <mesotile/scene/scene_file.h>

#include <map>
#include <memory>

namespace mesotile::render {

// How one bound primitive got its tile coordinates (the game's panel and mesotile-capture show it).
struct ObjectTiling {
  std::string object;               // the renderer's object name
  std::size_t object_index = 0;     // SceneRenderer::object(i)
  // The primitive as loaded (world space, prepared, with the model's own UVs), so that the
  // coordinates can be rebuilt with other options (tiling::tile_cached).
  geometry::TriangleMesh source;
  tiling::TilingMode mode = tiling::TilingMode::Uv;
  tiling::TilingOptions options;    // the material's (auto mode)
  double repeat = 1.0;              // the material's (uv mode)
  tiling::TilingStats stats;        // auto mode: what the tiling measured
  std::size_t cones = 0;
  int refine_levels = 0;            // auto mode: the levels of subdivision made (chosen, with tiling.refine = "auto")
};

// Gives `mesh` (world space, prepared) the tile coordinates `material` asks for, by the
// precedence object > material > model hint > auto (scene::effective_tiling_mode). Auto mode:
// tiling::tile_cached in `cache_dir` (the material's tiling.refine included), with the cones'
// positions in `cones`; a surface the tiling refuses falls back to the mesh's own UVs with a
// warning. Uv mode (and that fallback): Error(MeshInvalid) naming `what` when the mesh has no
// UVs, and the UV anisotropy warning unless `warn` is false (the loader says it once per file and
// primitive, however many objects use them). The loader and the fidelity cases tile through it;
// the game rebuilds with tiling::tile_cached on ObjectTiling::source (samples/game/src/hot_reload.h).
ObjectTiling apply_tiling(geometry::TriangleMesh& mesh, const material::Material& material,
                          std::optional<tiling::TilingMode> object_mode, std::optional<tiling::TilingMode> model_hint,
                          const geometry::SurfaceReport& surface, const std::string& what, const fs::path& cache_dir,
                          std::vector<glm::vec3>& cones, bool warn = true);

struct LoadedScene {
  scene::SceneFile description;  // for a glTF: one object, the glTF's cameras, the default light
  std::unique_ptr<SceneRenderer> renderer;
  std::map<fs::path, std::unique_ptr<GpuMaterial>> materials;  // by material file
  std::map<fs::path, material::Material> material_files;       // the parsed files, by material file
  std::vector<ObjectTiling> tilings;                            // per primitive with a material
  std::vector<std::pair<std::string, scene::Camera>> cameras;   // named, resolved against the bounds

  // The named camera, or the first, or an orbit view that fits the scene.
  scene::Camera camera(const std::string& name = {}) const;
};

// `path`: a scene file (.toml) or a glTF file (.gltf / .glb; then `material` binds every primitive
// and is required). Needs a current GL context. Throws Error naming the file at fault.
// Tile coordinates per primitive (docs/TILING.md): the scene object's `tiling`, else the
// material's `tiling.mode`, else the model's extras.mesotile_tiling, else "auto": engine-made
// coordinates (tiling::parametrize_cached, cached beside the atlases). A surface the tiling
// refuses falls back to the model's UVs with a warning; a uv-mode primitive without UVs is
// Error(MeshInvalid) naming the glTF element.
// For a glTF file: `tiling`, the tiling mode of its object (as a scene file's `tiling` key), and
// `tile_size`, metres, over the material's tiling.tile_size (mesotile-capture --tile-size).
LoadedScene load_scene(const fs::path& path, const std::optional<fs::path>& material = std::nullopt,
                       const fs::path& atlas_dir = {}, std::optional<tiling::TilingMode> tiling = std::nullopt,
                       std::optional<double> tile_size = std::nullopt);

}  // namespace mesotile::render
