#include <mesotile/core/log.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace mesotile::log {
namespace {

Level threshold_from_environment() {
  const char* value = std::getenv("MESOTILE_LOG");
  if (!value) return Level::Info;
  if (!std::strcmp(value, "debug")) return Level::Debug;
  if (!std::strcmp(value, "warn")) return Level::Warn;
  if (!std::strcmp(value, "error")) return Level::Error;
  return Level::Info;
}

std::atomic<Level>& threshold_storage() {
  static std::atomic<Level> level{threshold_from_environment()};
  return level;
}

std::mutex& sink_mutex() {
  static std::mutex m;
  return m;
}

Sink& sink_storage() {
  static Sink sink;
  return sink;
}

}  // namespace

const char* level_name(Level level) {
  switch (level) {
    case Level::Debug: return "debug";
    case Level::Info: return "info";
    case Level::Warn: return "warning";
    case Level::Error: return "error";
  }
  return "?";
}

Level threshold() { return threshold_storage().load(std::memory_order_relaxed); }
void set_threshold(Level level) { threshold_storage().store(level); }

Sink set_sink(Sink sink) {
  std::lock_guard lock(sink_mutex());
  Sink previous = std::move(sink_storage());
  sink_storage() = std::move(sink);
  return previous;
}

void write(Level level, std::string_view message) {
  std::lock_guard lock(sink_mutex());
  if (sink_storage()) {
    sink_storage()(level, message);
    return;
  }
  std::fprintf(stderr, "mesotile %s: %.*s\n", level_name(level), static_cast<int>(message.size()), message.data());
}

Capture::Capture() : previous_threshold_(threshold()) {
  set_threshold(Level::Debug);
  previous_ = set_sink([this](Level level, std::string_view message) {
    text_ += level_name(level);
    text_ += ": ";
    text_ += message;
    text_ += '\n';
  });
}

Capture::~Capture() {
  set_sink(std::move(previous_));
  set_threshold(previous_threshold_);
}

}  // namespace mesotile::log
