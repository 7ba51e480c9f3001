#include <mesotile/core/log.h>
#include <mesotile/core/paths.h>
#include <mesotile/geometry/surface.h>
#include <mesotile/material/material.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/fidelity.h>
#include <mesotile/render/scene_loader.h>
#include <mesotile/scene/gltf.h>

namespace mesotile::render {
namespace {

struct Shot {
  Image color;  // sRGB values, RGB
  Image mask;
};

Shot shoot(SceneRenderer& renderer, const FidelityCase& c, const scene::Camera& camera, const scene::DirectionalLight& light,
           const RenderMode& mode) {
  const auto frame = capture_offscreen({c.width, c.height, c.samples},
                                       [&] { renderer.render(camera, light, c.width, c.height, mode); });
  Shot shot{png_values(frame.color), Image(c.width, c.height, 1)};
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) shot.mask.at(x, y, 0) = frame.color.at(x, y, 3) > 0.5f ? 1.0f : 0.0f;
  // Quantise as the PNG would, so metrics equal those of mesotile-compare on the written files.
  for (float& v : shot.color.pixels) v = std::round(std::clamp(v, 0.0f, 1.0f) * 255.0f) / 255.0f;
  return shot;
}

}  // namespace

std::vector<FidelityCase> default_fidelity_cases() {
  const struct {
    const char* material;
    const char* mesh;
  } pairs[] = {{"bricks", "uv_sphere"}, {"weave", "torus"}, {"rivets", "rounded_box"}, {"pebbles", "genus2"},
               {"bricks", "torus_knot"}, {"rivets", "capsule"}};
  std::vector<FidelityCase> cases;
  for (const auto& p : pairs)
    for (const bool grazing : {false, true}) {
      FidelityCase c;
      c.name = std::string(p.material) + "-" + p.mesh + (grazing ? "-grazing" : "-front");
      c.gltf = paths::asset_dir() / "meshes" / (std::string(p.mesh) + ".glb");
      c.material = paths::material_dir() / (std::string(p.material) + ".toml");
      c.azimuth = grazing ? 75.0f : 30.0f;
      c.elevation = grazing ? 3.0f : 25.0f;
      c.distance = grazing ? 2.2f : 2.4f;
      cases.push_back(c);
    }
  return cases;
}

std::vector<FidelityCase> shared_fidelity_cases() {
  std::vector<FidelityCase> cases;
  const auto dir = paths::shared_asset_dir();
  if (!dir) return cases;
  const struct {
    const char* name;
    const char* file;
    const char* material;
    double tile_size;  // metres: Spot 1.7 m long, the knot 50 m across
  } models[] = {{"spot", "models/spot/spot_triangulated.gltf", "bricks", 0.15},
                {"torusknot", "models/torusknot.gltf", "bricks", 4.0}};
  for (const auto& m : models)
    for (const bool grazing : {false, true}) {
      FidelityCase c;
      c.name = std::string(m.material) + "-" + m.name + "-auto" + (grazing ? "-grazing" : "-front");
      c.gltf = *dir / m.file;
      c.material = paths::material_dir() / (std::string(m.material) + ".toml");
      c.tiling = tiling::TilingMode::Auto;
      c.tile_size = m.tile_size;
      c.azimuth = grazing ? 75.0f : 60.0f;
      c.elevation = grazing ? 3.0f : 15.0f;
      c.distance = grazing ? 2.2f : 2.4f;
      cases.push_back(c);
    }
  return cases;
}

FidelityResult run_fidelity_case(const FidelityCase& c, const fs::path& atlas_dir, bool measure_convergence) {
  scene::GltfOptions gltf_options;
  gltf_options.surface.warn = false;  // apply_tiling warns about what the chosen mode uses
  scene::Scene loaded = scene::load_gltf(c.gltf, gltf_options);
  material::Material material = material::load_material(c.material);
  if (c.tile_size) material.tiling.options.tile_size = *c.tile_size;
  const auto gpu_material = GpuMaterial::load(material, atlas_dir);
  // Tile coordinates as the scene loader gives them: the reference displaces with the same ones.
  struct Tiled {
    std::string name;
    geometry::TriangleMesh mesh;
  };
  std::vector<Tiled> tiled;
  for (auto& instance : loaded.meshes) {
    std::vector<glm::vec3> cones;
    apply_tiling(instance.mesh, material, c.tiling, instance.tiling_hint, instance.surface,
                 c.gltf.string() + ": " + instance.element, atlas_dir, cones);
    tiled.push_back({instance.name, std::move(instance.mesh)});
  }
  auto make_renderer = [&](int level_offset) {
    auto renderer = std::make_unique<SceneRenderer>();
    for (const auto& instance : tiled) renderer->add({instance.name, instance.mesh, gpu_material.get(), glm::mat4(1.0f)});
    if (level_offset != 0) {
      ReferenceParams params;
      params.level = reference_level(tiled.front().mesh, gpu_material->height_field(),
                                     {gpu_material->params().depth, gpu_material->params().repeat}) +
                     level_offset;
      renderer->set_reference_params(params);
    }
    return renderer;
  };
  auto renderer = make_renderer(0);
  const scene::Camera camera = scene::orbit_camera(renderer->bounds(), c.azimuth, c.elevation, c.distance * renderer->bounds().radius());
  scene::DirectionalLight light;
  light.direction = scene::direction_from_angles(c.light_azimuth, c.light_elevation);

  FidelityResult result;
  result.fidelity_case = c;
  const Shot reference = shoot(*renderer, c, camera, light, *parse_render_mode("reference"));
  const Shot vdm = shoot(*renderer, c, camera, light, *parse_render_mode("vdm"));
  const Shot pom = shoot(*renderer, c, camera, light, *parse_render_mode("pom-32"));
  const Shot normal = shoot(*renderer, c, camera, light, *parse_render_mode("normal"));
  result.vdm = measure_fidelity(vdm.color, reference.color, vdm.mask, reference.mask);
  result.pom = measure_fidelity(pom.color, reference.color, pom.mask, reference.mask);
  result.normal = measure_fidelity(normal.color, reference.color, normal.mask, reference.mask);
  result.sheet = contact_sheet({reference.color, vdm.color, pom.color, normal.color, error_map(vdm.color, reference.color)});
  if (measure_convergence) {
    auto finer = make_renderer(1);
    const Shot finer_reference = shoot(*finer, c, camera, light, *parse_render_mode("reference"));
    result.reference_convergence =
        measure_fidelity(finer_reference.color, reference.color, finer_reference.mask, reference.mask).mean_color_error;
  }
  return result;
}

}  // namespace mesotile::render
