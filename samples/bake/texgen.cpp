// mesotile-texgen: the project's own procedural, tileable height fields with albedo and normal
// maps (assets/textures/). Deterministic: the same build writes the same bytes.
//   mesotile-texgen [--out DIR] [--size N]
// Height: 16-bit grey PNG (white = high). Albedo: 8-bit sRGB PNG. Normal: 8-bit glTF/OpenGL
// convention, for the depth the shipped material uses (materials/<name>.toml).
#include <mesotile/core/error.h>
#include <mesotile/image/image.h>
#include <mesotile/vdm/height_field.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

using namespace mesotile;

namespace {

constexpr double kTau = 2.0 * std::numbers::pi;

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
double random01(std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0) {
  return double(splitmix(splitmix(splitmix(a) ^ b) ^ c) >> 11) / double(1ull << 53);
}
double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}
// Periodic value noise with `cells` lattice cells per tile (cells even, so that the turns below
// map lattice points onto lattice points). `symmetry` N (1, 2 or 4): the lattice point (i, j) and
// its images under the turns by 360/N degrees about the tile corner ((i, j) -> (-j, i), mod cells)
// draw the same value, so that noise(R p) = noise(p) for those turns: the smoothstep weights are
// symmetric, s(1 - t) = 1 - s(t), so the tensor-product interpolation turns with the lattice. A
// tile that must map onto itself by 360/N degrees (tiling.symmetry = N) needs that.
double noise(double x, double y, int cells, std::uint64_t seed, int symmetry = 1) {
  const double fx = x * cells, fy = y * cells;
  const int ix = int(std::floor(fx)), iy = int(std::floor(fy));
  const double ax = smoothstep(0, 1, fx - ix), ay = smoothstep(0, 1, fy - iy);
  auto v = [&](int i, int j) {
    i = ((i % cells) + cells) % cells, j = ((j % cells) + cells) % cells;
    // The orbit's lexicographically smallest member keys the draw (for N = 2 the pair's: half
    // the lattice keeps the values it had without symmetry, which the bricks' map was made with).
    int ki = i, kj = j, ri = i, rj = j;
    for (int turn = 1; turn < 4; ++turn) {
      std::tie(ri, rj) = std::pair{(cells - rj) % cells, ri};  // one more quarter turn
      if (turn % (4 / symmetry)) continue;                       // not one of this N's turns
      if (ri < ki || (ri == ki && rj < kj)) ki = ri, kj = rj;
    }
    return random01(seed, std::uint64_t(ki), std::uint64_t(kj));
  };
  const double top = v(ix, iy) + ax * (v(ix + 1, iy) - v(ix, iy));
  const double bottom = v(ix, iy + 1) + ax * (v(ix + 1, iy + 1) - v(ix, iy + 1));
  return top + ay * (bottom - top);
}
double fbm(double x, double y, std::uint64_t seed, int symmetry = 1) {
  return 0.5 * noise(x, y, 8, seed, symmetry) + 0.3 * noise(x, y, 16, seed + 1, symmetry) +
         0.2 * noise(x, y, 32, seed + 2, symmetry);
}

struct Sample {
  double height;
  std::array<double, 3> albedo;  // linear
};
using Pattern = std::function<Sample(double x, double y)>;

// Bricks: 4 courses per tile, 2 bricks per course, every other course offset by half a brick.
// The tile maps onto itself turned by 180 degrees about its corner (so about every half-tile
// point): H(-x, -y) = H(x, y). Engine-made tile coordinates of a symmetry-2 material may turn by
// 180 degrees across a seam (DESIGN 6), and the pattern then continues. Why the layout is shifted:
// the turn maps course k onto course 3 - k, the other parity, so it must carry one parity's head
// joints onto the other's. With even-course joints at x = 1/8 and 5/8 and odd-course joints at
// 3/8 and 7/8 (x -> -x swaps the two sets) it does; unshifted (joints at 0, 1/2 and 1/4, 3/4) the
// turn's centres would sit 1/8 tile off the half-tile grid. The per-brick draws and the noise are
// made symmetric as well (the brick pair's key, fbm's 2-fold lattice).
Sample bricks(double x, double y) {
  const int course = int(std::floor(y * 4));
  const double cy = y * 4 - course;
  const double bx = x * 2 - 0.25 + (course % 2 ? 0.5 : 0.0);
  const int brick = int(std::floor(bx));
  const double cx = bx - brick;
  const double mortar_x = 0.035 * 2, mortar_y = 0.035 * 4;  // mortar half-widths in cell units
  const double ex = std::min(cx, 1 - cx) / mortar_x, ey = std::min(cy, 1 - cy) / mortar_y;
  const double edge = std::min(ex, ey);  // 1 at the mortar boundary
  const double bevel = smoothstep(1.0, 1.8, edge);
  // The turn carries brick b of course k (b = 0, 1 along x) onto brick 1 - b of course 3 - k:
  // the pair shares one key (its smaller id), so both bricks draw the same height and tint.
  const int b = (brick % 2 + 2) % 2;
  const std::uint64_t id = std::uint64_t(std::min(b + 2 * course, (1 - b) + 2 * (3 - course)));
  const double n = fbm(x, y, 11, /*symmetry=*/2);
  const double h = 0.18 + 0.08 * n + bevel * (0.62 + 0.08 * random01(id, 3) + 0.12 * (n - 0.5));
  const double tint = 0.75 + 0.35 * random01(id, 5);
  std::array<double, 3> brick_col{0.42 * tint, 0.12 * tint, 0.07 * tint};
  std::array<double, 3> mortar{0.35 + 0.1 * n, 0.33 + 0.1 * n, 0.30 + 0.1 * n};
  std::array<double, 3> a;
  for (int i = 0; i < 3; ++i) a[i] = mortar[i] + bevel * (brick_col[i] * (0.8 + 0.4 * n) - mortar[i]);
  return {std::clamp(h, 0.0, 1.0), a};
}

// Plain weave (the paper's classic): 4 warp and 4 weft threads per tile, over-under. The tile maps
// onto itself turned by 90 degrees about its corner (tiling.symmetry = 4; DESIGN 6: engine-made
// tile coordinates may turn by a quarter across a seam): R(x, y) = (-y, x) carries warp thread i
// (centre x = (i + 1/2) / 4) onto weft thread i and weft thread j onto warp thread 3 - j, over-under
// included. So what lies on a thread must turn with it:
// - the fibre (twist) lines: g(x + y) on the warp and g(x - y) on the weft, which the turn swaps
//   when g is even (cos; a sine would shift them half a stripe), with an integer frequency so that
//   the period survives x -> -x; their strength varies with a noise that turns with the tile (fbm
//   with symmetry 4);
// - the colour: by thread index, the same table for warp and weft and i <-> 3 - i symmetric:
//   threads 0 and 3 ochre, 1 and 2 blue, a gingham check. (Ochre warp on blue weft cannot be
//   4-fold: a quarter turn makes warp weft, so the colours would swap at a rotation seam.)
Sample weave(double x, double y) {
  constexpr int N = 4;
  const double half_width = 0.42;  // of a thread cell
  struct Thread { double height; int index; };
  auto thread = [&](double along, double across, int parity) {
    const double cell = across * N - 0.5;
    const int i = int(std::lround(cell));
    const double d = std::abs(cell - i) / half_width;
    const int index = ((i % N) + N) % N;
    if (d >= 1) return Thread{0.0, index};
    const double profile = std::sqrt(1 - d * d);
    const double undulation = 0.62 + 0.33 * std::cos(std::numbers::pi * (along * N - 0.5) + std::numbers::pi * (i + parity));
    return Thread{profile * undulation, index};
  };
  const Thread warp = thread(y, x, 0);
  const Thread weft = thread(x, y, 1);
  const bool on_warp = warp.height > weft.height;
  const double strength = 0.6 + 0.8 * fbm(x, y, 41, /*symmetry=*/4);  // about 0.6 .. 1.4
  const double fibre = 0.04 * strength * std::cos(kTau * 24 * (on_warp ? x + y : x - y));
  const double h = std::max(warp.height, weft.height);
  auto colour = [&](int index) {
    return index == 0 || index == N - 1 ? std::array<double, 3>{0.55, 0.45, 0.25} : std::array<double, 3>{0.15, 0.22, 0.45};
  };
  std::array<double, 3> a = on_warp ? colour(warp.index) : colour(weft.index);
  // In the gaps neither thread lies on top (both heights 0): the mean of the two threads' colours
  // there, which the turn keeps (it swaps the pair), where either one alone would swap.
  if (warp.height == weft.height)
    for (int c = 0; c < 3; ++c) a[c] = 0.5 * (colour(warp.index)[c] + colour(weft.index)[c]);
  const double shade = 0.35 + 0.65 * h;
  for (auto& c : a) c *= shade;
  return {std::clamp(0.05 + 0.9 * h + fibre * h, 0.0, 1.0), a};
}

// Crate panel with rivets: a raised frame, a recessed panel with a diagonal brace, domed rivets.
// The tile maps onto itself turned by 180 degrees about its centre, (x, y) -> (1 - x, 1 - y)
// (tiling.symmetry = 2): the frame, the x = y brace and the 3 rivets per side do by construction;
// the panel's noise is fbm with symmetry 2 (2-fold about the corner, so about the centre too: it
// is periodic), and the wood grain, cos(12 x + warp) per turn, stays put when the warp is odd
// under the turn (x -> -x flips 12 x): the odd part of another fbm.
Sample rivets(double x, double y) {
  const double frame = 0.1;
  const double ex = std::min(x, 1 - x), ey = std::min(y, 1 - y);
  const double border = std::min(ex, ey);
  const double on_frame = 1 - smoothstep(frame - 0.012, frame + 0.012, border);
  const double groove = smoothstep(0.0, 0.01, border);  // a narrow gap between neighbouring panels
  const double brace_d = std::abs(x - y) / std::numbers::sqrt2;
  const double on_brace = 1 - smoothstep(0.05, 0.07, brace_d);
  const double n = fbm(x, y, 21, /*symmetry=*/2);
  double h = 0.25 + 0.05 * n;
  h = std::max(h, 0.7 * on_brace + 0.25 * (1 - on_brace));
  h = h + on_frame * (0.8 - h);
  h *= 0.3 + 0.7 * groove;
  // Rivets: on the frame, 3 per side.
  double rivet = 0;
  for (int k = 0; k < 12; ++k) {
    const int side = k / 3, i = k % 3;
    const double t = 0.2 + 0.3 * i;
    const double px = side == 0 ? t : side == 1 ? t : side == 2 ? frame / 2 : 1 - frame / 2;
    const double py = side == 0 ? frame / 2 : side == 1 ? 1 - frame / 2 : t;
    const double r = std::hypot(x - px, y - py) / 0.032;
    if (r < 1) rivet = std::max(rivet, std::sqrt(1 - r * r));
  }
  if (rivet > 0) h = std::max(h, 0.8 + 0.2 * rivet);
  // fbm(1 - x, 1 - y) = fbm(-x, -y) (periodic); the difference of the two is odd under the turn.
  // Its spread is about sqrt(2) times one fbm's, hence 1.4 for the old grain's 2 x noise.
  const double grain_warp = 1.4 * (fbm(x, y, 23) - fbm(1 - x, 1 - y, 23));
  const double wood = 0.8 + 0.2 * std::cos(kTau * (12 * x + grain_warp));
  std::array<double, 3> a{0.35 * wood, 0.22 * wood, 0.1 * wood};
  if (on_frame > 0.5 || rivet > 0) a = {0.3 + 0.2 * n, 0.3 + 0.2 * n, 0.32 + 0.2 * n};
  return {std::clamp(h, 0.0, 1.0), a};
}

// Pebbles: a periodic Voronoi of 26 seeds; each cell a rounded dome, gaps filled with sand. The
// tile maps onto itself turned by 90 degrees about its corner (tiling.symmetry = 4), so a
// quarter-turn seam of engine-made coordinates continues the bed. The seed set is turn-invariant
// (so is then its Voronoi, and no pebble is cut at the edges of a fundamental domain: the cells
// are computed over the whole tile, never a quarter of it):
// - one seed on each 4-fold centre, the tile corner and the tile centre (an orbit of one). Left
//   empty, the centre would be where the 4 members of the nearest orbit meet: a pinwheel of 4
//   equal pebbles, the one thing that shows the symmetry at a glance; a pebble there is merely
//   squarish;
// - 6 random orbits of 4, p, R p, R^2 p, R^3 p with R(x, y) = (-y, x) (mod 1), thrown as darts
//   with a minimum spacing to every seed, an orbit's own members included (which keeps them away
//   from the turn centres, edge midpoints too, where an orbit would crowd 2 or 4 small pebbles).
// An orbit's members share the draws for size and grey, and the sand's noise is fbm with
// symmetry 4.
struct PebbleSeed {
  double x, y;
  int orbit;
};
std::vector<PebbleSeed> pebble_seeds() {
  constexpr int kOrbits = 6;
  constexpr double kSpacing = 0.14;  // tile units; 26 seeds average about 0.2 apart
  auto torus_distance = [](double ax, double ay, double bx, double by) {
    double dx = std::abs(ax - bx), dy = std::abs(ay - by);
    dx = std::min(dx, 1 - dx), dy = std::min(dy, 1 - dy);
    return std::hypot(dx, dy);
  };
  std::vector<PebbleSeed> seeds{{0.0, 0.0, 0}, {0.5, 0.5, 1}};
  for (std::uint64_t attempt = 0; int(seeds.size()) < 2 + 4 * kOrbits; ++attempt) {
    if (attempt == 100000) throw Error(ErrorId::InvalidValue, "pebbles", "cannot place the pebble seeds");
    std::array<PebbleSeed, 4> orbit;
    orbit[0] = {random01(attempt, 1), random01(attempt, 2), 2 + int(seeds.size() - 2) / 4};
    for (int q = 1; q < 4; ++q) orbit[q] = {1 - orbit[q - 1].y, orbit[q - 1].x, orbit[0].orbit};
    bool fits = true;
    for (int q = 0; q < 4 && fits; ++q) {
      for (int r = q + 1; r < 4; ++r) fits = fits && torus_distance(orbit[q].x, orbit[q].y, orbit[r].x, orbit[r].y) >= kSpacing;
      for (const PebbleSeed& s : seeds) fits = fits && torus_distance(orbit[q].x, orbit[q].y, s.x, s.y) >= kSpacing;
    }
    if (fits) seeds.insert(seeds.end(), orbit.begin(), orbit.end());
  }
  return seeds;
}
Sample pebbles(double x, double y) {
  static const std::vector<PebbleSeed> seeds = pebble_seeds();
  double f1 = 1e9, f2 = 1e9;
  int id = 0;
  for (const PebbleSeed& s : seeds)
    for (int ox = -1; ox <= 1; ++ox)
      for (int oy = -1; oy <= 1; ++oy) {
        const double d = std::hypot(x - (s.x + ox), y - (s.y + oy));
        if (d < f1) f2 = f1, f1 = d, id = s.orbit;
        else if (d < f2) f2 = d;
      }
  const double edge = (f2 - f1);  // 0 on the cell border
  const double size = 0.55 + 0.45 * random01(std::uint64_t(id), 7);
  const double dome = std::sqrt(std::clamp(edge / 0.09, 0.0, 1.0)) * size;
  const double n = fbm(x, y, 31, /*symmetry=*/4);
  const double sand = 0.1 + 0.1 * n;
  const double h = std::max(sand, 0.15 + 0.8 * dome);
  // Only 8 draws of grey (one per orbit), so neighbours often share one: the sand shows in every
  // gap (edge < 0.012, about 3 pixels wide at 256), else equal neighbours would merge into one
  // blob, and each stone is mottled by a (4-fold) noise so that equal draws do not look flat.
  const double grey = (0.3 + 0.4 * random01(std::uint64_t(id), 9)) * (0.85 + 0.3 * fbm(x, y, 37, /*symmetry=*/4));
  std::array<double, 3> stone{grey * 1.0, grey * 0.92, grey * 0.85};
  std::array<double, 3> sand_col{0.45 + 0.1 * n, 0.38 + 0.1 * n, 0.27 + 0.1 * n};
  return {std::clamp(h, 0.0, 1.0), h > sand + 0.02 && edge > 0.012 ? stone : sand_col};
}

void write_png16(const fs::path& path, const vdm::HeightField& field) {
  write_file_atomic_with(path, [&](const fs::path& temp) {
    auto out = OIIO::ImageOutput::create(temp.string());
    OIIO::ImageSpec spec(field.width(), field.height(), 1, OIIO::TypeDesc::UINT16);
    if (!out || !out->open(temp.string(), spec) || !out->write_image(OIIO::TypeDesc::FLOAT, field.values().data()) || !out->close())
      throw Error(ErrorId::ImageWrite, path.string(), "cannot write the height map");
  });
}

}  // namespace

int main(int argc, char** argv) {
  fs::path out_dir = "assets/textures";
  int size = 256;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--out")) out_dir = argv[i + 1];
    else if (!std::strcmp(argv[i], "--size")) size = std::max(16, std::atoi(argv[i + 1]));
  }
  struct Entry { const char* name; Pattern pattern; double depth; };
  // The depths match materials/<name>.toml, so the shipped normal maps agree with the bake.
  const Entry entries[] = {{"bricks", bricks, 0.06}, {"weave", weave, 0.08}, {"rivets", rivets, 0.04}, {"pebbles", pebbles, 0.07}};
  try {
    for (const Entry& e : entries) {
      // Supersampled 2x2 so that edges are antialiased (bilinear marching likes smooth fields).
      std::vector<float> h(std::size_t(size) * size);
      Image albedo(size, size, 3);
      for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i) {
          double sum = 0;
          std::array<double, 3> col{0, 0, 0};
          for (int sj = 0; sj < 2; ++sj)
            for (int si = 0; si < 2; ++si) {
              const Sample s = e.pattern((i + 0.25 + 0.5 * si) / size, (j + 0.25 + 0.5 * sj) / size);
              sum += s.height;
              for (int c = 0; c < 3; ++c) col[c] += s.albedo[c];
            }
          h[std::size_t(j) * size + i] = float(sum / 4);
          for (int c = 0; c < 3; ++c) albedo.at(i, j, c) = float(col[c] / 4);
        }
      const vdm::HeightField field(size, size, std::move(h));
      const std::string name = e.name;
      write_png16(out_dir / (name + "_height.png"), field);
      write_png8(out_dir / (name + "_albedo.png"), encode_srgb(albedo));
      write_png8(out_dir / (name + "_normal.png"), vdm::normal_map_from_height(field, e.depth));
      std::printf("mesotile-texgen: %s (%dx%d, wrap jump %.3f vs %.3f inside)\n", e.name, size, size,
                  vdm::check_wrap(field).edge_step, vdm::check_wrap(field).interior_step);
    }
  } catch (const Error& err) {
    std::fprintf(stderr, "%s\n", err.what());
    return 1;
  }
  return 0;
}
