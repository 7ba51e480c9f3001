// The error policy of mesotile, in one place.
//
// * A bug (a broken invariant, a contract the caller violated) is an assertion:
//   MESOTILE_ASSERT(cond, message) prints the condition, the message, file and line, and aborts.
//   Assertions stay on in Release builds: they guard cheap invariants, never hot loops.
// * Bad input (a missing file, a malformed config, a shader that does not compile, a GL context
//   that cannot be made) is a mesotile::Error exception. It carries a stable ErrorId (tests assert
//   on the id, never on message text), the file, the line where known, what was found and what was
//   expected. Callers that can recover (hot reload) catch it and keep the last good state.
#pragma once

#include <stdexcept>
#include <string>

namespace mesotile {

// X-macro: identifier, stable name printed in messages and documented in docs/ERRORS.md.
// One list per area, so that each module's ids stay together.
#define MESOTILE_ERROR_IDS_CORE(X)                   \
  X(FileNotFound, "file-not-found")                  \
  X(FileUnreadable, "file-unreadable")               \
  X(FileWriteFailed, "file-write-failed")            \
  X(ParseError, "parse-error")                       \
  X(InvalidValue, "invalid-value")                   \
  X(UnsupportedFormat, "unsupported-format")         \
  X(CommandLine, "command-line")                     \
  X(Cancelled, "cancelled")

#define MESOTILE_ERROR_IDS_IMAGE(X)                  \
  X(ImageRead, "image-read")                         \
  X(ImageWrite, "image-write")                       \
  X(ImageMismatch, "image-mismatch")

// engine/geometry and engine/scene (glTF, meshes, scene files).
#define MESOTILE_ERROR_IDS_SCENE(X)                  \
  X(GltfParse, "gltf-parse")                         \
  X(GltfInvalid, "gltf-invalid")                     \
  X(GltfUnsupported, "gltf-unsupported")             \
  X(MeshInvalid, "mesh-invalid")                     \
  X(SceneInvalid, "scene-invalid")

// engine/vdm and engine/material (configs, height maps, bake, atlas files).
#define MESOTILE_ERROR_IDS_MATERIAL(X)               \
  X(ConfigUnknownKey, "config-unknown-key")          \
  X(ConfigType, "config-type")                       \
  X(ConfigRange, "config-range")                     \
  X(ConfigMissingKey, "config-missing-key")          \
  X(HeightMapInvalid, "height-map-invalid")          \
  X(MemoryBudget, "memory-budget")                   \
  X(AtlasCorrupt, "atlas-corrupt")                   \
  X(AtlasVersion, "atlas-version")

// engine/render (GL, shaders).
#define MESOTILE_ERROR_IDS_RENDER(X)                 \
  X(IncludeNotFound, "include-not-found")            \
  X(IncludeCycle, "include-cycle")                   \
  X(ShaderCompile, "shader-compile")                 \
  X(ShaderLink, "shader-link")                       \
  X(GLContext, "gl-context")                         \
  X(GLFramebuffer, "gl-framebuffer")

#define MESOTILE_ERROR_IDS(X)   \
  MESOTILE_ERROR_IDS_CORE(X)    \
  MESOTILE_ERROR_IDS_IMAGE(X)   \
  MESOTILE_ERROR_IDS_SCENE(X)   \
  MESOTILE_ERROR_IDS_MATERIAL(X) \
  MESOTILE_ERROR_IDS_RENDER(X)

enum class ErrorId {
#define MESOTILE_ERROR_ENUM(id, name) id,
  MESOTILE_ERROR_IDS(MESOTILE_ERROR_ENUM)
#undef MESOTILE_ERROR_ENUM
};

// The stable name of an id, e.g. "shader-compile".
const char* error_id_name(ErrorId id);

// Bad input. what() is "FILE:LINE: error[ID]: MESSAGE (expected: EXPECTED)", omitting what is
// unknown, so that editors and terminals can jump to the place.
class Error : public std::runtime_error {
 public:
  Error(ErrorId id, std::string file, int line, std::string message, std::string expected = {});
  Error(ErrorId id, std::string file, std::string message, std::string expected = {})
      : Error(id, std::move(file), 0, std::move(message), std::move(expected)) {}

  ErrorId id() const { return id_; }
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; 0 when unknown
  const std::string& message() const { return message_; }
  const std::string& expected() const { return expected_; }

 private:
  ErrorId id_;
  std::string file_;
  int line_;
  std::string message_;
  std::string expected_;
};

[[noreturn]] void assertion_failed(const char* condition, const char* message, const char* file, int line);

}  // namespace mesotile

#define MESOTILE_ASSERT(condition, message)                                             \
  do {                                                                                  \
    if (!(condition)) ::mesotile::assertion_failed(#condition, message, __FILE__, __LINE__); \
  } while (false)
