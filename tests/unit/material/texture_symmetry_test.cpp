// The procedural textures of assets/textures/ (mesotile-texgen): the committed files are what the
// program writes, and the maps have the symmetries the shipped materials rely on. Engine-made tile
// coordinates (DESIGN 6) may turn the tile lattice across a seam by 360/N degrees (N =
// tiling.symmetry) plus whole tiles, so the pattern continues there only if H(R p + m) = H(p) for
// a whole-tile m: a rotation about a point of the half-tile grid (docs/MATERIALS.md).
#include <mesotile/core/file.h>
#include <mesotile/image/image.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>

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
  bool normals_turn;  // a rotation (the normal's tangent part turns with it), else a mirror
};
const Transform kTurn180{"turn 180", [](int i, int j, int n) { return std::pair{n - 1 - i, n - 1 - j}; }, true};
// (x, y) -> (-y, x): pixel (i, j) -> (N - 1 - j, i).
const Transform kTurn90{"turn 90", [](int i, int j, int n) { return std::pair{n - 1 - j, i}; }, true};
const Transform kMirrorX{"mirror x", [](int i, int j, int n) { return std::pair{n - 1 - i, j}; }, false};
const Transform kMirrorY{"mirror y", [](int i, int j, int n) { return std::pair{i, n - 1 - j}; }, false};
const Transform kMirrorDiagonal{"mirror x=y", [](int i, int j, int) { return std::pair{j, i}; }, false};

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

// Bricks (tiling.symmetry = 2): the tile maps onto itself turned by 180 degrees about a half-tile
// point, so across a 180-degree seam both the courses and the head joints continue. The albedo
// too (the same draws), and the normal map turns with it: n(T p) = (-nx, -ny, nz)(p).
TEST(ProceduralTextures, BricksMapOntoThemselvesTurnedBy180Degrees) {
  const fs::path generated = run_texgen();
  for (const fs::path& dir : {kTextures, generated}) {
    SCOPED_TRACE(dir.string());
    EXPECT_LE(symmetry_error(read_height(dir / "bricks_height.png"), kTurn180), kOneStep);
    EXPECT_LE(symmetry_error(read_image(dir / "bricks_albedo.png"), kTurn180), kOneStep);
    const Image normal = read_image(dir / "bricks_normal.png");
    double worst = 0;
    for (int j = 0; j < normal.height; ++j)
      for (int i = 0; i < normal.width; ++i) {
        const auto [ti, tj] = kTurn180.map(i, j, normal.width);
        // Encoded e = n / 2 + 1/2, so -n encodes as 1 - e (up to one rounding step each way).
        for (int c = 0; c < 3; ++c) {
          const double expected = c < 2 ? 1.0 - normal.at(i, j, c) : normal.at(i, j, c);
          worst = std::max(worst, std::abs(normal.at(ti, tj, c) - expected));
        }
      }
    EXPECT_LE(worst, 1.5 * kOneStep);
  }
  // Not 4-fold: a quarter turn would stand the courses up.
  EXPECT_GT(symmetry_error(read_height(kTextures / "bricks_height.png"), kTurn90), 0.25);
}

// The other maps' symmetries, exactly as they are (docs/MATERIALS.md "Tile size and symmetry" says
// what each material declares and why): printed for every map and transform, and the facts the
// table states checked. Weave: the threads turn into themselves by 90 (so 180) degrees; only the
// fibre lines break it: their term, +-0.04 times the thread height (at most 0.95), changes sign
// or direction under the turn, so at most 2 x 0.04 x 0.95 of the height. Rivets: the panel, brace
// and rivets turn into themselves by 180 degrees about the tile centre (and mirror about x = y);
// only the panel's noise, 0.05 of the height, breaks it. Pebbles: random, none.
TEST(ProceduralTextures, SymmetriesOfEveryMap) {
  const Transform transforms[] = {kTurn180, kTurn90, kMirrorX, kMirrorY, kMirrorDiagonal};
  std::printf("%-8s", "map");
  for (const Transform& t : transforms) std::printf("  %10s", t.name);
  std::printf("   (max |H(T p) - H(p)|, in 8-bit steps)\n");
  for (const char* map : kMaps) {
    const Image h = read_height(kTextures / (std::string(map) + "_height.png"));
    std::printf("%-8s", map);
    for (const Transform& t : transforms) std::printf("  %10.2f", symmetry_error(h, t) / kOneStep);
    std::printf("\n");
  }
  const Image weave = read_height(kTextures / "weave_height.png");
  for (const Transform& t : {kTurn90, kTurn180}) {
    EXPECT_GT(symmetry_error(weave, t), kOneStep) << t.name;
    EXPECT_LE(symmetry_error(weave, t), 2 * 0.04 * 0.95 + kOneStep) << t.name;
  }
  const Image rivets = read_height(kTextures / "rivets_height.png");
  for (const Transform& t : {kTurn180, kMirrorDiagonal}) {
    EXPECT_GT(symmetry_error(rivets, t), kOneStep) << t.name;
    EXPECT_LE(symmetry_error(rivets, t), 0.05 + kOneStep) << t.name;
  }
  EXPECT_GT(symmetry_error(rivets, kTurn90), 0.25);
  EXPECT_GT(symmetry_error(read_height(kTextures / "pebbles_height.png"), kTurn180), 0.25);
}
