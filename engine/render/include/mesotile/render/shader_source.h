// GLSL source assembly: #include resolved by the engine, with #line directives so that the
// driver's messages map back to the original file and line.
//
// Each file that goes into a shader gets a number N (its index in `files`). Before each piece of
// text a directive `#line N*kLinesPerFile+L N` says which file and line follows. The file is
// encoded in the line number itself because Mesa 22 reports the previous source-string number for
// the first errors after a #line (seen with llvmpipe: "0:4(13)" for line 4 of file 1); every
// driver reports line numbers faithfully. Driver messages ("S:L(C): error: ..." from Mesa,
// "S(L) : error ..." from NVIDIA) are rewritten to "file:line: error: ...". This part touches no
// GL, so it is unit-tested without a context.
#pragma once

#include <mesotile/core/file.h>

#include <string>
#include <vector>

namespace mesotile::render {

inline constexpr int kLinesPerFile = 100000;

struct ShaderSource {
  std::string text;                // what is handed to glShaderSource
  std::vector<std::string> files;  // display name of each source-string number
  std::vector<fs::path> paths;     // the file behind each source-string number
};

// Reads `file` and resolves `#include "path"` relative to the including file, then relative to
// each of `include_dirs`. Each file is included once (`#pragma once` is accepted and implied).
// `defines` ("NAME" or "NAME VALUE") are inserted after the #version line. Throws Error
// (FileNotFound, IncludeNotFound with the including file and line, IncludeCycle).
ShaderSource preprocess_shader(const fs::path& file, const std::vector<fs::path>& include_dirs,
                               const std::vector<std::string>& defines = {});

struct ShaderMessage {
  std::string file;
  int line = 0;
  std::string text;  // the driver's message, without its location prefix
};

// Rewrites a driver info log to "file:line: message" lines. `first` receives the first message
// with a location, when there is one.
std::string map_shader_log(const std::string& log, const std::vector<std::string>& files, ShaderMessage* first = nullptr);

}  // namespace mesotile::render
