// Loads what the programs draw: a scene file (scene/scene_file.h) or a glTF file with one material
// bound to every primitive, into a SceneRenderer with its materials (each baked at most once,
// through the bake cache) and cameras.
#pragma once

#include <mesotile/render/gpu_material.h>
#include <mesotile/render/scene_renderer.h>
#include <mesotile/scene/scene_file.h>

#include <map>
#include <memory>

namespace mesotile::render {

struct LoadedScene {
  scene::SceneFile description;  // for a glTF: one object, the glTF's cameras, the default light
  std::unique_ptr<SceneRenderer> renderer;
  std::map<fs::path, std::unique_ptr<GpuMaterial>> materials;  // by material file
  std::vector<std::pair<std::string, scene::Camera>> cameras;   // named, resolved against the bounds

  // The named camera, or the first, or an orbit view that fits the scene.
  scene::Camera camera(const std::string& name = {}) const;
};

// `path`: a scene file (.toml) or a glTF file (.gltf / .glb; then `material` binds every primitive
// and is required). Needs a current GL context. Throws Error naming the file at fault; a primitive
// bound to a VDM material without UVs is Error(MeshInvalid) naming the glTF element.
LoadedScene load_scene(const fs::path& path, const std::optional<fs::path>& material = std::nullopt,
                       const fs::path& atlas_dir = {});

}  // namespace mesotile::render
