#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/image/image.h>
#include <mesotile/material/bake_material.h>
#include <mesotile/vdm/atlas_file.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <thread>

namespace mesotile::material {
namespace {

template <typename... Args>
std::string cat(const Args&... args) {
  std::ostringstream out;  // not string operator+: g++ 12 reports a false -Wrestrict on chains of it
  (out << ... << args);
  return out.str();
}

// One bake of a material at a time across processes (two `mesotile-bake` runs, a build and the
// game's hot reload): an advisory flock on <out_dir>/.locks/<name>.vdm.lock, held for the whole
// bake (in a folder of its own, so that the output folder holds only outputs).
// The kernel releases it when the holder ends, however it ends (kill -9 included), so a stale
// lock file never blocks anyone. The second process waits, then finds the first one's atlas in
// the cache. Without a lock (a folder we cannot write), the bake goes on: every output is still
// written atomically, so concurrent bakes still end with one complete file.
class BakeLock {
 public:
  BakeLock(const fs::path& path, const std::atomic<bool>* cancel, const std::string& source) {
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      log::debug(path.string(), ": cannot create the bake lock (", std::strerror(errno), "); baking without it");
      return;
    }
    while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      if (errno != EWOULDBLOCK && errno != EINTR) {
        log::debug(path.string(), ": flock failed (", std::strerror(errno), "); baking without it");
        return;
      }
      if (!waited_) log::info(source, ": another process is baking this material; waiting for it");
      waited_ = true;
      if (cancel && cancel->load()) {
        ::close(fd_);
        fd_ = -1;
        throw Error(ErrorId::Cancelled, source, "bake cancelled while waiting for another bake of the same material");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ~BakeLock() {
    if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
  }
  BakeLock(const BakeLock&) = delete;
  BakeLock& operator=(const BakeLock&) = delete;
  bool waited() const { return waited_; }

 private:
  int fd_ = -1;
  bool waited_ = false;
};

// Temporary files (core's temporary_path_for: ".<stem>.tmp-<pid>-<n><ext>") of this material's
// outputs left by a process that no longer exists (killed during its write). Called under the lock.
void remove_stale_temporaries(const fs::path& out_dir, const std::string& name) {
  std::error_code ec;
  for (const auto& stem : {name, cat(name, ".preview"), cat(name, ".normal")}) {
    const std::string prefix = cat('.', stem, ".tmp-");
    for (fs::directory_iterator it(out_dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string file = it->path().filename().string();
      if (file.rfind(prefix, 0) != 0) continue;
      const long pid = std::strtol(file.c_str() + prefix.size(), nullptr, 10);
      if (pid > 0 && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH) {
        std::error_code ignored;
        fs::remove(it->path(), ignored);
        log::debug(it->path().string(), ": removed the temporary file of an interrupted bake");
      }
    }
  }
}

}  // namespace

fs::path atlas_path(const Material& m, const fs::path& out_dir) { return out_dir / (m.name + ".vdm"); }

BakeOutcome bake_material(const Material& m, const BakeRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  auto seconds_since = [](auto t0) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  BakeOutcome out;
  out.name = m.name;
  out.atlas = atlas_path(m, request.out_dir);
  out.preview = request.out_dir / (m.name + ".preview.png");
  if (!m.textures.normal_map) out.normal_map = request.out_dir / (m.name + ".normal.png");

  const vdm::HeightField field = vdm::load_height_field(m.mesostructure.height_map, m.mesostructure.height);
  const vdm::BakeParameters& params = m.bake.parameters;
  out.dims = vdm::table_dimensions(params, field.width(), field.height());
  out.rays = vdm::bake_ray_count(out.dims);
  out.memory_bytes = vdm::bake_memory_bytes(out.dims, params.compression_rank);
  out.cache_key = vdm::bake_cache_key(field, params);
  const int preview_slice = vdm::curvature_zero_index(out.dims.n_c);

  std::error_code ec;
  // The cache, checked before the lock (a cache hit in a read-only folder needs no lock) and
  // again under it (another process may have just baked the same material).
  auto cached = [&]() -> bool {
    if (request.force || !fs::exists(out.atlas, ec)) {
      out.reason = request.force ? "forced" : "no atlas yet";
      return false;
    }
    const auto key = vdm::peek_atlas_cache_key(out.atlas);
    if (!key || *key != out.cache_key) {
      out.reason = key ? "inputs changed" : "cached atlas unreadable";
      return false;
    }
    try {
      const vdm::AtlasFile atlas = vdm::read_atlas_file(out.atlas);  // every checksum verified
      out.cache_hit = true;
      out.reason = "up to date";
      if (atlas.compressed) out.compression = vdm::measure_compression(atlas.table, *atlas.compressed);
      if (!fs::exists(out.preview, ec)) vdm::write_atlas_preview(out.preview, atlas.table, preview_slice);
      if (!out.normal_map.empty() && !fs::exists(out.normal_map, ec))
        write_png8(out.normal_map, vdm::normal_map_from_height(field, params.depth));
      out.total_seconds = seconds_since(start);
      return true;
    } catch (const Error& e) {
      log::warn(out.atlas.string(), ": cached atlas unusable, rebaking: ", e.what());
      out.reason = "cached atlas corrupt";
      return false;
    }
  };
  if (cached()) return out;
  const BakeLock lock(request.out_dir / ".locks" / cat(m.name, ".vdm.lock"), request.cancel, m.file.string());
  if (lock.waited() && !request.force && cached()) return out;
  remove_stale_temporaries(request.out_dir, m.name);

  // Refused here, before the table is allocated, naming the material file.
  vdm::check_memory_budget(out.dims, params.compression_rank, m.bake.memory_budget_mb << 20, m.file.string());
  vdm::BakeOptions options;
  options.threads = request.threads;
  options.memory_budget_bytes = m.bake.memory_budget_mb << 20;
  options.progress = request.progress;
  options.cancel = request.cancel;
  const auto bake_start = std::chrono::steady_clock::now();
  const vdm::ViewDependentTable table = vdm::bake_table(field, params, options);
  out.bake_seconds = seconds_since(bake_start);

  std::optional<vdm::CompressedTable> compressed;
  if (params.compression_rank > 0) {
    compressed = vdm::compress_table(table, params.compression_rank);
    out.compression = vdm::measure_compression(table, *compressed);
  }
  if (request.cancel && request.cancel->load()) throw Error(ErrorId::Cancelled, m.file.string(), "bake cancelled");
  // Derived outputs first, the atlas last: a present atlas means a complete bake.
  vdm::write_atlas_preview(out.preview, table, preview_slice);
  if (!out.normal_map.empty()) write_png8(out.normal_map, vdm::normal_map_from_height(field, params.depth));
  vdm::write_atlas_file(out.atlas, m.name, out.cache_key, table, compressed ? &*compressed : nullptr);
  out.total_seconds = seconds_since(start);
  return out;
}

}  // namespace mesotile::material
