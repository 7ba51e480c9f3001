#include <mesotile/core/error.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace mesotile {

const char* error_id_name(ErrorId id) {
  switch (id) {
#define MESOTILE_ERROR_CASE(ident, name) \
  case ErrorId::ident:                   \
    return name;
    MESOTILE_ERROR_IDS(MESOTILE_ERROR_CASE)
#undef MESOTILE_ERROR_CASE
  }
  return "unknown";
}

static std::string format_error(ErrorId id, const std::string& file, int line, const std::string& message,
                                const std::string& expected) {
  // A stream rather than string operator+: g++ 12 reports a false -Wrestrict on the latter.
  std::ostringstream out;
  if (!file.empty()) {
    out << file;
    if (line > 0) out << ':' << line;
    out << ": ";
  }
  out << "error[" << error_id_name(id) << "]: " << message;
  if (!expected.empty()) out << " (expected: " << expected << ')';
  return out.str();
}

Error::Error(ErrorId id, std::string file, int line, std::string message, std::string expected)
    : std::runtime_error(format_error(id, file, line, message, expected)),
      id_(id),
      file_(std::move(file)),
      line_(line),
      message_(std::move(message)),
      expected_(std::move(expected)) {}

void assertion_failed(const char* condition, const char* message, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: mesotile bug: assertion '%s' failed: %s\n", file, line, condition, message);
  std::fflush(stderr);
  std::abort();
}

}  // namespace mesotile
