// What the game shows, without a window: a loaded scene with its materials, the material library
// the panel chooses from, hot reload of materials (background rebake) and shaders, and rendering
// into an offscreen framebuffer (linear RGBA16F, as mesotile-capture renders, so a screenshot has
// the same pixels a capture of the same view would have). main.cpp adds the window and the panel.
#pragma once

#include "hot_reload.h"

#include <mesotile/render/framebuffer.h>
#include <mesotile/render/scene_loader.h>

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mesotile::game {

// One material file and its GPU version. A failed (re)load keeps `gpu` (the last good version)
// and sets `error` ("FILE:LINE: error[id]: ...").
struct MaterialSlot {
  fs::path file;
  std::unique_ptr<render::GpuMaterial> gpu;
  render::SurfaceParams file_params;  // what the file says, for "reset" in the panel
  std::optional<material::Material> config;  // the parsed file: its tiling keys, for re-tiling
  FileStamps inputs;
  std::unique_ptr<MaterialRebake> rebake;
  std::vector<std::size_t> pending_objects;  // bind these to it once it is ready
  std::string error;
  int version = 0;  // loads so far
};

// The game's side of one bound primitive's tiling (scene().tilings[i], the loader's record):
// what the precedence needs to redo the loader's choice, the rebuild running or waiting, and the
// last error. A failed rebuild keeps the object's last good mesh.
struct TilingSlot {
  std::optional<tiling::TilingMode> scene_mode;  // the scene object's `tiling` (first in the precedence)
  std::optional<tiling::TilingMode> model_hint;  // the model's extras.mesotile_tiling (third)
  bool has_uvs = false;                          // the source has UVs, so uv mode is possible
  std::string what;                              // names the primitive in errors: "MODEL.glb: object/mesh"
  std::optional<TilingRequest> pending;          // asked for, not started yet (the latest ask wins)
  std::unique_ptr<TilingRebuild> rebuild;        // running
  std::string error;                             // of the last rebuild ("FILE: error[id]: ..."), until a good one
  int version = 0;                               // rebuilds swapped in since the load
};

class World {
 public:
  World();
  ~World();

  // Loads a scene file or a glTF (+ material). On failure keeps the current scene, returns false
  // and sets last_error(); the first load throws instead (there is nothing to keep).
  bool load(const fs::path& scene, const std::optional<fs::path>& material = std::nullopt);
  bool loaded() const { return scene_ != nullptr; }
  const render::LoadedScene& scene() const { return *scene_; }
  render::SceneRenderer& renderer() { return *scene_->renderer; }
  const fs::path& scene_path() const { return scene_path_; }
  const std::string& last_error() const { return last_error_; }

  // Materials: the library (materials/*.toml, and materials/shared/*.toml when ../shared exists),
  // those loaded, and which object uses which.
  const std::vector<fs::path>& library() const { return library_; }
  std::map<fs::path, MaterialSlot>& materials() { return materials_; }
  std::optional<fs::path> material_of(std::size_t object) const;
  // Binds a material file to an object; an unbaked one bakes in the background first.
  void set_object_material(std::size_t object, const fs::path& file);
  // Scenes in assets/scenes/ for the panel's list.
  std::vector<fs::path> scene_files() const;

  // Tiling (docs/GAME.md, "Tiling"): the loader's record of an object's tile coordinates and the
  // game's state of it; null for an object without a material (it has no tiling yet).
  const render::ObjectTiling* tiling_of(std::size_t object) const;
  const TilingSlot* tiling_slot(std::size_t object) const;
  // What the object's mesh on screen was built with.
  TilingRequest tiling_request(std::size_t object) const;
  // What it will be once the rebuilds asked for are done (the panel's controls show this).
  TilingRequest tiling_target(std::size_t object) const;
  // Rebuilds the object's tile coordinates from its source mesh with `request`, in the
  // background: poll() starts the rebuild and swaps the new mesh in once it is ready; until then
  // (and for good when it fails) the object keeps its current mesh. False for an object without
  // a tiling record.
  bool set_object_tiling(std::size_t object, const TilingRequest& request);

  // Hot reload: checks the watched files (materials, their images, shaders); starts background
  // rebakes and re-tilings; swaps finished ones in. Cheap; call every frame or a few times a second.
  void poll();
  bool busy() const;  // a rebake or a re-tiling is running or waiting
  // Material reloads finished (swapped in or failed) plus shader reloads, since the start.
  int reload_events() const { return reload_events_; }
  // Errors of the last shader reload, one per failing program ("FILE:LINE: ...").
  const std::vector<std::string>& shader_errors() const { return shader_errors_; }
  // Re-tilings finished (swapped in or failed) since the load.
  int tiling_events() const { return tiling_events_; }

  // Renders the scene into the offscreen framebuffer (recreated when the size changes).
  void render(const scene::Camera& camera, const scene::DirectionalLight& light, const render::RenderMode& mode,
              int width, int height, int msaa = 1);
  const render::Framebuffer* framebuffer() const { return framebuffer_.get(); }
  // The last rendered frame as linear RGBA (write it with render::write_color).
  Image read_frame() const;

 private:
  MaterialSlot& slot_for(const fs::path& file);
  void finish_rebake(MaterialSlot& slot);
  void watch_shaders();
  // Index into scene_->tilings / tiling_slots_ of an object's record, or -1.
  int tiling_index(std::size_t object) const;
  // An object just bound to `slot`'s material: its tiling follows the material's tiling keys (a
  // record is made first for an object that had no material, hence no tiling).
  void retile_for_material(std::size_t object, const MaterialSlot& slot);
  // The tiling the loader would give record `index` with this material file.
  TilingRequest tiling_from_material(std::size_t index, const material::Material& config) const;
  void poll_tilings();
  void finish_tiling(std::size_t index);

  std::unique_ptr<render::LoadedScene> scene_;
  fs::path scene_path_;
  std::string last_error_;
  std::vector<fs::path> library_;
  std::map<fs::path, MaterialSlot> materials_;
  FileStamps shader_files_;
  std::vector<std::string> shader_errors_;
  int reload_events_ = 0;
  std::vector<TilingSlot> tiling_slots_;  // parallel to scene_->tilings
  int tiling_events_ = 0;
  std::unique_ptr<render::Framebuffer> framebuffer_;
  render::FramebufferDesc framebuffer_desc_;
};

// The default scene: assets/scenes/gallery.toml.
fs::path default_scene();

}  // namespace mesotile::game
