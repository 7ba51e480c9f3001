// Running the shipped programs and the glTF-Validator from a test, as a user's shell would.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace mesotile::test {

// An empty scratch folder for one test: <build>/tests/scratch/<group>/<name>.
inline std::filesystem::path scratch_dir(const std::string& group, const std::string& name) {
  const auto dir = std::filesystem::path(MESOTILE_TEST_BINARY_DIR) / "scratch" / group / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// A word for /bin/sh: single-quoted, with any single quote closed, escaped and reopened.
inline std::string sh_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct ProgramRun {
  int status = -1;     // exit status; -1 when the program did not exit normally (a crash)
  std::string out;     // stdout
  std::string err;     // stderr
  std::string both() const { return out + err; }
};

// Runs `command` through /bin/sh; stdout and stderr are kept apart so that --json output parses.
inline ProgramRun run_program(const std::string& command) {
  static int serial = 0;
  const auto err_path = std::filesystem::temp_directory_path() /
                        ("mesotile-tools-test-" + std::to_string(::getpid()) + "-" + std::to_string(serial++) + ".err");
  ProgramRun r;
  FILE* pipe = ::popen((command + " 2>" + sh_quote(err_path.string())).c_str(), "r");
  if (!pipe) {
    ADD_FAILURE() << "popen failed for: " << command;
    return r;
  }
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_path);
  std::ostringstream err;
  err << in.rdbuf();
  r.err = err.str();
  std::filesystem::remove(err_path);
  return r;
}

// mesotile-inspect with the given arguments (already quoted where needed).
inline ProgramRun inspect(const std::string& args) { return run_program(sh_quote(MESOTILE_INSPECT) + " " + args); }

// Node runs the validator: MESOTILE_NODE if set, else `node` from PATH (scripts/deps.sh installs it).
inline std::string node_command() {
  const char* node = std::getenv("MESOTILE_NODE");
  return node && *node ? sh_quote(node) : std::string("node");
}

// The glTF-Validator's report on `files` (scripts/gltf-validate.js): status 0 when no file has an
// error or a warning, 1 when one has, 2 when the validator is not installed or a file unreadable.
inline ProgramRun validate_gltf(const std::vector<std::filesystem::path>& files) {
  // Appended piece by piece: `" " + std::string&&` trips gcc 12's -Wrestrict false positive.
  std::string command = node_command();
  command += ' ';
  command += sh_quote(MESOTILE_VALIDATE_SCRIPT);
  command += " --fail-on warning";
  for (const auto& f : files) {
    command += ' ';
    command += sh_quote(f.string());
  }
  return run_program(command);
}

}  // namespace mesotile::test
