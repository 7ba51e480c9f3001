#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/render/scene_renderer.h>
#include <mesotile/vdm/height_field.h>

#include <common/bindings.h>
#include <epoxy/gl.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace mesotile::render {

struct SceneRenderer::Entry {
  SceneObject object;
  std::unique_ptr<GpuMesh> base;
  std::unique_ptr<GpuReferenceMesh> reference;  // built on first use of the reference mode
};

std::string RenderMode::name() const {
  const std::string surface_name = surface == SurfaceMode::Pom ? "pom-" + std::to_string(pom_steps) : surface_mode_name(surface);
  // The tile view exists in every surface mode; plain "tile" is vdm's, as it always was.
  if (debug == DebugView::Tile && surface != SurfaceMode::Vdm) return "tile-" + surface_name;
  if (debug != DebugView::None) return debug_view_name(debug);
  return surface_name;
}

namespace {
float uniform_scale(const glm::mat4& model) {  // a non-uniform one: the geometric mean
  return std::cbrt(std::abs(glm::determinant(glm::mat3(model))));
}
float median_tile_metres(const geometry::TriangleMesh& mesh, double repeat, const glm::mat4& model) {
  std::vector<float> widths = mesh.tile_scales;
  std::nth_element(widths.begin(), widths.begin() + std::ptrdiff_t(widths.size() / 2), widths.end());
  return widths[widths.size() / 2] / float(repeat) * uniform_scale(model);
}
}  // namespace

float largest_tile_pixels(const geometry::TriangleMesh& mesh, const glm::mat4& model, double repeat,
                          const scene::Camera& camera, int width, int height) {
  if (width <= 0 || height <= 0 || !(repeat > 0) || mesh.tile_scales.empty() || mesh.tile_scales.size() != mesh.positions.size())
    return 0.0f;
  const glm::mat4 view_model = camera.view() * model;
  const glm::mat4 projection = camera.projection(float(width) / float(height));
  float nearest = std::numeric_limits<float>::infinity();
  for (const glm::vec3& p : mesh.positions) {
    const glm::vec4 eye = view_model * glm::vec4(p, 1.0f);
    const float depth = -eye.z;
    if (depth < camera.near_plane || depth > camera.far_plane) continue;
    const glm::vec4 clip = projection * eye;
    if (std::abs(clip.x) <= clip.w && std::abs(clip.y) <= clip.w) nearest = std::min(nearest, depth);
  }
  if (!std::isfinite(nearest)) return 0.0f;
  const float pixels_per_unit_at_depth_1 = float(height) / (2.0f * std::tan(glm::radians(camera.fov_y_degrees) * 0.5f));
  return median_tile_metres(mesh, repeat, model) / nearest * pixels_per_unit_at_depth_1;
}

std::optional<std::string> minified_relief_warning(const SceneObject& object, const scene::Camera& camera, int width,
                                                   int height) {
  if (!object.material || object.mesh.tile_scales.empty()) return std::nullopt;
  const double repeat = object.material->params().repeat;
  const float pixels = largest_tile_pixels(object.mesh, object.model, repeat, camera, width, height);
  if (pixels <= 0.0f || pixels >= float(MT_VDM_FADE_PIXELS)) return std::nullopt;
  const float across = 2.0f * object.mesh.bounds().radius() * uniform_scale(object.model);
  const float tile = median_tile_metres(object.mesh, repeat, object.model);
  std::ostringstream text;
  text.precision(3);
  text << object.name << ": its tiles come out at most " << pixels << " px wide from this camera (" << tile
       << " m a tile at the median, on a model " << across << " m across), so vdm has faded toward normal "
       << "mapping everywhere (from " << MT_VDM_FADE_PIXELS << " px per tile, fully at " << MT_VDM_FADED_PIXELS
       << ") and the relief " << (pixels < float(MT_VDM_FADED_PIXELS) ? "does not show" : "barely shows")
       << ". glTF positions are metres: for a model in other units give a larger tile size (mesotile-capture --tile-size, "
          "the game panel's tile size, or the material's tiling.tile_size) or scale it in a scene file; or move the camera "
          "closer";
  return text.str();
}

const char* render_mode_names() {
  return "vdm, vdm-compressed, normal, pom, pom-N (N steps), reference, coverage, distance, curvature, theta, "
         "tile-coordinates, tile (the tile view in vdm), tile-MODE (in another mode: tile-pom, tile-normal, ...)";
}

std::optional<RenderMode> parse_render_mode(std::string_view name) {
  RenderMode mode;
  // "tile-MODE": the tile view drawn by that surface mode (checked before the debug views' names
  // only where the rest names a mode, so "tile-coordinates" stays a debug view).
  if (name.rfind("tile-", 0) == 0) {
    if (auto surface = parse_render_mode(name.substr(5)); surface && surface->debug == DebugView::None) {
      surface->debug = DebugView::Tile;
      return surface;
    }
  }
  if (auto surface = parse_surface_mode(name)) {
    mode.surface = *surface;
    return mode;
  }
  if (name.rfind("pom-", 0) == 0) {
    int steps = 0;
    const auto digits = name.substr(4);
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), steps);
    if (ec != std::errc() || end != digits.data() + digits.size() || steps < 1 || steps > 512) return std::nullopt;
    mode.surface = SurfaceMode::Pom;
    mode.pom_steps = steps;
    return mode;
  }
  if (auto view = parse_debug_view(name); view && *view != DebugView::None) {
    mode.surface = SurfaceMode::Vdm;
    mode.debug = *view;
    return mode;
  }
  return std::nullopt;
}

SceneRenderer::SceneRenderer() = default;
SceneRenderer::~SceneRenderer() = default;

namespace {

// The object's bounds in the scene: its mesh's box moved by `model`.
geometry::Bounds world_bounds(const SceneObject& object) {
  geometry::Bounds b = object.mesh.bounds();
  if (object.model == glm::mat4(1.0f)) return b;
  geometry::Bounds moved;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::vec3 p((corner & 1) ? b.max.x : b.min.x, (corner & 2) ? b.max.y : b.min.y, (corner & 4) ? b.max.z : b.min.z);
    moved.extend(glm::vec3(object.model * glm::vec4(p, 1.0f)));
  }
  return moved;
}

void warn_about_cones(const SceneObject& object) {
  if (object.cones.size() > MT_MAX_CONES)
    log::warn(object.name, ": ", object.cones.size(), " tiling cones; the tile view marks the first ", MT_MAX_CONES);
}

}  // namespace

void SceneRenderer::add(SceneObject object) {
  auto entry = std::make_unique<Entry>();
  entry->base = std::make_unique<GpuMesh>(object.mesh, object.model_uvs);
  bounds_.extend(world_bounds(object));
  shadow_valid_ = false;
  warn_about_cones(object);
  entry->object = std::move(object);
  objects_.push_back(std::move(entry));
}

void SceneRenderer::set_mesh(std::size_t index, geometry::TriangleMesh mesh, std::vector<glm::vec3> cones,
                             const geometry::TriangleMesh& source) {
  MESOTILE_ASSERT(index < objects_.size(), "object index");
  Entry& entry = *objects_[index];
  // Upload first: should it throw, the object keeps drawing its old mesh.
  // The model's own UVs follow the new vertex stream when it was tiled from the same source.
  std::vector<glm::vec2> model_uvs;
  if (entry.object.model_look) model_uvs = carried_uvs(source, mesh);
  entry.base = std::make_unique<GpuMesh>(mesh, model_uvs);
  entry.object.model_uvs = std::move(model_uvs);
  entry.object.mesh = std::move(mesh);
  entry.object.cones = std::move(cones);
  entry.reference.reset();  // displaced from the old coordinates
  shadow_valid_ = false;    // the casters' vertex streams changed
  warn_about_cones(entry.object);
  // A new mesh may have other positions; the bounds (shadow map frustum, orbit) follow.
  bounds_ = {};
  for (const auto& e : objects_) bounds_.extend(world_bounds(e->object));
}

const SceneObject& SceneRenderer::object(std::size_t index) const {
  MESOTILE_ASSERT(index < objects_.size(), "object index");
  return objects_[index]->object;
}

void SceneRenderer::set_material(std::size_t index, const GpuMaterial* material) {
  MESOTILE_ASSERT(index < objects_.size(), "object index");
  objects_[index]->object.material = material;
  objects_[index]->reference.reset();
  shadow_valid_ = false;
}

void SceneRenderer::invalidate_references() {
  shadow_valid_ = false;
  for (auto& e : objects_) e->reference.reset();
}

const GpuReferenceMesh* SceneRenderer::reference_for(Entry& entry, SurfaceMode mode) {
  if (mode != SurfaceMode::Reference || !entry.object.material) return nullptr;
  if (!entry.reference) {
    const auto start = std::chrono::steady_clock::now();
    const GpuMaterial& m = *entry.object.material;
    ReferenceParams params = reference_params_;
    params.depth = m.params().depth;
    params.repeat = m.params().repeat;
    const ReferenceMesh refined = build_reference(entry.object.mesh, m.height_field(), params);
    entry.reference = std::make_unique<GpuReferenceMesh>(refined);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    reference_stats_.base_triangles += entry.reference->triangle_count();
    reference_stats_.level = std::max(reference_stats_.level, refined.level);
    reference_stats_.build_seconds += seconds;
    log::info("reference: ", refined.mesh.name, ", ", entry.reference->triangle_count(), " triangles to tessellate, built in ",
              int(seconds * 1000.0), " ms");
  }
  return entry.reference.get();
}

void SceneRenderer::draw_entry(Entry& e, const RenderMode& mode, const FrameUniforms& camera_frame, const SurfaceMaps& maps,
                               const SurfaceParams& params, SurfaceRenderer::Pass pass) {
  const SurfaceMode surface = e.object.material ? mode.surface : SurfaceMode::Normal;
  const DebugView debug = pass == SurfaceRenderer::Pass::Color ? mode.debug : DebugView::None;
  if (const GpuReferenceMesh* reference = reference_for(e, surface)) {
    const ReferenceUniforms camera =
        make_reference_uniforms(camera_frame.view_projection, camera_frame.projection, glm::vec3(camera_frame.camera_position),
                                camera_frame.view_direction, camera_frame.viewport.y, reference_params_,
                                e.object.material->height_field().width());
    surfaces_.draw(*reference, camera, e.object.model, maps, params, debug, pass, e.object.cones);
  } else {
    surfaces_.draw(*e.base, e.object.model, maps, params, surface, debug, pass, e.object.cones);
  }
}

SurfaceParams SceneRenderer::params_for(const Entry& entry, const RenderMode& mode) const {
  SurfaceParams params = entry.object.material ? entry.object.material->params() : SurfaceParams{};
  if (!entry.object.material) params.depth = 0.0f;
  params.pom_steps = mode.pom_steps;
  return params;
}

SurfaceMaps SceneRenderer::maps_for(const Entry& entry, SurfaceParams& params) const {
  SurfaceMaps maps = entry.object.material ? entry.object.material->maps() : SurfaceMaps{};
  if (entry.object.material && entry.object.model_look) apply_model_look(*entry.object.model_look, maps, params);
  return maps;
}

void SceneRenderer::render(const scene::Camera& camera, const scene::DirectionalLight& light, int width, int height,
                           const RenderMode& mode) {
  // Objects without a material (plain geometry) are drawn as normal-mapped with neutral maps (draw_entry).
  FrameUniforms frame = make_frame_uniforms(camera, light, width, height);
  if (shadows_enabled_ && !bounds_.empty()) {
    // The reference casts the triangles its camera's tessellation made, so it never reuses.
    const bool reuse = shadow_caching_ && shadow_valid_ && shadow_light_ == light.direction && shadow_mode_ == mode.surface &&
                       shadow_pom_steps_ == mode.pom_steps &&  // the POM caster marches pom_steps
                       mode.surface != SurfaceMode::Reference;
    if (!reuse) {
      surfaces_.begin_frame(shadow_map_.begin(bounds_, light));
      for (auto& e : objects_) {
        SurfaceParams params = params_for(*e, mode);
        const SurfaceMaps maps = maps_for(*e, params);
        draw_entry(*e, mode, frame, maps, params, SurfaceRenderer::Pass::Shadow);
      }
      shadow_map_.end();
      shadow_valid_ = true;
      shadow_light_ = light.direction;
      shadow_mode_ = mode.surface;
      shadow_pom_steps_ = mode.pom_steps;
    }
    shadow_map_.apply(frame);
  }
  surfaces_.begin_frame(frame);
  glClearColor(clear_color_.r, clear_color_.g, clear_color_.b, 0.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  for (auto& e : objects_) {
    SurfaceParams params = params_for(*e, mode);
    const SurfaceMaps maps = maps_for(*e, params);
    draw_entry(*e, mode, frame, maps, params, SurfaceRenderer::Pass::Color);
  }
}

}  // namespace mesotile::render
