// Scene files (assets/scenes/*.toml): glTF models placed in a world, their primitives bound to
// materials, cameras and a light. docs/SCENES.md gives every key.
//
//   name = "torus-weave"
//   mode = "vdm"                  # the default render mode of this scene (vdm, pom, normal, reference, ...)
//   [light]                       # a directional light arriving from (azimuth, elevation), DESIGN 10
//   azimuth = 45.0
//   elevation = 45.0
//   [[cameras]]                   # the first is the default; orbit = [az, el, distance in scene units]
//   name = "front"                # or eye = [x, y, z] and target = [x, y, z]
//   orbit = [30.0, 20.0, 4.0]
//   [[objects]]
//   gltf = "../meshes/torus.glb"  # relative to the scene file
//   material = "weave"            # materials/weave.toml, or a path ending in .toml
//   position = [0.0, 1.0, 0.0]
//   rotation = [0.0, 90.0, 0.0]   # degrees about X, then Y, then Z
//   scale = 1.0                   # or [x, y, z]
//   materials = { Floor = "bricks" }  # per glTF material or mesh name, over `material`
//   tiling = "auto"               # or "uv": how this object gets its tile coordinates
//
// A primitive's material is, in order: `materials` by glTF material name, then by mesh name,
// then the glTF material's extras.mesotile_material, then `material`; none: plain geometry.
//
// A primitive's tiling mode (DESIGN 6) is, in order: the object's `tiling`, then its material's
// `tiling.mode`, then the glTF model's own hint (the mesh's, else the asset's,
// extras.mesotile_tiling: scene::MeshInstance::tiling_hint), then "auto". "uv" uses TEXCOORD_0
// times the material's `repeat`; "auto" makes tile coordinates on the welded mesh
// (tiling/tiling.h) from the material's tile_size, symmetry and align. A model's UVs are an atlas
// made for painted textures unless it says otherwise, hence auto last. The project's generated
// meshes (mesotile-assets) say which they measure better with: "uv" on the rounded box (six charts
// of whole tiles), "auto" on the rest (geometry::ProceduralAsset::uv_for_tiling).
#pragma once

#include <mesotile/core/file.h>
#include <mesotile/scene/camera.h>
#include <mesotile/tiling/tiling.h>

#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <vector>

namespace mesotile::scene {

struct SceneObjectDesc {
  std::string name;
  fs::path gltf;
  std::optional<fs::path> material;                           // resolved material file
  std::vector<std::pair<std::string, fs::path>> materials;    // name -> resolved material file
  std::optional<tiling::TilingMode> tiling;                   // `tiling`; none: the material, then the model decide
  glm::mat4 transform{1.0f};
  int line = 0;                                               // of the [[objects]] table
};

struct SceneCameraDesc {
  std::string name;
  bool orbit = true;
  glm::vec3 orbit_angles{30.0f, 20.0f, 0.0f};  // azimuth, elevation (degrees), distance (0: fit the scene)
  glm::vec3 eye{0.0f}, target{0.0f};
  float fov_y_degrees = 45.0f;
};

struct SceneFile {
  fs::path source;
  std::string name;
  std::vector<SceneObjectDesc> objects;
  std::vector<SceneCameraDesc> cameras;
  DirectionalLight light;
  glm::vec3 clear_color{0.020f, 0.024f, 0.030f};  // linear
  std::string mode = "vdm";  // the scene's default render mode (render::parse_render_mode checks it)
};

// Throws Error naming the file, line and key (ParseError, ConfigUnknownKey, ConfigType,
// ConfigRange, ConfigMissingKey, FileNotFound for a glTF or material that does not exist).
SceneFile load_scene_file(const fs::path& path);
SceneFile parse_scene_file(std::string_view text, const fs::path& path);

// A material reference as scene files write it: a name ("bricks" -> <materials>/bricks.toml) or a
// path ending in .toml, relative to `relative_to`'s folder. Empty when the file does not exist.
std::optional<fs::path> resolve_material_reference(const std::string& reference, const fs::path& relative_to);

// The tiling mode of a primitive by the precedence above: the scene object's `tiling`, else the
// material's `tiling.mode`, else the model's extras.mesotile_tiling, else auto. Programs without
// a scene file (mesotile-capture --gltf) pass no object mode.
tiling::TilingMode effective_tiling_mode(std::optional<tiling::TilingMode> object, std::optional<tiling::TilingMode> material,
                                         std::optional<tiling::TilingMode> model_hint);

// The camera a description gives for a scene with these bounds (orbit distance 0 fits the scene).
Camera camera_from(const SceneCameraDesc& desc, const geometry::Bounds& bounds);

}  // namespace mesotile::scene
