// Logging with levels. One sink (stderr by default); tests and the game's panel can replace it.
// The threshold comes from MESOTILE_LOG=debug|info|warn|error (default info).
#pragma once

#include <functional>
#include <sstream>
#include <string>
#include <string_view>

namespace mesotile::log {

enum class Level { Debug = 0, Info = 1, Warn = 2, Error = 3 };

const char* level_name(Level level);
Level threshold();
void set_threshold(Level level);

using Sink = std::function<void(Level, std::string_view message)>;
// Replaces the sink; returns the previous one. An empty sink restores stderr.
Sink set_sink(Sink sink);

void write(Level level, std::string_view message);

template <typename... Args>
void emit(Level level, const Args&... args) {
  if (level < threshold()) return;
  std::ostringstream out;
  (out << ... << args);
  write(level, out.str());
}

template <typename... Args> void debug(const Args&... args) { emit(Level::Debug, args...); }
template <typename... Args> void info(const Args&... args) { emit(Level::Info, args...); }
template <typename... Args> void warn(const Args&... args) { emit(Level::Warn, args...); }
template <typename... Args> void error(const Args&... args) { emit(Level::Error, args...); }

// Collects messages for the lifetime of the object (for tests), then restores the previous sink.
class Capture {
 public:
  Capture();
  ~Capture();
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;
  const std::string& text() const { return text_; }
  bool contains(std::string_view needle) const { return text_.find(needle) != std::string::npos; }

 private:
  Sink previous_;
  Level previous_threshold_;
  std::string text_;
};

}  // namespace mesotile::log
