#include <mesotile/core/config.h>
#include <mesotile/core/paths.h>
#include <mesotile/scene/scene_file.h>
#include <mesotile/tiling/tiling.h>

#include <glm/gtc/matrix_transform.hpp>

namespace mesotile::scene {

std::optional<fs::path> resolve_material_reference(const std::string& reference, const fs::path& relative_to) {
  const bool is_path = fs::path(reference).extension() == ".toml";
  const fs::path resolved = is_path ? (relative_to.parent_path() / reference).lexically_normal()
                                    : paths::material_dir() / (reference + ".toml");
  std::error_code ec;
  if (!fs::is_regular_file(resolved, ec)) return std::nullopt;
  return resolved;
}

namespace {

glm::vec3 vec3_of(const std::vector<double>& v) { return {float(v[0]), float(v[1]), float(v[2])}; }

fs::path material_or_fail(ConfigReader& reader, const std::string& key, const std::string& reference) {
  const auto resolved = resolve_material_reference(reference, reader.file());
  if (!resolved)
    reader.fail(ErrorId::FileNotFound, key, reader.full(key) + " = \"" + reference + "\": no such material",
                "a material name in " + paths::material_dir().string() + " or a path ending in .toml");
  return *resolved;
}

}  // namespace

SceneFile parse_scene_file(std::string_view text, const fs::path& path) {
  const toml::table root = parse_config(text, path);
  ConfigReader r(root, path);
  SceneFile scene;
  scene.source = path;
  scene.name = r.string("name").value_or(path.stem().string());
  scene.mode = r.string("mode").value_or("vdm");
  if (auto light = r.table("light")) {
    const double az = light->number("azimuth", 45.0, -360.0, 360.0);
    const double el = light->number("elevation", 45.0, -90.0, 90.0);
    scene.light.direction = direction_from_angles(float(az), float(el));
    scene.light.intensity = float(light->number("intensity", 1.0, 0.0, 1e3));
    if (auto color = light->numbers("color", 3, 0.0, 1e3)) scene.light.color = vec3_of(*color);
  }
  if (auto clear = r.numbers("clear_color", 3, 0.0, 1.0)) scene.clear_color = vec3_of(*clear);
  for (auto& c : r.tables("cameras")) {
    SceneCameraDesc camera;
    camera.name = c.string("name").value_or("camera" + std::to_string(scene.cameras.size()));
    camera.fov_y_degrees = float(c.number("fov", 45.0, 1.0, 170.0));
    const auto orbit = c.numbers("orbit", 3, -1e6, 1e6);
    const auto eye = c.numbers("eye", 3, -1e6, 1e6);
    const auto target = c.numbers("target", 3, -1e6, 1e6);
    if (orbit && (eye || target)) c.fail(ErrorId::ConfigRange, "orbit", c.full("orbit") + " together with eye / target", "either orbit or eye and target");
    if (orbit) {
      camera.orbit_angles = vec3_of(*orbit);
      if (camera.orbit_angles.z < 0.0f) c.fail(ErrorId::ConfigRange, "orbit", c.full("orbit") + " has a negative distance", "distance >= 0 (0: fit the scene)");
    } else if (eye && target) {
      camera.orbit = false;
      camera.eye = vec3_of(*eye);
      camera.target = vec3_of(*target);
    } else if (eye || target) {
      c.missing(eye ? "target" : "eye", "a camera given by position needs both eye and target");
    }
    scene.cameras.push_back(camera);
  }
  for (auto& o : r.tables("objects")) {
    SceneObjectDesc object;
    object.line = o.line();
    const auto gltf = o.path("gltf");
    if (!gltf) o.missing("gltf", "the glTF file (.gltf or .glb) of this object");
    object.gltf = *gltf;
    object.name = o.string("name").value_or(gltf->stem().string());
    if (auto m = o.string("material")) object.material = material_or_fail(o, "material", *m);
    // Absent: the material's tiling.mode, then the model's hint decide (scene_file.h).
    const std::string tiling = o.choice("tiling", "", {tiling::tiling_mode_name(tiling::TilingMode::Auto),
                                                       tiling::tiling_mode_name(tiling::TilingMode::Uv)});
    if (!tiling.empty()) object.tiling = tiling::parse_tiling_mode(tiling);
    for (auto& [name, reference] : o.string_map("materials")) {
      const auto resolved = resolve_material_reference(reference, path);
      if (!resolved)
        o.fail(ErrorId::FileNotFound, "materials", o.full("materials") + "." + name + " = \"" + reference + "\": no such material",
               "a material name in " + paths::material_dir().string() + " or a path ending in .toml");
      object.materials.emplace_back(name, *resolved);
    }
    glm::mat4 t(1.0f);
    if (auto p = o.numbers("position", 3, -1e6, 1e6)) t = glm::translate(t, vec3_of(*p));
    if (auto rot = o.numbers("rotation", 3, -1e4, 1e4)) {
      const glm::vec3 a = glm::radians(vec3_of(*rot));
      t = t * glm::rotate(glm::mat4(1.0f), a.z, {0, 0, 1}) * glm::rotate(glm::mat4(1.0f), a.y, {0, 1, 0}) *
          glm::rotate(glm::mat4(1.0f), a.x, {1, 0, 0});
    }
    if (const toml::node* s = o.node("scale")) {
      if (s->is_array()) {
        t = glm::scale(t, vec3_of(*o.numbers("scale", 3, 1e-6, 1e6)));
      } else {
        t = glm::scale(t, glm::vec3(float(o.number("scale", 1.0, 0.0, 1e6, true))));
      }
    }
    object.transform = t;
    scene.objects.push_back(std::move(object));
  }
  if (scene.objects.empty()) r.missing("objects", "at least one [[objects]] table with a gltf");
  r.reject_unknown();
  return scene;
}

tiling::TilingMode effective_tiling_mode(std::optional<tiling::TilingMode> object, std::optional<tiling::TilingMode> material,
                                         std::optional<tiling::TilingMode> model_hint) {
  return object.value_or(material.value_or(model_hint.value_or(tiling::TilingMode::Auto)));
}

SceneFile load_scene_file(const fs::path& path) { return parse_scene_file(read_text_file(path), path); }

Camera camera_from(const SceneCameraDesc& desc, const geometry::Bounds& bounds) {
  Camera camera;
  if (desc.orbit) {
    const float distance = desc.orbit_angles.z > 0.0f ? desc.orbit_angles.z : 2.6f * bounds.radius();
    camera = orbit_camera(bounds, desc.orbit_angles.x, desc.orbit_angles.y, distance);
  } else {
    camera.eye = desc.eye;
    camera.target = desc.target;
    const float radius = bounds.radius();
    const float to_centre = glm::length(bounds.center() - desc.eye);
    camera.far_plane = to_centre + radius * 1.05f;
    camera.near_plane = std::max(to_centre - radius * 1.05f, camera.far_plane * 1e-4f);
  }
  camera.fov_y_degrees = desc.fov_y_degrees;
  return camera;
}

}  // namespace mesotile::scene
