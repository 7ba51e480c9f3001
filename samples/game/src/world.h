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
  FileStamps inputs;
  std::unique_ptr<MaterialRebake> rebake;
  std::vector<std::size_t> pending_objects;  // bind these to it once it is ready
  std::string error;
  int version = 0;  // loads so far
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

  // Hot reload: checks the watched files (materials, their images, shaders); starts background
  // rebakes; swaps finished ones in. Cheap; call every frame or a few times a second.
  void poll();
  bool busy() const;  // a rebake is running
  // Material reloads finished (swapped in or failed) plus shader reloads, since the start.
  int reload_events() const { return reload_events_; }
  // Errors of the last shader reload, one per failing program ("FILE:LINE: ...").
  const std::vector<std::string>& shader_errors() const { return shader_errors_; }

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

  std::unique_ptr<render::LoadedScene> scene_;
  fs::path scene_path_;
  std::string last_error_;
  std::vector<fs::path> library_;
  std::map<fs::path, MaterialSlot> materials_;
  FileStamps shader_files_;
  std::vector<std::string> shader_errors_;
  int reload_events_ = 0;
  std::unique_ptr<render::Framebuffer> framebuffer_;
  render::FramebufferDesc framebuffer_desc_;
};

// The default scene: assets/scenes/gallery.toml.
fs::path default_scene();

}  // namespace mesotile::game
