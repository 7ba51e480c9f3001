#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/core/paths.h>
#include <mesotile/geometry/surface.h>
#include <mesotile/material/material.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/fidelity.h>
#include <mesotile/render/scene_loader.h>
#include <mesotile/scene/gltf.h>

#include <epoxy/gl.h>

#include <chrono>
#include <cmath>
#include <limits>

namespace mesotile::render {
namespace {

struct Shot {
  Image color;  // sRGB values, RGB
  Image mask;
};

Shot shoot(SceneRenderer& renderer, const FidelityCase& c, const scene::Camera& camera, const scene::DirectionalLight& light,
           const RenderMode& mode) {
  const auto frame = capture_offscreen({c.width, c.height, c.samples}, [&] {
    if (c.diagnostics.sample_shading) {  // FidelityDiagnostics::sample_shading: one invocation per sample
      glEnable(GL_SAMPLE_SHADING);
      glMinSampleShading(1.0f);
    }
    renderer.render(camera, light, c.width, c.height, mode);
    glDisable(GL_SAMPLE_SHADING);
  });
  Shot shot{png_values(frame.color), Image(c.width, c.height, 1)};
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) shot.mask.at(x, y, 0) = frame.color.at(x, y, 3) > 0.5f ? 1.0f : 0.0f;
  // Quantise as the PNG would, so metrics equal those of mesotile-compare on the written files.
  for (float& v : shot.color.pixels) v = std::round(std::clamp(v, 0.0f, 1.0f) * 255.0f) / 255.0f;
  return shot;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The close-up of FidelityCase::tile_pixels: the vertex nearest to the orbit camera among those
// facing it (within 45 degrees), seen along the orbit's line of sight from where a tile there
// spans `tile_pixels` pixels: distance s f / tile_pixels, with s the tile's width in metres
// (from a triangle at the vertex: the square root of its world area over its tile-space area)
// and f = (height / 2) / tan(fov / 2) pixels.
scene::Camera close_up_camera(const std::vector<geometry::TriangleMesh>& meshes, const scene::Camera& orbit, int height,
                              float tile_pixels, double repeat) {
  float best = std::numeric_limits<float>::max();
  glm::vec3 point = orbit.target;
  double metres_per_tile = 0.0;
  for (const auto& mesh : meshes)
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      const std::uint32_t i = mesh.indices[t];
      const glm::vec3 to_eye = orbit.eye - mesh.positions[i];
      const float d = glm::length(to_eye);
      if (d >= best || glm::dot(mesh.normals[i], to_eye) < 0.7071f * d) continue;
      const glm::vec3 p0 = mesh.positions[i], p1 = mesh.positions[mesh.indices[t + 1]], p2 = mesh.positions[mesh.indices[t + 2]];
      const glm::dvec2 u0 = glm::dvec2(mesh.uvs[i]) * repeat, u1 = glm::dvec2(mesh.uvs[mesh.indices[t + 1]]) * repeat,
                       u2 = glm::dvec2(mesh.uvs[mesh.indices[t + 2]]) * repeat;
      const double tile_area = std::abs((u1.x - u0.x) * (u2.y - u0.y) - (u2.x - u0.x) * (u1.y - u0.y));
      const double world_area = glm::length(glm::cross(glm::dvec3(p1 - p0), glm::dvec3(p2 - p0)));
      if (tile_area <= 0.0 || world_area <= 0.0) continue;
      best = d;
      point = p0;
      metres_per_tile = std::sqrt(world_area / tile_area);
    }
  if (metres_per_tile <= 0.0) throw Error(ErrorId::MeshInvalid, "", "no surface faces the close-up's camera", "a closed mesh with UVs");
  const double focal = 0.5 * height / std::tan(glm::radians(double(orbit.fov_y_degrees)) * 0.5);
  const float distance = float(metres_per_tile * focal / tile_pixels);
  scene::Camera camera = orbit;
  camera.target = point;
  camera.eye = point + glm::normalize(orbit.eye - point) * distance;
  camera.near_plane = 0.1f * distance;
  camera.far_plane = distance + 4.0f * glm::length(orbit.eye - orbit.target);
  return camera;
}

}  // namespace

// The generated meshes get engine-made coordinates at the tile their UVs gave
// (FidelityCase::tile_from_uvs): each case shows its mesostructure at the density it was measured
// at, as the scene files do by their objects' scale. `uv`: the mesh's UVs, where they measure
// better with this material's own settings: on the rounded box (its hint), and the bricks'
// (symmetry 2, courses level) bend the knot's tube (anisotropy p95 2.04 against its UVs' 1.52),
// as the scene bricks-torus_knot.toml says too (docs/TILING.md "Using it").
std::vector<FidelityCase> default_fidelity_cases() {
  const struct {
    const char* material;
    const char* mesh;
    bool uv;
  } pairs[] = {{"bricks", "uv_sphere", false}, {"weave", "torus", false},     {"rivets", "rounded_box", true},
               {"pebbles", "genus2", false},   {"bricks", "torus_knot", true}, {"rivets", "capsule", false}};
  std::vector<FidelityCase> cases;
  for (const auto& p : pairs)
    for (const char* view : {"front", "grazing", "close"}) {
      const bool grazing = view == std::string("grazing");
      FidelityCase c;
      c.name = std::string(p.material) + "-" + p.mesh + "-" + view;
      c.gltf = paths::asset_dir() / "meshes" / (std::string(p.mesh) + ".glb");
      c.material = paths::material_dir() / (std::string(p.material) + ".toml");
      if (p.uv)
        c.tiling = tiling::TilingMode::Uv;
      else
        c.tile_from_uvs = true;
      c.azimuth = grazing ? 75.0f : 30.0f;
      c.elevation = grazing ? 3.0f : 25.0f;
      c.distance = grazing ? 2.2f : 2.4f;
      if (view == std::string("close")) c.tile_pixels = 128.0f;
      cases.push_back(c);
    }
  return cases;
}

std::vector<FidelityCase> shared_material_fidelity_cases() {
  std::vector<FidelityCase> cases;
  if (!paths::shared_asset_dir()) return cases;
  const struct {
    const char* material;
    const char* mesh;
    bool uv;  // as in default_fidelity_cases
  } pairs[] = {{"bricks102", "torus", false}, {"ground054", "uv_sphere", false}, {"facade", "rounded_box", true}, {"crate", "rounded_box", true}};
  for (const auto& p : pairs) {
    FidelityCase c;
    c.name = std::string(p.material) + "-" + p.mesh + "-front";
    c.gltf = paths::asset_dir() / "meshes" / (std::string(p.mesh) + ".glb");
    c.material = paths::material_dir() / "shared" / (std::string(p.material) + ".toml");
    if (p.uv)
      c.tiling = tiling::TilingMode::Uv;
    else
      c.tile_from_uvs = true;
    c.azimuth = 30.0f;
    c.elevation = 25.0f;
    c.distance = 2.4f;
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

FidelityResult run_fidelity_case(const FidelityCase& c, const fs::path& atlas_dir, bool measure_convergence,
                                 const ReferenceParams& reference_params) {
  // The diagnostic modes, checked before anything is loaded or drawn.
  std::vector<std::pair<std::string, RenderMode>> extra_modes;
  for (const std::string& name : c.diagnostics.modes) {
    const auto mode = name == "exact" ? std::optional<RenderMode>(RenderMode{SurfaceMode::Pom, kExactLayers}) : parse_render_mode(name);
    if (!mode)
      throw Error(ErrorId::CommandLine, "", "unknown fidelity mode '" + name + "'", std::string("exact or ") + render_mode_names());
    extra_modes.emplace_back(name, *mode);
  }
  scene::GltfOptions gltf_options;
  gltf_options.surface.warn = false;  // apply_tiling warns about what the chosen mode uses
  scene::Scene loaded = scene::load_gltf(c.gltf, gltf_options);
  material::Material material = material::load_material(c.material);
  if (c.tile_size) material.tiling.options.tile_size = *c.tile_size;
  if (c.tile_from_uvs) {
    if (loaded.meshes.empty() || !loaded.meshes[0].surface.has_uvs)
      throw Error(ErrorId::MeshInvalid, c.gltf.string(), "tile_from_uvs needs a mesh with UVs", "TEXCOORD_0");
    material.tiling.options.tile_size = double(loaded.meshes[0].surface.tile_scale.median) / material.tiling.repeat;
  }
  const FidelityDiagnostics& diagnostics = c.diagnostics;
  if (diagnostics.constant_albedo) material.textures.albedo.reset();  // the base colour alone
  const auto gpu_material = GpuMaterial::load(material, atlas_dir);
  if (!diagnostics.normal_map) gpu_material->params().normal_scale = 0.0f;
  gpu_material->params().depth *= diagnostics.depth_scale;
  if (!diagnostics.shadows || !diagnostics.own_shadow_tests) gpu_material->params().self_shadows = 0;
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
  auto make_renderer = [&](const ReferenceParams& params) {
    auto renderer = std::make_unique<SceneRenderer>();
    for (const auto& instance : tiled) renderer->add({instance.name, instance.mesh, gpu_material.get(), glm::mat4(1.0f)});
    renderer->set_reference_params(params);
    renderer->set_shadows(diagnostics.shadows);
    return renderer;
  };
  auto renderer = make_renderer(reference_params);
  scene::Camera camera = scene::orbit_camera(renderer->bounds(), c.azimuth, c.elevation, c.distance * renderer->bounds().radius());
  if (c.tile_pixels > 0.0f) {
    std::vector<geometry::TriangleMesh> meshes;
    for (const auto& instance : tiled) meshes.push_back(instance.mesh);
    camera = close_up_camera(meshes, camera, c.height, c.tile_pixels, gpu_material->params().repeat);
  }
  scene::DirectionalLight light;
  light.direction = scene::direction_from_angles(c.light_azimuth, c.light_elevation);

  FidelityResult result;
  result.fidelity_case = c;
  // The reference's cost: its first frame builds the refined base; the primitives query counts
  // what the tessellation made in both passes.
  GLuint query = 0;
  glGenQueries(1, &query);
  glBeginQuery(GL_PRIMITIVES_GENERATED, query);
  const auto start = std::chrono::steady_clock::now();
  const Shot reference = shoot(*renderer, c, camera, light, *parse_render_mode("reference"));
  const double first_frame = seconds_since(start);
  glEndQuery(GL_PRIMITIVES_GENERATED);
  GLuint64 primitives = 0;
  glGetQueryObjectui64v(query, GL_QUERY_RESULT, &primitives);
  glDeleteQueries(1, &query);
  result.reference_build_seconds = renderer->reference_stats().build_seconds;
  result.reference_frame_seconds = first_frame - result.reference_build_seconds;
  result.reference_base_triangles = renderer->reference_stats().base_triangles;
  result.reference_level = renderer->reference_stats().level;
  result.reference_tessellated_triangles = std::size_t(primitives);
  const Shot vdm = shoot(*renderer, c, camera, light, *parse_render_mode("vdm"));
  const Shot pom = shoot(*renderer, c, camera, light, *parse_render_mode("pom-32"));
  const Shot normal = shoot(*renderer, c, camera, light, *parse_render_mode("normal"));
  result.vdm = measure_fidelity(vdm.color, reference.color, vdm.mask, reference.mask);
  result.pom = measure_fidelity(pom.color, reference.color, pom.mask, reference.mask);
  result.normal = measure_fidelity(normal.color, reference.color, normal.mask, reference.mask);
  result.sheet = contact_sheet({reference.color, vdm.color, pom.color, normal.color, error_map(vdm.color, reference.color)});
  result.reference_color = reference.color;
  result.reference_mask = reference.mask;
  for (const auto& [name, mode] : extra_modes) {
    if (name == "exact") gpu_material->params().pom_refine_steps = kExactBisections;
    const Shot shot = shoot(*renderer, c, camera, light, mode);
    gpu_material->params().pom_refine_steps = 0;
    result.extra.push_back({name, measure_fidelity(shot.color, reference.color, shot.mask, reference.mask), shot.color, shot.mask});
  }
  if (measure_convergence) {
    auto finer = make_renderer(reference_params.finer());
    const Shot finer_reference = shoot(*finer, c, camera, light, *parse_render_mode("reference"));
    result.convergence = measure_fidelity(finer_reference.color, reference.color, finer_reference.mask, reference.mask);
    result.finer_reference_color = finer_reference.color;
  }
  return result;
}

}  // namespace mesotile::render
