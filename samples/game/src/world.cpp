#include "world.h"

#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/core/paths.h>
#include <mesotile/material/material.h>

#include <algorithm>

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
      try {
        slot.inputs.watch(material_inputs(material::load_material(file)));
      } catch (const std::exception&) {
        slot.inputs.watch({file});
      }
      slots.emplace(slot.file, std::move(slot));
    }
    next->materials.clear();
    // The old renderer goes before the materials it points at.
    scene_.reset();
    materials_ = std::move(slots);
    scene_ = std::move(next);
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
  if (slot.gpu) {
    scene_->renderer->set_material(object, slot.gpu.get());
    return;
  }
  slot.pending_objects.push_back(object);
  if (!slot.rebake) slot.rebake = std::make_unique<MaterialRebake>(slot.file, paths::atlas_dir());
}

std::vector<fs::path> World::scene_files() const { return toml_files_in(paths::asset_dir() / "scenes"); }

bool World::busy() const {
  for (const auto& [file, slot] : materials_)
    if (slot.rebake) return true;
  return false;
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
      for (std::size_t i = 0; i < scene_->renderer->object_count(); ++i)
        if (old && scene_->renderer->object(i).material == old) scene_->renderer->set_material(i, gpu.get());
      for (std::size_t i : slot.pending_objects)
        if (i < scene_->renderer->object_count()) scene_->renderer->set_material(i, gpu.get());
      slot.pending_objects.clear();
      slot.file_params = gpu->params();
      slot.gpu = std::move(gpu);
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
  if (shader_files_.changed()) {
    shader_errors_.clear();
    auto& surfaces = scene_->renderer->surfaces();
    if (!surfaces.reload_shaders()) {
      using render::SurfaceMode;
      using Pass = render::SurfaceRenderer::Pass;
      for (SurfaceMode m : {SurfaceMode::Normal, SurfaceMode::Pom, SurfaceMode::Vdm, SurfaceMode::VdmCompressed, SurfaceMode::Reference})
        for (Pass p : {Pass::Color, Pass::Shadow}) {
          const std::string& e = surfaces.program(m, p).last_error();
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
