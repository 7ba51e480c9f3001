// Nothing lost: every write is atomic (a failed or interrupted write keeps the previous file);
// a bake interrupted by SIGINT, SIGTERM or SIGKILL keeps the previous atlas intact; two processes
// baking the same material at once end with one valid atlas (and bake it once).
#include "reliability.h"

#include <mesotile/material/bake_material.h>
#include <mesotile/vdm/atlas_file.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

extern char** environ;

using namespace mesotile;

namespace {

// Files in `dir` whose name has core's temporary marker.
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) out.push_back(e.path().filename().string());
  return out;
}

const char* kSmall = "[mesostructure]\nheight_map = \"h.png\"\n[bake]\ntexels = 8\npolar_angles = 4\nazimuths = 4\ncurvatures = 3\nrank = 2\n";
// About a second of work or more (tens of millions of rays), so that a signal lands mid-bake.
const char* kSlow = "[mesostructure]\nheight_map = \"h.png\"\n[bake]\ntexels = 128\npolar_angles = 8\nazimuths = 16\ncurvatures = 3\nrank = 4\n";

struct BakedFolder {
  fs::path dir, material_file, atlas;
  std::vector<std::uint8_t> previous;
};

// A folder with a height map, the material `m.toml` baked once with kSmall (the previous
// atlas), and the material file then changed to kSlow, so the next bake really bakes.
BakedFolder baked_once(const std::string& name) {
  BakedFolder s;
  s.dir = test::scratch(name);
  test::write_height_map(s.dir / "h.png", 128);
  s.material_file = test::write_text(s.dir / "m.toml", kSmall);
  material::BakeRequest r;
  r.out_dir = s.dir / "out";
  r.threads = 2;
  s.atlas = material::bake_material(material::load_material(s.material_file), r).atlas;
  s.previous = read_binary_file(s.atlas);
  test::write_text(s.material_file, kSlow);
  return s;
}

// Forks a process that bakes `material_file` into `out_dir`; it writes one byte to `ready` at the
// first progress report, and exits 10 on a cache hit, 0 after a bake, 1 on an error.
pid_t fork_bake(const fs::path& material_file, const fs::path& out_dir, int ready) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  int code = 1;
  try {
    material::BakeRequest r;
    r.out_dir = out_dir;
    r.threads = 1;
    bool told = false;
    r.progress = [&](const vdm::BakeProgress&) {
      if (!told && ready >= 0) (void)!::write(ready, "x", 1);
      told = true;
    };
    code = material::bake_material(material::load_material(material_file), r).cache_hit ? 10 : 0;
  } catch (...) {
  }
  ::_exit(code);
}

int wait_for(pid_t pid, int* signal = nullptr) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (signal) *signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void expect_previous_intact(const BakedFolder& s) {
  EXPECT_EQ(read_binary_file(s.atlas), s.previous) << "the previous atlas changed";
  EXPECT_NO_THROW(vdm::read_atlas_file(s.atlas));
}

}  // namespace

TEST(NothingLost, FailedWriteKeepsThePreviousFileAndLeavesNoTemporary) {
  const fs::path dir = test::scratch("failed_write");
  write_file_atomic(dir / "data.bin", std::string_view("previous"));
  EXPECT_THROW(write_file_atomic_with(dir / "data.bin",
                                      [](const fs::path& temp) {
                                        std::ofstream(temp) << "half of the new con";
                                        throw Error(ErrorId::FileWriteFailed, temp.string(), "disk full (simulated)");
                                      }),
               Error);
  EXPECT_EQ(read_text_file(dir / "data.bin"), "previous");
  EXPECT_TRUE(temporaries(dir).empty());
}

// The library killed mid-bake (the signals' default action: no handler, as in a game or a tool
// that embeds the engine): the previous atlas is untouched; the next bake cleans up and succeeds.
class InterruptedBake : public ::testing::TestWithParam<int> {};

TEST_P(InterruptedBake, KeepsThePreviousAtlas) {
  const int sig = GetParam();
  const BakedFolder s = baked_once(std::string("interrupted_") + sigabbrev_np(sig));
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = fork_bake(s.material_file, s.dir / "out", ready[1]);
  ::close(ready[1]);
  char byte;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1) << "the bake ended before its first progress report";
  ::close(ready[0]);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(child, sig);
  int got = 0;
  wait_for(child, &got);
  EXPECT_EQ(got, sig) << "the bake finished before the signal arrived";
  expect_previous_intact(s);

  // Baking again (smaller, to be quick) succeeds and leaves no temporary of the dead process.
  test::write_text(s.material_file, "[mesostructure]\nheight_map = \"h.png\"\n[bake]\ntexels = 8\npolar_angles = 4\nazimuths = 4\n");
  material::BakeRequest r;
  r.out_dir = s.dir / "out";
  const auto again = material::bake_material(material::load_material(s.material_file), r);
  EXPECT_FALSE(again.cache_hit);
  EXPECT_NO_THROW(vdm::read_atlas_file(again.atlas));
  EXPECT_TRUE(temporaries(s.dir / "out").empty());
}

INSTANTIATE_TEST_SUITE_P(Signals, InterruptedBake, ::testing::Values(SIGINT, SIGTERM, SIGKILL),
                         [](const auto& info) { return std::string(sigabbrev_np(info.param)); });

TEST(NothingLost, LeftoverTemporaryOfAKilledWriterIsRemovedByTheNextBake) {
  const BakedFolder s = baked_once("leftover_temporary");
  // What a writer killed in the middle of its write leaves: a temporary named after a dead pid.
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  wait_for(dead);
  std::ostringstream name;
  name << ".m.tmp-" << dead << "-0.vdm";
  test::write_text(s.dir / "out" / name.str(), "half an atlas");
  test::write_text(s.material_file, std::string(kSmall) + "march_step = 0.6\n");
  material::BakeRequest r;
  r.out_dir = s.dir / "out";
  const auto outcome = material::bake_material(material::load_material(s.material_file), r);
  EXPECT_FALSE(outcome.cache_hit);
  EXPECT_TRUE(temporaries(s.dir / "out").empty());
}

TEST(NothingLost, TwoProcessesBakingTheSameMaterialEndWithOneValidAtlasBakedOnce) {
  const BakedFolder s = baked_once("concurrent");
  test::write_text(s.material_file,
                   "[mesostructure]\nheight_map = \"h.png\"\n[bake]\ntexels = 32\npolar_angles = 8\nazimuths = 16\ncurvatures = 3\nrank = 4\n");
  const pid_t a = fork_bake(s.material_file, s.dir / "out", -1);
  const pid_t b = fork_bake(s.material_file, s.dir / "out", -1);
  const int code_a = wait_for(a), code_b = wait_for(b);
  EXPECT_TRUE((code_a == 0 && code_b == 10) || (code_a == 10 && code_b == 0)) << "exit codes " << code_a << ", " << code_b
                                                                              << " (0: baked, 10: cache hit)";
  const vdm::AtlasFile atlas = vdm::read_atlas_file(s.atlas);
  const auto m = material::load_material(s.material_file);
  EXPECT_EQ(atlas.table.dims.nx, 32);
  EXPECT_TRUE(temporaries(s.dir / "out").empty());
  material::BakeRequest r;
  r.out_dir = s.dir / "out";
  EXPECT_TRUE(material::bake_material(m, r).cache_hit);
}

#ifdef MESOTILE_BAKE_PROGRAM
// The shipped program: SIGINT and SIGTERM cancel the bake (exit 130, "no partial file was
// written"), the previous atlas intact.
class BakeProgramSignal : public ::testing::TestWithParam<int> {};

TEST_P(BakeProgramSignal, CancelsAndKeepsThePreviousAtlas) {
  const int sig = GetParam();
  const BakedFolder s = baked_once(std::string("program_") + sigabbrev_np(sig));
  int err[2];
  ASSERT_EQ(::pipe(err), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, err[1], 2);
  posix_spawn_file_actions_addclose(&actions, err[0]);
  const std::string out = (s.dir / "out").string(), file = s.material_file.string();
  const char* argv[] = {MESOTILE_BAKE_PROGRAM, "--threads", "1", "--out", out.c_str(), file.c_str(), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, MESOTILE_BAKE_PROGRAM, &actions, nullptr, const_cast<char**>(argv), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  ::close(err[1]);
  // Its first progress line ("m: 0% of N rays") says the handler is installed and the bake runs.
  std::string text;
  char c;
  while (text.find("rays") == std::string::npos && ::read(err[0], &c, 1) == 1) text += c;
  ::kill(pid, sig);
  while (::read(err[0], &c, 1) == 1) text += c;
  ::close(err[0]);
  EXPECT_EQ(wait_for(pid), 130) << text;
  EXPECT_NE(text.find("cancelled; no partial file was written"), std::string::npos) << text;
  expect_previous_intact(s);
  EXPECT_TRUE(temporaries(s.dir / "out").empty());
}

INSTANTIATE_TEST_SUITE_P(Signals, BakeProgramSignal, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) { return std::string(sigabbrev_np(info.param)); });
#endif
