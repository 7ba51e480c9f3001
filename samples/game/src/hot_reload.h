// Hot reload for the game (DESIGN: "editing a file in materials/ rebakes it in the background and
// swaps it in when ready; any error keeps the last good version and shows file and line").
//
// FileStamps notices edits by polling modification times and sizes (portable, no inotify; the
// game polls a few times a second, which costs microseconds). MaterialRebake runs
// load_material + bake_material on a worker thread: both are CPU-only and thread-safe, so the GL
// thread keeps drawing the last good version and only uploads (GpuMaterial::load, a cache hit)
// once the bake is done.
#pragma once

#include <mesotile/core/file.h>
#include <mesotile/material/material.h>

#include <atomic>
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

}  // namespace mesotile::game
