#include "hot_reload.h"

#include <mesotile/core/error.h>
#include <mesotile/geometry/surface.h>
#include <mesotile/material/bake_material.h>

#include <algorithm>

namespace mesotile::game {

FileStamps::Stamp FileStamps::stamp_of(const fs::path& file) {
  std::error_code ec;
  Stamp s;
  s.time = fs::last_write_time(file, ec);
  if (ec) return {};
  s.size = fs::file_size(file, ec);
  s.exists = !ec;
  return s;
}

void FileStamps::watch(std::vector<fs::path> files) {
  files_ = std::move(files);
  stamps_.clear();
  for (const auto& f : files_) stamps_.push_back(stamp_of(f));
}

bool FileStamps::changed() {
  bool any = false;
  for (std::size_t i = 0; i < files_.size(); ++i) {
    const Stamp now = stamp_of(files_[i]);
    if (!(now == stamps_[i])) {
      stamps_[i] = now;
      any = true;
    }
  }
  return any;
}

std::vector<fs::path> material_inputs(const material::Material& material) {
  std::vector<fs::path> files{material.file, material.mesostructure.height_map};
  if (material.textures.albedo) files.push_back(*material.textures.albedo);
  if (material.textures.normal_map) files.push_back(*material.textures.normal_map);
  return files;
}

MaterialRebake::MaterialRebake(fs::path file, fs::path atlas_dir) : file_(std::move(file)), atlas_dir_(std::move(atlas_dir)) {
  thread_ = std::thread([this] {
    try {
      material::Material m = material::load_material(file_);
      material::BakeRequest request;
      request.out_dir = atlas_dir_;
      request.threads = 0;
      request.cancel = &cancel_;
      request.progress = [this](const vdm::BakeProgress& p) {
        if (p.rays_total > 0) progress_ = float(double(p.rays_done) / double(p.rays_total));
      };
      const material::BakeOutcome outcome = material::bake_material(m, request);
      cache_hit_ = outcome.cache_hit;
      material_ = std::move(m);
    } catch (const std::exception& e) {
      error_ = e.what();
    }
    progress_ = 1.0f;
    done_ = true;
  });
}

MaterialRebake::~MaterialRebake() {
  cancel_ = true;
  if (thread_.joinable()) thread_.join();
}

bool same_tiling(const TilingRequest& a, const TilingRequest& b) {
  if (a.mode != b.mode) return false;
  if (a.mode == tiling::TilingMode::Uv) return true;  // the source as loaded, whatever the options
  // Every option the coordinates depend on (the panel's hard-edges and refine choices too).
  const tiling::TilingOptions &x = a.options, &y = b.options;
  return a.repeat == b.repeat && x.tile_size == y.tile_size && x.symmetry == y.symmetry && x.align == y.align && x.up == y.up &&
         x.cone_smoothing == y.cone_smoothing && x.cone_merge == y.cone_merge && x.hard_edges == y.hard_edges && x.refine == y.refine;
}

TilingRebuild::TilingRebuild(geometry::TriangleMesh source, TilingRequest request, std::string what, fs::path cache_dir)
    : source_(std::move(source)),
      request_(std::move(request)),
      what_(std::move(what)),
      cache_dir_(std::move(cache_dir)),
      start_(std::chrono::steady_clock::now()) {
  // The thread owns copies of everything it reads, so the GL thread may replace the scene's
  // records (or the scene) while it runs; only the destructor waits for it.
  thread_ = std::thread([this] {
    try {
      if (request_.mode == tiling::TilingMode::Auto) {
        tiling::TiledMesh tiled = tiling::tile_cached(source_, request_.options, request_.repeat, what_, cache_dir_);
        mesh_ = std::move(tiled.mesh);
        for (const tiling::Cone& c : tiled.tiling.cones) cones_.push_back(c.position);
        stats_ = tiled.tiling.stats;
        refine_levels_ = tiled.tiling.options.refine;
      } else {
        // The loader's check for uv mode (Box.glb has no UVs): refused here, the old mesh stays.
        geometry::require_vdm_attributes(source_, what_);
        mesh_ = source_;
      }
    } catch (const std::exception& e) {
      error_ = e.what();
      if (error_.empty()) error_ = what_ + ": the tiling failed";  // failed() keys on a non-empty text
    }
    done_ = true;
  });
}

TilingRebuild::~TilingRebuild() {
  if (thread_.joinable()) thread_.join();
}

double TilingRebuild::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

}  // namespace mesotile::game
