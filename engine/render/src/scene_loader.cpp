#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/core/paths.h>
#include <mesotile/geometry/surface.h>
#include <mesotile/material/material.h>
#include <mesotile/render/scene_loader.h>
#include <mesotile/scene/gltf.h>
#include <mesotile/tiling/tiling.h>

#include <set>

namespace mesotile::render {
namespace {

const GpuMaterial* material_for(LoadedScene& loaded, const fs::path& file, const fs::path& atlas_dir) {
  auto it = loaded.materials.find(file);
  if (it == loaded.materials.end()) {
    material::Material config = material::load_material(file);
    it = loaded.materials.emplace(file, GpuMaterial::load(config, atlas_dir)).first;
    loaded.material_files.emplace(file, std::move(config));
  }
  return it->second.get();
}

std::optional<fs::path> binding(const scene::SceneObjectDesc& object, const scene::Scene& gltf,
                                const scene::MeshInstance& instance, const fs::path& scene_path) {
  const std::string* gltf_material = instance.material >= 0 ? &gltf.materials[std::size_t(instance.material)].name : nullptr;
  for (const auto& [name, file] : object.materials)
    if (gltf_material && name == *gltf_material) return file;
  for (const auto& [name, file] : object.materials)
    if (name == instance.name) return file;
  if (instance.material >= 0) {
    const std::string& extras = gltf.materials[std::size_t(instance.material)].mesotile_material;
    if (!extras.empty()) {
      if (auto resolved = scene::resolve_material_reference(extras, scene_path)) return resolved;
      throw Error(ErrorId::FileNotFound, object.gltf.string(),
                  instance.element + ": extras.mesotile_material = \"" + extras + "\": no such material",
                  "a material name in " + paths::material_dir().string());
    }
  }
  return object.material;
}

}  // namespace

ObjectTiling apply_tiling(geometry::TriangleMesh& mesh, const material::Material& material,
                          std::optional<tiling::TilingMode> object_mode, std::optional<tiling::TilingMode> model_hint,
                          const geometry::SurfaceReport& surface, const std::string& what, const fs::path& cache_dir,
                          std::vector<glm::vec3>& cones, bool warn) {
  ObjectTiling record;
  record.source = mesh;
  record.mode = scene::effective_tiling_mode(object_mode, material.tiling.mode, model_hint);
  record.options = material.tiling.options;
  record.repeat = material.tiling.repeat;
  cones.clear();
  if (record.mode == tiling::TilingMode::Auto) {
    try {
      tiling::TiledMesh tiled = tiling::tile_cached(mesh, material.tiling.options, material.tiling.repeat, what, cache_dir);
      mesh = std::move(tiled.mesh);
      for (const tiling::Cone& c : tiled.tiling.cones) cones.push_back(c.position);
      record.stats = tiled.tiling.stats;
      record.cones = tiled.tiling.cones.size();
      record.refine_levels = tiled.tiling.options.refine;
      if (material.tiling.options.refine == tiling::kRefineAuto && record.refine_levels > 0) {
        const tiling::TilingStats& coarse = tiled.tiling.refine_measured.front();
        log::info(what, ": refined ", record.refine_levels, record.refine_levels == 1 ? " level" : " levels",
                  " before tiling (tiling.refine = \"auto\"): ", coarse.faces, " -> ", tiled.tiling.stats.faces,
                  " triangles, anisotropy p95 ", coarse.anisotropy_95, " -> ", tiled.tiling.stats.anisotropy_95, ", within 20% ",
                  coarse.scale_within_20, " -> ", tiled.tiling.stats.scale_within_20, " (tiling.refine = 0 keeps the model as it is)");
      }
    } catch (const Error& e) {
      // A surface the tiling refuses (non-manifold): the model's own UVs where it has them.
      if (mesh.uvs.size() != mesh.vertex_count()) throw;
      log::warn(e.what(), "; using the model's own UVs instead (tiling.mode = \"uv\")");
      record.mode = tiling::TilingMode::Uv;
    }
  }
  if (record.mode == tiling::TilingMode::Uv) {
    geometry::require_vdm_attributes(mesh, what);
    if (warn) geometry::warn_if_anisotropic_uvs(surface, mesh.vertex_count(), what);
  }
  return record;
}

scene::Camera LoadedScene::camera(const std::string& name) const {
  for (const auto& [n, c] : cameras)
    if (name.empty() || n == name) return c;
  if (!name.empty()) throw Error(ErrorId::CommandLine, description.source.string(), "no camera named '" + name + "'", "one of the scene's cameras");
  return scene::orbit_camera(renderer->bounds(), 30.0f, 20.0f, 2.6f * renderer->bounds().radius());
}

LoadedScene load_scene(const fs::path& path, const std::optional<fs::path>& material, const fs::path& atlas_dir_in,
                       std::optional<tiling::TilingMode> tiling, std::optional<double> tile_size) {
  const fs::path atlas_dir = atlas_dir_in.empty() ? paths::atlas_dir() : atlas_dir_in;
  LoadedScene loaded;
  const std::string ext = path.extension().string();
  const bool is_gltf = ext == ".gltf" || ext == ".glb";
  std::vector<scene::SceneCameraDesc> gltf_cameras;
  if (is_gltf) {
    if (!material) throw Error(ErrorId::CommandLine, path.string(), "a glTF file needs a material to bind", "--material FILE");
    loaded.description.source = path;
    loaded.description.name = path.stem().string();
    scene::SceneObjectDesc object;
    object.name = path.stem().string();
    object.gltf = path;
    object.material = *material;
    object.tiling = tiling;
    loaded.description.objects.push_back(object);
  } else if (ext == ".toml") {
    loaded.description = scene::load_scene_file(path);
    if (!parse_render_mode(loaded.description.mode))
      throw Error(ErrorId::ConfigRange, path.string(), "mode = \"" + loaded.description.mode + "\" is not a render mode",
                  render_mode_names());
  } else {
    throw Error(ErrorId::UnsupportedFormat, path.string(), "not a scene", "a scene file (.toml) or a glTF file (.gltf, .glb)");
  }
  loaded.renderer = std::make_unique<SceneRenderer>();
  loaded.renderer->set_clear_color(loaded.description.clear_color);
  std::vector<std::pair<std::string, scene::Camera>> file_cameras;
  // A primitive's surface warnings once, however many objects use its file (the gallery's five
  // pedestals said the same thing five times).
  std::set<std::string> warned;
  for (const auto& object : loaded.description.objects) {
    // Surface warnings after the tiling mode is known: the UVs' anisotropy matters in uv mode only.
    scene::GltfOptions gltf_options;
    gltf_options.surface.warn = false;
    scene::Scene gltf = scene::load_gltf(object.gltf, gltf_options);
    for (const auto& c : gltf.cameras) {
      scene::Camera camera = c.camera;
      camera.eye = glm::vec3(object.transform * glm::vec4(camera.eye, 1.0f));
      camera.target = glm::vec3(object.transform * glm::vec4(camera.target, 1.0f));
      file_cameras.emplace_back(c.name, camera);
    }
    for (auto& instance : gltf.meshes) {
      const auto file = binding(object, gltf, instance, loaded.description.source);
      const GpuMaterial* gpu = nullptr;
      const std::string name = object.name + "/" + instance.name;
      // World space first: tile_size is in world metres and `up` is the world's.
      instance.mesh.transform(object.transform);
      std::vector<glm::vec3> cones;
      std::shared_ptr<const ModelLook> look;
      std::vector<glm::vec2> model_uvs;
      const std::string what = object.gltf.string() + ": " + instance.element;
      const bool first = warned.insert(what).second;
      if (first) geometry::warn_if_not_closed_manifold(instance.surface.topology, what);
      if (file) {
        gpu = material_for(loaded, *file, atlas_dir);
        material::Material config = loaded.material_files.at(*file);
        if (tile_size) config.tiling.options.tile_size = *tile_size;
        ObjectTiling record =
            apply_tiling(instance.mesh, config, object.tiling, instance.tiling_hint, instance.surface, what, atlas_dir, cones, first);
        // textures = "model": the model's own textures through its own UVs, carried past the tiling.
        look = load_model_look(config, gltf, instance.material, what);
        if (look) model_uvs = carried_uvs(record.source, instance.mesh);
        record.object = name;
        record.object_index = loaded.renderer->object_count();
        loaded.tilings.push_back(std::move(record));
      }
      loaded.renderer->add({name, std::move(instance.mesh), gpu, glm::mat4(1.0f), std::move(cones), std::move(look), std::move(model_uvs)});
    }
  }
  if (loaded.renderer->object_count() == 0)
    throw Error(ErrorId::SceneInvalid, path.string(), "no triangle meshes to render", "glTF files with triangle primitives");
  for (const auto& desc : loaded.description.cameras)
    loaded.cameras.emplace_back(desc.name, scene::camera_from(desc, loaded.renderer->bounds()));
  for (auto& c : file_cameras) loaded.cameras.push_back(std::move(c));
  return loaded;
}

}  // namespace mesotile::render
