#include <mesotile/core/error.h>
#include <mesotile/render/shader_source.h>

#include <algorithm>
#include <regex>
#include <sstream>

namespace mesotile::render {
namespace {

// The name a file is shown under: relative to the first include folder that holds it, else as given.
std::string display_name(const fs::path& file, const std::vector<fs::path>& include_dirs) {
  for (const auto& dir : include_dirs) {
    std::error_code ec;
    auto relative = fs::relative(file, dir, ec);
    if (!ec && !relative.empty() && *relative.begin() != "..") return (fs::path("shaders") / relative).string();
  }
  return file.string();
}

// "#line L N" with the file number also encoded in L (see kLinesPerFile in shader_source.h).
std::string line_directive(int line, int file) {
  return "#line " + std::to_string(file * kLinesPerFile + line) + " " + std::to_string(file) + "\n";
}

struct Assembler {
  const std::vector<fs::path>& include_dirs;
  const std::vector<std::string>& defines;
  ShaderSource out;
  std::vector<fs::path> canonical_files;  // by source-string number
  std::vector<fs::path> stack;            // include chain, for cycle detection

  int file_number(const fs::path& canonical) {
    auto it = std::find(canonical_files.begin(), canonical_files.end(), canonical);
    if (it != canonical_files.end()) return int(it - canonical_files.begin());
    canonical_files.push_back(canonical);
    out.files.push_back(display_name(canonical, include_dirs));
    out.paths.push_back(canonical);
    return int(canonical_files.size()) - 1;
  }

  fs::path resolve(const std::string& name, const fs::path& from, int line) {
    std::vector<fs::path> candidates{from.parent_path() / name};
    for (const auto& dir : include_dirs) candidates.push_back(dir / name);
    for (const auto& candidate : candidates) {
      std::error_code ec;
      if (fs::is_regular_file(candidate, ec)) return fs::weakly_canonical(candidate);
    }
    throw Error(ErrorId::IncludeNotFound, display_name(from, include_dirs), line,
                "cannot find included file \"" + name + "\"",
                "a path relative to the including file or to the shader folder");
  }

  void add(const fs::path& file, bool top_level) {
    const fs::path canonical = fs::weakly_canonical(file);
    if (std::find(stack.begin(), stack.end(), canonical) != stack.end())
      throw Error(ErrorId::IncludeCycle, display_name(canonical, include_dirs), "file includes itself through a cycle");
    const bool seen = std::find(canonical_files.begin(), canonical_files.end(), canonical) != canonical_files.end();
    if (seen) return;  // every file is included once
    const int number = file_number(canonical);
    const std::string text = read_text_file(canonical);
    stack.push_back(canonical);

    static const std::regex include_re(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"].*$)");
    static const std::regex version_re(R"(^\s*#\s*version\b.*$)");
    static const std::regex pragma_once_re(R"(^\s*#\s*pragma\s+once\b.*$)");
    std::istringstream lines(text);
    std::string line;
    int line_number = 0;
    bool version_seen = !top_level;
    out.text += line_directive(1, number);
    while (std::getline(lines, line)) {
      ++line_number;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      std::smatch match;
      if (top_level && !version_seen && std::regex_match(line, version_re)) {
        // #version must come first: restart the text with it, then the defines.
        out.text = line + "\n";
        for (const auto& define : defines) out.text += "#define " + define + "\n";
        out.text += line_directive(line_number + 1, number);
        version_seen = true;
      } else if (std::regex_match(line, match, include_re)) {
        add(resolve(match[1].str(), canonical, line_number), false);
        out.text += line_directive(line_number + 1, number);
      } else if (std::regex_match(line, pragma_once_re)) {
        out.text += "\n";
      } else {
        out.text += line + "\n";
      }
    }
    stack.pop_back();
  }
};

}  // namespace

ShaderSource preprocess_shader(const fs::path& file, const std::vector<fs::path>& include_dirs,
                               const std::vector<std::string>& defines) {
  Assembler assembler{include_dirs, defines, {}, {}, {}};
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw Error(ErrorId::FileNotFound, file.string(), "shader file does not exist");
  assembler.add(file, true);
  return std::move(assembler.out);
}

std::string map_shader_log(const std::string& log, const std::vector<std::string>& files, ShaderMessage* first) {
  // Mesa: "0:12(5): error: ..."; NVIDIA: "0(12) : error C0000: ..."; AMD / others: "ERROR: 0:12: ...".
  static const std::regex mesa_re(R"(^(\d+):(\d+)\(\d+\):\s*(.*)$)");
  static const std::regex nvidia_re(R"(^(\d+)\((\d+)\)\s*:\s*(.*)$)");
  static const std::regex generic_re(R"(^(ERROR|WARNING):\s*(\d+):(\d+):\s*(.*)$)");
  std::istringstream lines(log);
  std::string line, out;
  bool have_first = false;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    std::smatch m;
    int file = -1, line_number = 0;
    std::string text;
    if (std::regex_match(line, m, mesa_re) || std::regex_match(line, m, nvidia_re)) {
      file = std::stoi(m[1].str());
      line_number = std::stoi(m[2].str());
      text = m[3].str();
    } else if (std::regex_match(line, m, generic_re)) {
      file = std::stoi(m[2].str());
      line_number = std::stoi(m[3].str());
      text = m[1].str() == "ERROR" ? "error: " + m[4].str() : "warning: " + m[4].str();
    }
    if (file >= 0) {
      // The file is decoded from the line number; the reported source-string number is not trusted.
      file = line_number / kLinesPerFile;
      line_number %= kLinesPerFile;
    }
    if (file >= 0 && file < int(files.size())) {
      out += files[file] + ":" + std::to_string(line_number) + ": " + text + "\n";
      if (first && !have_first) {
        *first = {files[file], line_number, text};
        have_first = true;
      }
    } else {
      out += line + "\n";
    }
  }
  return out;
}

}  // namespace mesotile::render
