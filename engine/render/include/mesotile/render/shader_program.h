// A GL program built from files in shaders/. Compile and link errors name the original file and
// line (see shader_source.h). reload() rebuilds from disk; a failed reload keeps the last good
// program in use and reports why.
#pragma once

#include <mesotile/core/file.h>

#include <string>
#include <utility>
#include <vector>

namespace mesotile::render {

enum class ShaderStage { Vertex, TessControl, TessEvaluation, Geometry, Fragment, Compute };

struct ShaderProgramDesc {
  std::string name;                                    // for messages
  std::vector<std::pair<ShaderStage, fs::path>> stages;  // relative paths are under paths::shader_dir()
  std::vector<std::string> defines;                    // "NAME" or "NAME VALUE"
};

class ShaderProgram {
 public:
  // Builds the program; throws Error (ShaderCompile / ShaderLink with file and line, FileNotFound,
  // IncludeNotFound) when it cannot.
  explicit ShaderProgram(ShaderProgramDesc desc);
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  // Rebuilds from the files on disk. On success the new program replaces the old one and true is
  // returned; on failure the last good program stays in use, last_error() says why, and false is
  // returned.
  bool reload();
  const std::string& last_error() const { return last_error_; }

  unsigned id() const { return program_; }
  void use() const;
  int uniform_location(const char* name) const;
  // Every file the current program was built from (for hot reload: watch these).
  const std::vector<fs::path>& source_files() const { return source_files_; }
  const ShaderProgramDesc& desc() const { return desc_; }

 private:
  unsigned build(std::vector<fs::path>& files) const;  // throws Error; returns a linked program

  ShaderProgramDesc desc_;
  unsigned program_ = 0;
  std::vector<fs::path> source_files_;
  std::string last_error_;
};

}  // namespace mesotile::render
