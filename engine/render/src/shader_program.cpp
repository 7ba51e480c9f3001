#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/core/paths.h>
#include <mesotile/render/shader_program.h>
#include <mesotile/render/shader_source.h>

#include <epoxy/gl.h>

#include <algorithm>
#include <cstring>

namespace mesotile::render {
namespace {

GLenum gl_stage(ShaderStage stage) {
  switch (stage) {
    case ShaderStage::Vertex: return GL_VERTEX_SHADER;
    case ShaderStage::TessControl: return GL_TESS_CONTROL_SHADER;
    case ShaderStage::TessEvaluation: return GL_TESS_EVALUATION_SHADER;
    case ShaderStage::Geometry: return GL_GEOMETRY_SHADER;
    case ShaderStage::Fragment: return GL_FRAGMENT_SHADER;
    case ShaderStage::Compute: return GL_COMPUTE_SHADER;
  }
  return GL_VERTEX_SHADER;
}

std::string info_log(GLuint object, bool program) {
  GLint length = 0;
  program ? glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length) : glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  std::string text(std::size_t(std::max(length, 1)), '\0');
  program ? glGetProgramInfoLog(object, length, nullptr, text.data()) : glGetShaderInfoLog(object, length, nullptr, text.data());
  text.resize(std::strlen(text.c_str()));
  return text;
}

}  // namespace

ShaderProgram::ShaderProgram(ShaderProgramDesc desc) : desc_(std::move(desc)) {
  program_ = build(source_files_);
}

ShaderProgram::~ShaderProgram() {
  if (program_) glDeleteProgram(program_);
}

unsigned ShaderProgram::build(std::vector<fs::path>& files) const {
  const fs::path shader_dir = paths::shader_dir();
  std::vector<GLuint> shaders;
  auto cleanup = [&] {
    for (GLuint s : shaders) glDeleteShader(s);
  };
  std::vector<fs::path> used;
  try {
    for (const auto& [stage, relative] : desc_.stages) {
      const fs::path path = relative.is_absolute() ? relative : shader_dir / relative;
      ShaderSource source = preprocess_shader(path, {shader_dir, shader_dir / "common"}, desc_.defines);
      for (const auto& f : source.paths) used.push_back(f);
      GLuint shader = glCreateShader(gl_stage(stage));
      shaders.push_back(shader);
      const char* text = source.text.c_str();
      glShaderSource(shader, 1, &text, nullptr);
      glCompileShader(shader);
      GLint ok = GL_FALSE;
      glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
      const std::string log = info_log(shader, false);
      ShaderMessage first;
      const std::string mapped = map_shader_log(log, source.files, &first);
      if (!ok) {
        if (first.file.empty()) first.file = source.files.front();
        throw Error(ErrorId::ShaderCompile, first.file, first.line,
                    "shader '" + desc_.name + "' does not compile:\n" + mapped);
      }
      if (!mapped.empty()) log::debug("shader '", desc_.name, "':\n", mapped);
    }
    GLuint program = glCreateProgram();
    for (GLuint s : shaders) glAttachShader(program, s);
    glLinkProgram(program);
    GLint ok = GL_FALSE;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      const std::string log = info_log(program, true);
      glDeleteProgram(program);
      throw Error(ErrorId::ShaderLink, desc_.stages.empty() ? desc_.name : desc_.stages.front().second.string(),
                  "shader '" + desc_.name + "' does not link:\n" + log);
    }
    cleanup();
    files.clear();
    for (const auto& f : used) files.push_back(f);
    return program;
  } catch (...) {
    cleanup();
    throw;
  }
}

bool ShaderProgram::reload() {
  try {
    std::vector<fs::path> files;
    const GLuint program = build(files);
    glDeleteProgram(program_);
    program_ = program;
    source_files_ = std::move(files);
    last_error_.clear();
    log::info("shader '", desc_.name, "' reloaded");
    return true;
  } catch (const Error& error) {
    last_error_ = error.what();
    log::error("shader '", desc_.name, "' reload failed, keeping the last good program: ", error.what());
    return false;
  }
}

void ShaderProgram::use() const { glUseProgram(program_); }
int ShaderProgram::uniform_location(const char* name) const { return glGetUniformLocation(program_, name); }

}  // namespace mesotile::render
