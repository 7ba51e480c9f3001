#include "world.h"

#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/core/paths.h>
#include <mesotile/material/material.h>
#include <mesotile/scene/gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

namespace mesotile::game {
namespace {

std::vector<fs::path> toml_files_in(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_regular_file() && entry.path().extension() == ".toml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

fs::path canonical_or_same(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p : c;
}

// The scene object a renderer object came from: the loader names them "OBJECT/MESH".
const scene::SceneObjectDesc* description_of(const scene::SceneFile& description, const std::string& object) {
  const scene::SceneObjectDesc* best = nullptr;
  for (const auto& o : description.objects)
    if (object.rfind(o.name + "/", 0) == 0 && (!best || o.name.size() > best->name.size())) best = &o;
  return best;
}

// The models' own tiling hints (extras.mesotile_tiling) by renderer object name. The loader uses
// them and does not keep them; a material reload that unsets `tiling.mode` needs them again. Only
// the glTF's JSON and buffers are read (no surfaces, no images): milliseconds next to the load.
std::map<std::string, std::optional<tiling::TilingMode>> model_hints(const std::vector<scene::SceneObjectDesc>& objects) {
  std::map<std::string, std::optional<tiling::TilingMode>> hints;
  std::map<fs::path, scene::Scene> models;
  scene::GltfOptions options;
  options.prepare_surfaces = false;
  options.load_images = false;
  for (const auto& object : objects) {
    auto it = models.find(object.gltf);
    if (it == models.end()) {
      try {
        it = models.emplace(object.gltf, scene::load_gltf(object.gltf, options)).first;
      } catch (const std::exception& e) {
        log::warn(e.what(), "; its tiling hints are unknown");  // it loaded a moment ago: changed since
        continue;
      }
    }
    for (const auto& instance : it->second.meshes) hints[object.name + "/" + instance.name] = instance.tiling_hint;
  }
  return hints;
}

// How many re-tilings run at once: parametrize() is single-threaded, and the GL thread needs a core.
std::size_t max_tiling_jobs() { return std::max(1u, std::thread::hardware_concurrency() / 2); }

}  // namespace

fs::path default_scene() { return paths::asset_dir() / "scenes" / "gallery.toml"; }

World::World() {
  library_ = toml_files_in(paths::material_dir());
  if (paths::shared_asset_dir())
    for (auto& f : toml_files_in(paths::material_dir() / "shared")) library_.push_back(std::move(f));
  for (auto& f : library_) f = canonical_or_same(f);
}

World::~World() = default;

bool World::load(const fs::path& path, const std::optional<fs::path>& material) {
  const bool first = scene_ == nullptr;
  try {
    auto next = std::make_unique<render::LoadedScene>(render::load_scene(path, material, paths::atlas_dir()));
    // The library owns the materials from here on; the renderer keeps pointing at the same objects.
    std::map<fs::path, MaterialSlot> slots;
    for (auto& [file, gpu] : next->materials) {
      MaterialSlot slot;
      slot.file = canonical_or_same(file);
      slot.file_params = gpu->params();
      slot.gpu = std::move(gpu);
      slot.version = 1;
      if (auto parsed = next->material_files.find(file); parsed != next->material_files.end()) {
        slot.config = parsed->second;
        slot.inputs.watch(material_inputs(parsed->second));
      } else {
        slot.inputs.watch({file});
      }
      slots.emplace(slot.file, std::move(slot));
    }
    next->materials.clear();
    std::vector<TilingSlot> tilings;
    const auto hints = model_hints(next->description.objects);
    for (const auto& record : next->tilings) {
      TilingSlot t;
      const scene::SceneObjectDesc* desc = description_of(next->description, record.object);
      if (desc) t.scene_mode = desc->tiling;
      if (auto h = hints.find(record.object); h != hints.end()) t.model_hint = h->second;
      t.has_uvs = !record.source.uvs.empty() && record.source.uvs.size() == record.source.vertex_count();
      t.what = (desc ? desc->gltf.string() : path.string()) + ": " + record.object;
      tilings.push_back(std::move(t));
    }
    // Running re-tilings of the old scene end first (their destructors wait); then the old
    // renderer goes, before the materials it points at.
    tiling_slots_.clear();
    scene_.reset();
    materials_ = std::move(slots);
    scene_ = std::move(next);
    tiling_slots_ = std::move(tilings);
    tiling_events_ = 0;
    scene_path_ = path;
    last_error_.clear();
    watch_shaders();
    scene_->renderer->set_shadow_caching(true);  // a walk only moves the camera (panel edits invalidate)
    log::info("game: loaded ", path.string(), ": ", scene_->renderer->object_count(), " objects, ", materials_.size(),
              " materials");
    return true;
  } catch (const std::exception& e) {
    if (first) throw;
    last_error_ = e.what();
    log::error(e.what());
    return false;
  }
}

std::optional<fs::path> World::material_of(std::size_t object) const {
  const render::GpuMaterial* m = scene_->renderer->object(object).material;
  for (const auto& [file, slot] : materials_)
    if (slot.gpu.get() == m && m) return file;
  return std::nullopt;
}

MaterialSlot& World::slot_for(const fs::path& file) {
  const fs::path key = canonical_or_same(file);
  auto it = materials_.find(key);
  if (it == materials_.end()) {
    MaterialSlot slot;
    slot.file = key;
    slot.inputs.watch({key});
    it = materials_.emplace(key, std::move(slot)).first;
  }
  return it->second;
}

void World::set_object_material(std::size_t object, const fs::path& file) {
  MaterialSlot& slot = slot_for(file);
  // Choosing the material it has already would otherwise replace the panel's tiling edits.
  if (slot.gpu && scene_->renderer->object(object).material == slot.gpu.get()) return;
  if (slot.gpu) {
    scene_->renderer->set_material(object, slot.gpu.get());
    retile_for_material(object, slot);
    return;
  }
  slot.pending_objects.push_back(object);
  if (!slot.rebake) slot.rebake = std::make_unique<MaterialRebake>(slot.file, paths::atlas_dir());
}

std::vector<fs::path> World::scene_files() const { return toml_files_in(paths::asset_dir() / "scenes"); }

bool World::busy() const {
  for (const auto& [file, slot] : materials_)
    if (slot.rebake) return true;
  for (const auto& t : tiling_slots_)
    if (t.rebuild || t.pending) return true;
  return false;
}

int World::tiling_index(std::size_t object) const {
  for (std::size_t i = 0; i < scene_->tilings.size(); ++i)
    if (scene_->tilings[i].object_index == object) return int(i);
  return -1;
}

const render::ObjectTiling* World::tiling_of(std::size_t object) const {
  const int i = tiling_index(object);
  return i < 0 ? nullptr : &scene_->tilings[std::size_t(i)];
}

const TilingSlot* World::tiling_slot(std::size_t object) const {
  const int i = tiling_index(object);
  return i < 0 ? nullptr : &tiling_slots_[std::size_t(i)];
}

TilingRequest World::tiling_request(std::size_t object) const {
  const render::ObjectTiling* record = tiling_of(object);
  MESOTILE_ASSERT(record != nullptr, "an object with a tiling record");
  return {record->mode, record->options, record->repeat};
}

TilingRequest World::tiling_target(std::size_t object) const {
  const TilingSlot* t = tiling_slot(object);
  MESOTILE_ASSERT(t != nullptr, "an object with a tiling record");
  if (t->pending) return *t->pending;
  if (t->rebuild) return t->rebuild->request();
  return tiling_request(object);
}

bool World::set_object_tiling(std::size_t object, const TilingRequest& request) {
  const int i = tiling_index(object);
  if (i < 0) return false;
  TilingSlot& t = tiling_slots_[std::size_t(i)];
  // Asking for what is on screen, or for what the running rebuild makes, costs nothing more;
  // anything else waits for poll(), which starts at most max_tiling_jobs() rebuilds at once.
  if (t.rebuild ? same_tiling(request, t.rebuild->request()) : same_tiling(request, tiling_request(object))) {
    t.pending.reset();
    return true;
  }
  t.pending = request;
  return true;
}

TilingRequest World::tiling_from_material(std::size_t index, const material::Material& config) const {
  const TilingSlot& t = tiling_slots_[index];
  return {scene::effective_tiling_mode(t.scene_mode, config.tiling.mode, t.model_hint), config.tiling.options,
          config.tiling.repeat};
}

void World::retile_for_material(std::size_t object, const MaterialSlot& slot) {
  if (!slot.config) return;
  int i = tiling_index(object);
  if (i < 0) {
    // An object loaded without a material drew its mesh as loaded (world space, its own UVs, if
    // any): that mesh is the source a tiling starts from.
    const auto& o = scene_->renderer->object(object);
    render::ObjectTiling record;
    record.object = o.name;
    record.object_index = object;
    record.source = o.mesh;
    record.mode = tiling::TilingMode::Uv;  // what it shows now: no engine-made coordinates
    record.repeat = slot.config->tiling.repeat;
    TilingSlot t;
    const scene::SceneObjectDesc* desc = description_of(scene_->description, o.name);
    if (desc) {
      t.scene_mode = desc->tiling;
      const auto hints = model_hints({*desc});
      if (auto h = hints.find(o.name); h != hints.end()) t.model_hint = h->second;
    }
    t.has_uvs = !record.source.uvs.empty() && record.source.uvs.size() == record.source.vertex_count();
    t.what = (desc ? desc->gltf.string() : scene_path_.string()) + ": " + o.name;
    scene_->tilings.push_back(std::move(record));
    tiling_slots_.push_back(std::move(t));
    i = int(scene_->tilings.size()) - 1;
  }
  set_object_tiling(object, tiling_from_material(std::size_t(i), *slot.config));
}

void World::poll_tilings() {
  std::size_t running = 0;
  for (std::size_t i = 0; i < tiling_slots_.size(); ++i) {
    if (tiling_slots_[i].rebuild && tiling_slots_[i].rebuild->done()) finish_tiling(i);
    if (tiling_slots_[i].rebuild) ++running;
  }
  for (std::size_t i = 0; i < tiling_slots_.size() && running < max_tiling_jobs(); ++i) {
    TilingSlot& t = tiling_slots_[i];
    if (t.rebuild || !t.pending) continue;
    const render::ObjectTiling& record = scene_->tilings[i];
    log::info("tiling: ", record.object, ": rebuilding the tile coordinates in the background (",
              tiling::tiling_mode_name(t.pending->mode), ", tile size ", t.pending->options.tile_size, " m, symmetry ",
              t.pending->options.symmetry, ", ", tiling::alignment_name(t.pending->options.align), ")");
    t.rebuild = std::make_unique<TilingRebuild>(record.source, *t.pending, t.what, paths::atlas_dir());
    t.pending.reset();
    ++running;
  }
}

void World::finish_tiling(std::size_t index) {
  TilingSlot& t = tiling_slots_[index];
  render::ObjectTiling& record = scene_->tilings[index];
  TilingRebuild& job = *t.rebuild;
  ++tiling_events_;
  if (job.failed()) {
    t.error = job.error();
    log::error("tiling: ", job.error(), " (keeping the last good coordinates)");
  } else {
    const TilingRequest& request = job.request();
    char took[32];
    std::snprintf(took, sizeof took, "%.2f s", job.seconds());
    scene_->renderer->set_mesh(record.object_index, job.take_mesh(), job.cones(), record.source);
    record.mode = request.mode;
    record.options = request.options;
    record.repeat = request.repeat;
    record.stats = request.mode == tiling::TilingMode::Auto ? job.stats() : tiling::TilingStats{};
    record.cones = request.mode == tiling::TilingMode::Auto ? job.cones().size() : 0;
    record.refine_levels = request.mode == tiling::TilingMode::Auto ? job.refine_levels() : 0;
    t.error.clear();
    ++t.version;
    if (request.mode == tiling::TilingMode::Auto)
      log::info("tiling: ", record.object, ": tile size ", request.options.tile_size, " m, symmetry ", request.options.symmetry,
                ", ", tiling::alignment_name(request.options.align), ": ", record.cones, " cones, ",
                record.stats.defect_edges, " defect edges, ", int(std::lround(100.0 * record.stats.scale_within_20)),
                "% of the area within 20% of the tile size, swapped in after ", took);
    else
      log::info("tiling: ", record.object, ": the model's own UVs, swapped in after ", took);
  }
  t.rebuild.reset();
}

void World::finish_rebake(MaterialSlot& slot) {
  const MaterialRebake& job = *slot.rebake;
  ++reload_events_;
  if (!job.material()) {
    slot.error = job.error();
    log::error("hot reload: ", job.error(), slot.gpu ? " (keeping the last good version)" : "");
  } else {
    try {
      auto gpu = render::GpuMaterial::load(*job.material(), paths::atlas_dir());
      const render::GpuMaterial* old = slot.gpu.get();
      // Tiling keys (they never change the bake): when the file's differ from what it said
      // before, every object using it is re-tiled with the new ones (as a file reload replaces
      // the panel's live parameter edits, it replaces the panel's tiling edits).
      const auto& now = job.material()->tiling;
      const bool tiling_changed = slot.config && (slot.config->tiling.mode != now.mode || slot.config->tiling.repeat != now.repeat ||
                                                  !same_tiling({tiling::TilingMode::Auto, slot.config->tiling.options, 0.0},
                                                               {tiling::TilingMode::Auto, now.options, 0.0}));
      std::vector<std::size_t> retile;
      for (std::size_t i = 0; i < scene_->renderer->object_count(); ++i)
        if (old && scene_->renderer->object(i).material == old) {
          scene_->renderer->set_material(i, gpu.get());
          if (tiling_changed) retile.push_back(i);
        }
      for (std::size_t i : slot.pending_objects)
        if (i < scene_->renderer->object_count()) {
          scene_->renderer->set_material(i, gpu.get());
          retile.push_back(i);  // newly bound: its tiling follows this material's keys
        }
      slot.pending_objects.clear();
      slot.file_params = gpu->params();
      slot.gpu = std::move(gpu);
      slot.config = *job.material();
      for (std::size_t i : retile) retile_for_material(i, slot);
      if (tiling_changed && !retile.empty())
        log::info("hot reload: ", slot.file.string(), ": the tiling keys changed, re-tiling ", retile.size(), " object(s)");
      slot.inputs.watch(material_inputs(*job.material()));
      slot.error.clear();
      ++slot.version;
      log::info("hot reload: ", slot.file.string(), job.cache_hit() ? " (cached atlas)" : " (rebaked)", ", version ",
                slot.version);
    } catch (const std::exception& e) {
      slot.error = e.what();
      log::error("hot reload: ", e.what(), slot.gpu ? " (keeping the last good version)" : "");
    }
  }
  slot.rebake.reset();
}

void World::poll() {
  for (auto& [file, slot] : materials_) {
    if (slot.rebake) {
      if (slot.rebake->done()) finish_rebake(slot);
      continue;
    }
    if (slot.inputs.changed()) {
      log::info("hot reload: ", file.string(), " changed, rebaking in the background");
      slot.rebake = std::make_unique<MaterialRebake>(file, paths::atlas_dir());
    }
  }
  poll_tilings();  // after the rebakes, so that a reload's re-tilings start in the same poll
  if (shader_files_.changed()) {
    shader_errors_.clear();
    auto& surfaces = scene_->renderer->surfaces();
    if (!surfaces.reload_shaders()) {
      using render::SurfaceMode;
      using Pass = render::SurfaceRenderer::Pass;
      for (SurfaceMode m : {SurfaceMode::Normal, SurfaceMode::Pom, SurfaceMode::Vdm, SurfaceMode::VdmCompressed, SurfaceMode::Reference})
        for (Pass p : {Pass::Color, Pass::Shadow})
          for (bool table_only : {false, true}) {  // vdm's colour pass has a program for refine_steps 0
            const std::string& e = surfaces.program(m, p, table_only).last_error();
            if (!e.empty() && std::find(shader_errors_.begin(), shader_errors_.end(), e) == shader_errors_.end())
              shader_errors_.push_back(e);
          }
      for (const auto& e : shader_errors_) log::error("shader reload: ", e, " (keeping the last good program)");
    } else {
      log::info("shader reload: all programs rebuilt");
    }
    scene_->renderer->invalidate_shadows();  // the casters' programs may have changed
    ++reload_events_;
    watch_shaders();  // an edit may have added an #include
  }
}

void World::watch_shaders() {
  std::vector<fs::path> files;
  auto& surfaces = scene_->renderer->surfaces();
  using render::SurfaceMode;
  using Pass = render::SurfaceRenderer::Pass;
  for (SurfaceMode m : {SurfaceMode::Normal, SurfaceMode::Pom, SurfaceMode::Vdm, SurfaceMode::VdmCompressed, SurfaceMode::Reference})
    for (Pass p : {Pass::Color, Pass::Shadow})
      for (const auto& f : surfaces.program(m, p).source_files())
        if (std::find(files.begin(), files.end(), f) == files.end()) files.push_back(f);
  shader_files_.watch(std::move(files));
}

void World::render(const scene::Camera& camera, const scene::DirectionalLight& light, const render::RenderMode& mode,
                   int width, int height, int msaa) {
  width = std::max(width, 1);
  height = std::max(height, 1);
  if (!framebuffer_ || framebuffer_desc_.width != width || framebuffer_desc_.height != height ||
      framebuffer_desc_.samples != msaa) {
    framebuffer_desc_ = {width, height, msaa};
    framebuffer_ = std::make_unique<render::Framebuffer>(framebuffer_desc_);
  }
  framebuffer_->bind();
  scene_->renderer->render(camera, light, width, height, mode);
  framebuffer_->resolve();
}

Image World::read_frame() const {
  MESOTILE_ASSERT(framebuffer_ != nullptr, "render a frame before reading it");
  return framebuffer_->read_color();
}

}  // namespace mesotile::game
