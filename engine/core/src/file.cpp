#include <mesotile/core/error.h>
#include <mesotile/core/file.h>

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace mesotile {
namespace {

std::vector<std::uint8_t> read_bytes(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(ErrorId::FileNotFound, path.string(), "file does not exist", "an existing file");
  if (fs::is_directory(path, ec))
    throw Error(ErrorId::FileUnreadable, path.string(), "is a directory", "a regular file");
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) throw Error(ErrorId::FileUnreadable, path.string(), std::string("cannot open: ") + std::strerror(errno));
  std::vector<std::uint8_t> bytes;
  std::uint8_t buffer[1 << 16];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0) bytes.insert(bytes.end(), buffer, buffer + n);
  const bool failed = std::ferror(file);
  std::fclose(file);
  if (failed) throw Error(ErrorId::FileUnreadable, path.string(), "read error");
  return bytes;
}

// Flushes a file (or a folder's entries) to disk; best effort (some file systems refuse it for
// folders, which changes nothing for the atomicity of the rename).
void sync_path(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

std::string read_text_file(const fs::path& path) {
  auto bytes = read_bytes(path);
  return std::string(bytes.begin(), bytes.end());
}

std::vector<std::uint8_t> read_binary_file(const fs::path& path) { return read_bytes(path); }

fs::path temporary_path_for(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  // A stream rather than string operator+: g++ 12 reports a false -Wrestrict on the latter.
  std::ostringstream name;
  name << '.' << path.stem().string() << ".tmp-" << ::getpid() << '-' << counter++ << path.extension().string();
  fs::path temp = path;
  temp.replace_filename(name.str());
  return temp;
}

void write_file_atomic_with(const fs::path& path, const std::function<void(const fs::path& temp)>& write) {
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) throw Error(ErrorId::FileWriteFailed, path.string(), "cannot create folder: " + ec.message());
  }
  const fs::path temp = temporary_path_for(path);
  try {
    write(temp);
  } catch (...) {
    fs::remove(temp, ec);
    throw;
  }
  // The data reaches the disk before the rename makes it the file: after a power loss the name
  // holds the old content or the new, never a renamed but empty file. (write_file_atomic has
  // already synced; writers given only a name, OpenImageIO, have not.)
  sync_path(temp);
  fs::rename(temp, path, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw Error(ErrorId::FileWriteFailed, path.string(), "cannot rename temporary file into place: " + ec.message());
  }
  sync_path(path.has_parent_path() ? path.parent_path() : fs::path("."));
}

void write_file_atomic(const fs::path& path, std::span<const std::uint8_t> bytes) {
  write_file_atomic_with(path, [&](const fs::path& temp) {
    std::FILE* file = std::fopen(temp.c_str(), "wb");
    if (!file) throw Error(ErrorId::FileWriteFailed, path.string(), std::string("cannot create: ") + std::strerror(errno));
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size() && std::fflush(file) == 0 &&
                    ::fsync(::fileno(file)) == 0;
    const int saved = errno;
    std::fclose(file);
    if (!ok) throw Error(ErrorId::FileWriteFailed, path.string(), std::string("write failed: ") + std::strerror(saved));
  });
}

void write_file_atomic(const fs::path& path, std::string_view text) {
  write_file_atomic(path, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

}  // namespace mesotile
