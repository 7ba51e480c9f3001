// What every fuzz target shares: the loaders take paths, so an input is written to a file in a
// folder of this process (tmpfs when there is one); logging is silenced (loaders warn a lot on
// garbage). A target catches mesotile::Error, the loaders' way of refusing bad input; anything
// else (another exception, a sanitizer report, a crash, an allocation over libFuzzer's limit)
// is a finding.
#pragma once

#include <mesotile/core/error.h>
#include <mesotile/core/log.h>

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace mesotile::fuzz {

inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    const std::filesystem::path base = std::filesystem::is_directory("/dev/shm", ec) ? std::filesystem::path("/dev/shm")
                                                                                     : std::filesystem::temp_directory_path();
    std::filesystem::path d = base / ("mesotile-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(scratch_dir(), ignored);
    });
    return d;
  }();
  return dir;
}

inline void quiet() {
  static const bool once = [] {
    log::set_sink([](log::Level, std::string_view) {});
    return true;
  }();
  (void)once;
}

// Writes the input to `name` in the scratch folder and returns its path.
inline std::filesystem::path write_input(const std::uint8_t* data, std::size_t size, const std::string& name) {
  quiet();
  const std::filesystem::path path = scratch_dir() / name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

}  // namespace mesotile::fuzz
