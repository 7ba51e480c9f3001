// File helpers. Everything the engine writes goes through write_file_atomic or
// AtomicFile: the data goes to a temporary file beside the target, is flushed, then renamed over
// the target, so a crash or Ctrl-C never leaves a half-written file and never loses the old one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mesotile {

namespace fs = std::filesystem;

// Reads a whole file. Throws Error (FileNotFound, FileUnreadable) naming the path.
std::string read_text_file(const fs::path& path);
std::vector<std::uint8_t> read_binary_file(const fs::path& path);

// Writes bytes to `path` atomically. Creates missing parent folders. Throws Error(FileWriteFailed).
void write_file_atomic(const fs::path& path, std::span<const std::uint8_t> bytes);
void write_file_atomic(const fs::path& path, std::string_view text);

// For writers that want a file name (OpenImageIO picks the format from the extension):
// `write(temp)` writes the temporary file, which keeps the target's extension; on success it is
// renamed over `path`, on any exception it is removed and the exception propagates.
void write_file_atomic_with(const fs::path& path, const std::function<void(const fs::path& temp)>& write);

// The temporary name used for `path`: same folder, same extension, unique per process and call.
fs::path temporary_path_for(const fs::path& path);

}  // namespace mesotile
