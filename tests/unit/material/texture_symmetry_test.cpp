// The procedural textures of assets/textures/ (mesotile-texgen): the committed files are what the
// program writes, and the maps have the symmetries the shipped materials rely on. Engine-made tile
// coordinates (DESIGN 6) may turn the tile lattice across a seam by 360/N degrees (N =
// tiling.symmetry) plus whole tiles, so the pattern continues there only if H(R p + m) = H(p) for
// a whole-tile m: a rotation about a point of the half-tile grid (docs/MATERIALS.md).
#include <mesotile/core/file.h>
#include <mesotile/image/image.h>
#include <mesotile/material/material.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

using namespace mesotile;

namespace {

const fs::path kTextures = fs::path(MESOTILE_SOURCE_DIR) / "assets" / "textures";
const char* const kMaps[] = {"bricks", "weave", "rivets", "pebbles"};
// The brief's tolerance for "the same height": one 8-bit step (the maps are 16-bit).
constexpr double kOneStep = 1.0 / 255.0;

// Pixel (i, j) of an N x N map covers tile coordinates ((i, j) + [0, 1)) / N, so a map about its
// tile corner in tile space is a map of pixel indices: x -> -x takes pixel i to N - 1 - i. Every
// rotation about a half-tile point (2p a whole vector) is that one plus a whole-tile translation,
// which the periodic map does not see; the same holds for a quarter turn about the corner or the
// centre.
using PixelMap = std::function<std::pair<int, int>(int i, int j, int n)>;
struct Transform {
  const char* name;
  PixelMap map;
  int quarter_turns;  // a rotation by that many quarter turns (the normal's tangent part turns
                      // with it); -1: a mirror
};
const Transform kTurn180{"turn 180", [](int i, int j, int n) { return std::pair{n - 1 - i, n - 1 - j}; }, 2};
// (x, y) -> (-y, x): pixel (i, j) -> (N - 1 - j, i).
const Transform kTurn90{"turn 90", [](int i, int j, int n) { return std::pair{n - 1 - j, i}; }, 1};
const Transform kMirrorX{"mirror x", [](int i, int j, int n) { return std::pair{n - 1 - i, j}; }, -1};
const Transform kMirrorY{"mirror y", [](int i, int j, int n) { return std::pair{i, n - 1 - j}; }, -1};
const Transform kMirrorDiagonal{"mirror x=y", [](int i, int j, int) { return std::pair{j, i}; }, -1};

// The turns a material's tiling.symmetry N promises (DESIGN 6: a seam turns the lattice by a
// multiple of 360/N degrees): the map must look the same under each.
std::vector<Transform> turns_of(int symmetry) {
  if (symmetry == 4) return {kTurn90, kTurn180};
  if (symmetry == 2) return {kTurn180};
  return {};
}

// tiling.symmetry of materials/<map>.toml, read the way the engine reads it.
int declared_symmetry(const char* map) {
  return material::load_material(fs::path(MESOTILE_SOURCE_DIR) / "materials" / (std::string(map) + ".toml")).tiling.options.symmetry;
}

// max over pixels and channels of |image(T p) - image(p)|.
double symmetry_error(const Image& image, const Transform& t) {
  double worst = 0;
  for (int j = 0; j < image.height; ++j)
    for (int i = 0; i < image.width; ++i) {
      const auto [ti, tj] = t.map(i, j, image.width);
      for (int c = 0; c < image.channels; ++c) worst = std::max(worst, double(std::abs(image.at(ti, tj, c) - image.at(i, j, c))));
    }
  return worst;
}

// The same for a normal map, which must turn with the tile: n(T p) = R n(p) in its tangent part.
// Encoded e = n / 2 + 1/2 with image +Y up, i.e. toward decreasing rows (glTF; DESIGN 2), so the
// tangent part in tile axes (x right, y = rows down) is (2 e_x - 1, 1 - 2 e_y).
double normal_symmetry_error(const Image& normal, const Transform& t) {
  EXPECT_GE(t.quarter_turns, 0) << "a mirror does not keep the normal map's handedness";
  double worst = 0;
  for (int j = 0; j < normal.height; ++j)
    for (int i = 0; i < normal.width; ++i) {
      const auto [ti, tj] = t.map(i, j, normal.width);
      double a = 2 * normal.at(i, j, 0) - 1, b = 1 - 2 * normal.at(i, j, 1);
      for (int q = 0; q < t.quarter_turns; ++q) std::tie(a, b) = std::pair{-b, a};  // (x, y) -> (-y, x)
      const double expected[3] = {0.5 + 0.5 * a, 0.5 - 0.5 * b, normal.at(i, j, 2)};
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(normal.at(ti, tj, c) - expected[c]));
    }
  return worst;
}

Image read_height(const fs::path& path) {
  Image h = read_image(path);
  EXPECT_EQ(h.channels, 1) << path;
  EXPECT_EQ(h.width, h.height) << path << ": the transforms above assume a square tile";
  return h;
}

// A fresh scratch folder with mesotile-texgen's output in it (one per test: ctest runs the cases
// in parallel processes).
fs::path run_texgen() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(MESOTILE_TEST_BINARY_DIR) / "scratch" / "texgen" / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string command = std::string("\"") + MESOTILE_TEXGEN + "\" --out \"" + dir.string() + "\" >\"" + (dir / "log.txt").string() + "\" 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return dir;
}

double max_difference(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) return INFINITY;
  double worst = 0;
  for (std::size_t k = 0; k < a.pixels.size(); ++k) worst = std::max(worst, double(std::abs(a.pixels[k] - b.pixels[k])));
  return worst;
}

}  // namespace

// The committed textures are mesotile-texgen's output (so a pattern change without a rerun, or a
// hand-edited texture, fails here). Half a code of slack for another platform's libm.
TEST(ProceduralTextures, CommittedFilesAreWhatTexgenWrites) {
  const fs::path dir = run_texgen();
  for (const char* map : kMaps)
    for (const char* kind : {"height", "albedo", "normal"}) {
      const std::string file = std::string(map) + "_" + kind + ".png";
      ASSERT_TRUE(fs::exists(dir / file)) << file;
      const double tolerance = std::string(kind) == "height" ? 2.0 / 65535.0 : kOneStep;
      EXPECT_LE(max_difference(read_image(dir / file), read_image(kTextures / file)), tolerance) << file;
    }
}

// Every procedural map looks the same under every turn its material's tiling.symmetry promises
// (read from materials/<map>.toml, so the check follows the material files), about a tile corner:
// the height, the albedo (the same draws) and the normal map turned with it. So across a turning
// seam of engine-made coordinates the pattern continues: bricks and rivets by 180 degrees, weave
// and pebbles by 90 (mesotile-texgen says how each is made so). Committed and freshly generated
// files both, so that neither a stale commit nor a formula change slips by.
TEST(ProceduralTextures, EveryMapTurnsIntoItselfByItsMaterialsSymmetry) {
  const fs::path generated = run_texgen();
  for (const char* map : kMaps) {
    const int symmetry = declared_symmetry(map);
    for (const fs::path& dir : {kTextures, generated})
      for (const Transform& t : turns_of(symmetry)) {
        SCOPED_TRACE(std::string(map) + " (symmetry " + std::to_string(symmetry) + "), " + t.name + ", " + dir.string());
        EXPECT_LE(symmetry_error(read_height(dir / (std::string(map) + "_height.png")), t), kOneStep);
        EXPECT_LE(symmetry_error(read_image(dir / (std::string(map) + "_albedo.png")), t), kOneStep);
        // -n encodes as 1 - e up to one rounding step each way.
        EXPECT_LE(normal_symmetry_error(read_image(dir / (std::string(map) + "_normal.png")), t), 1.5 * kOneStep);
      }
  }
}

// A material declares the most its map has: a 2-fold map is far from 4-fold (bricks: a quarter
// turn would stand the courses up; rivets: it would flip the x = y brace onto x = -y), so
// declaring 4 would put visible jumps at quarter-turn seams.
TEST(ProceduralTextures, TwoFoldMapsAreNotFourFold) {
  for (const char* map : kMaps)
    if (declared_symmetry(map) == 2) {
      EXPECT_GT(symmetry_error(read_height(kTextures / (std::string(map) + "_height.png")), kTurn90), 0.25) << map;
    }
}

// Every map's symmetries, as they are (docs/MATERIALS.md "Tile size and symmetry" says what each
// material declares and why): printed for every map and transform; the mirrors are not promised
// by any tiling (a seam never mirrors the lattice) and are shown for what they are.
TEST(ProceduralTextures, SymmetriesOfEveryMap) {
  const Transform transforms[] = {kTurn180, kTurn90, kMirrorX, kMirrorY, kMirrorDiagonal};
  std::printf("%-8s  %8s", "map", "declared");
  for (const Transform& t : transforms) std::printf("  %10s", t.name);
  std::printf("   (max |H(T p) - H(p)|, in 8-bit steps)\n");
  for (const char* map : kMaps) {
    const Image h = read_height(kTextures / (std::string(map) + "_height.png"));
    std::printf("%-8s  %8d", map, declared_symmetry(map));
    for (const Transform& t : transforms) std::printf("  %10.2f", symmetry_error(h, t) / kOneStep);
    std::printf("\n");
  }
}
