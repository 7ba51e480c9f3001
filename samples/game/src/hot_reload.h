// Hot reload for the game (DESIGN: "editing a file in materials/ rebakes it in the background and
// swaps it in when ready; any error keeps the last good version and shows file and line").
//
// FileStamps notices edits by polling modification times and sizes (portable, no inotify; the
// game polls a few times a second, which costs microseconds). MaterialRebake runs
// load_material + bake_material on a worker thread: both are CPU-only and thread-safe, so the GL
// thread keeps drawing the last good version and only uploads (GpuMaterial::load, a cache hit)
// once the bake is done. TilingRebuild does the same for an object's tile coordinates
// (tiling::parametrize_cached + tiling::apply, CPU only); the GL thread swaps the finished mesh in
// (SceneRenderer::set_mesh).
#pragma once

#include <mesotile/core/file.h>
#include <mesotile/geometry/mesh.h>
#include <mesotile/material/material.h>
#include <mesotile/tiling/tiling.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace mesotile::game {

class FileStamps {
 public:
  FileStamps() = default;
  explicit FileStamps(std::vector<fs::path> files) { watch(std::move(files)); }
  void watch(std::vector<fs::path> files);
  const std::vector<fs::path>& files() const { return files_; }
  // True once after any watched file changed (or appeared or vanished) since the last call.
  bool changed();

 private:
  struct Stamp {
    bool exists = false;
    fs::file_time_type time{};
    std::uintmax_t size = 0;
    bool operator==(const Stamp&) const = default;
  };
  static Stamp stamp_of(const fs::path& file);
  std::vector<fs::path> files_;
  std::vector<Stamp> stamps_;
};

// The files a material depends on: the material file and the images it names.
std::vector<fs::path> material_inputs(const material::Material& material);

// One background load-and-bake of a material file. The result is read on the GL thread once
// done() is true.
class MaterialRebake {
 public:
  MaterialRebake(fs::path file, fs::path atlas_dir);
  ~MaterialRebake();  // cancels and joins
  MaterialRebake(const MaterialRebake&) = delete;
  MaterialRebake& operator=(const MaterialRebake&) = delete;

  const fs::path& file() const { return file_; }
  bool done() const { return done_.load(); }
  float progress() const { return progress_.load(); }  // 0..1 of the rays
  // After done(): the parsed material (baked into the cache), or the error text ("FILE:LINE: ...").
  const std::optional<material::Material>& material() const { return material_; }
  const std::string& error() const { return error_; }
  bool cache_hit() const { return cache_hit_; }

 private:
  fs::path file_, atlas_dir_;
  std::atomic<bool> done_{false}, cancel_{false};
  std::atomic<float> progress_{0.0f};
  std::optional<material::Material> material_;
  std::string error_;
  bool cache_hit_ = false;
  std::thread thread_;
};

// What an object's tile coordinates are built with: the mode, the auto mode's options (the
// material's tiling keys or the panel's edits) and the material's `repeat` (uv = t / repeat, so
// that the shader's repeat gives back t).
struct TilingRequest {
  tiling::TilingMode mode = tiling::TilingMode::Auto;
  tiling::TilingOptions options;
  double repeat = 1.0;
};
// Equal requests build equal meshes (`repeat` matters in auto mode only; `options` too).
bool same_tiling(const TilingRequest& a, const TilingRequest& b);

// One background rebuild of an object's mesh from its source (the world-space mesh as loaded,
// with the model's own UVs): auto mode parametrizes it (through the tiling cache) and applies the
// coordinates; uv mode takes the source as it is, after checking it has the UVs a VDM material
// needs. The result is read on the GL thread once done() is true.
class TilingRebuild {
 public:
  TilingRebuild(geometry::TriangleMesh source, TilingRequest request, std::string what, fs::path cache_dir);
  // Joins: parametrize() has no cancel, and it is bounded (about 2 s for 100k triangles).
  ~TilingRebuild();
  TilingRebuild(const TilingRebuild&) = delete;
  TilingRebuild& operator=(const TilingRebuild&) = delete;

  const TilingRequest& request() const { return request_; }
  bool done() const { return done_.load(); }
  double seconds() const;  // since the start, for the panel's indicator
  // After done(): the new mesh and its cones (world positions) and stats, or the error text
  // ("FILE: error[id]: ..."). take_mesh() moves the mesh out.
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  geometry::TriangleMesh take_mesh() { return std::move(mesh_); }
  const std::vector<glm::vec3>& cones() const { return cones_; }
  const tiling::TilingStats& stats() const { return stats_; }
  int refine_levels() const { return refine_levels_; }  // made (chosen, with refine auto)

 private:
  geometry::TriangleMesh source_;
  TilingRequest request_;
  std::string what_;
  fs::path cache_dir_;
  std::chrono::steady_clock::time_point start_;
  std::atomic<bool> done_{false};
  geometry::TriangleMesh mesh_;
  std::vector<glm::vec3> cones_;
  tiling::TilingStats stats_;
  int refine_levels_ = 0;
  std::string error_;
  std::thread thread_;
};

}  // namespace mesotile::game
