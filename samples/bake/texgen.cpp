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
// Periodic value noise with `cells` lattice cells per tile. `centrosymmetric`: the lattice point
// (i, j) and its 180-degree image (-i, -j) (mod cells) draw the same value, so that
// noise(-x, -y) = noise(x, y) (the smoothstep weights are symmetric too: s(1 - t) = 1 - s(t)); a
// tile that must map onto itself by 180 degrees (bricks: tiling.symmetry = 2) needs that.
double noise(double x, double y, int cells, std::uint64_t seed, bool centrosymmetric = false) {
  const double fx = x * cells, fy = y * cells;
  const int ix = int(std::floor(fx)), iy = int(std::floor(fy));
  const double ax = smoothstep(0, 1, fx - ix), ay = smoothstep(0, 1, fy - iy);
  auto v = [&](int i, int j) {
    i = ((i % cells) + cells) % cells, j = ((j % cells) + cells) % cells;
    if (centrosymmetric) {
      // The pair's lexicographically smaller member keys the draw: half the lattice keeps the
      // values it had without the option.
      const int mi = (cells - i) % cells, mj = (cells - j) % cells;
      if (mi < i || (mi == i && mj < j)) i = mi, j = mj;
    }
    return random01(seed, std::uint64_t(i), std::uint64_t(j));
  };
  const double top = v(ix, iy) + ax * (v(ix + 1, iy) - v(ix, iy));
  const double bottom = v(ix, iy + 1) + ax * (v(ix + 1, iy + 1) - v(ix, iy + 1));
  return top + ay * (bottom - top);
}
double fbm(double x, double y, std::uint64_t seed, bool centrosymmetric = false) {
  return 0.5 * noise(x, y, 8, seed, centrosymmetric) + 0.3 * noise(x, y, 16, seed + 1, centrosymmetric) +
         0.2 * noise(x, y, 32, seed + 2, centrosymmetric);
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
// made symmetric as well (brick_key, fbm's centrosymmetric lattice).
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
  const double n = fbm(x, y, 11, /*centrosymmetric=*/true);
  const double h = 0.18 + 0.08 * n + bevel * (0.62 + 0.08 * random01(id, 3) + 0.12 * (n - 0.5));
  const double tint = 0.75 + 0.35 * random01(id, 5);
  std::array<double, 3> brick_col{0.42 * tint, 0.12 * tint, 0.07 * tint};
  std::array<double, 3> mortar{0.35 + 0.1 * n, 0.33 + 0.1 * n, 0.30 + 0.1 * n};
  std::array<double, 3> a;
  for (int i = 0; i < 3; ++i) a[i] = mortar[i] + bevel * (brick_col[i] * (0.8 + 0.4 * n) - mortar[i]);
  return {std::clamp(h, 0.0, 1.0), a};
}

// Plain weave (the paper's classic): 4 warp and 4 weft threads per tile, over-under.
Sample weave(double x, double y) {
  constexpr int N = 4;
  const double half_width = 0.42;  // of a thread cell
  auto thread = [&](double along, double across, int index, double phase) {
    const double cell = across * N - 0.5;
    const int i = int(std::lround(cell));
    const double d = std::abs(cell - i) / half_width;
    if (d >= 1) return 0.0;
    const double profile = std::sqrt(1 - d * d);
    const double undulation = 0.62 + 0.33 * std::cos(std::numbers::pi * (along * N - 0.5) + std::numbers::pi * (i + index) + phase);
    return profile * undulation;
  };
  const double warp = thread(y, x, 0, 0.0);
  const double weft = thread(x, y, 1, 0.0);
  const double fibre = 0.04 * std::sin(kTau * 24 * (x + y)) * (warp > weft ? 1 : 0) + 0.04 * std::sin(kTau * 24 * (x - y)) * (weft >= warp ? 1 : 0);
  const double h = std::max(warp, weft);
  const bool on_warp = warp > weft;
  std::array<double, 3> a = on_warp ? std::array<double, 3>{0.55, 0.45, 0.25} : std::array<double, 3>{0.15, 0.22, 0.45};
  const double shade = 0.35 + 0.65 * h;
  for (auto& c : a) c *= shade;
  return {std::clamp(0.05 + 0.9 * h + fibre * h, 0.0, 1.0), a};
}

// Crate panel with rivets: a raised frame, a recessed panel with a diagonal brace, domed rivets.
Sample rivets(double x, double y) {
  const double frame = 0.1;
  const double ex = std::min(x, 1 - x), ey = std::min(y, 1 - y);
  const double border = std::min(ex, ey);
  const double on_frame = 1 - smoothstep(frame - 0.012, frame + 0.012, border);
  const double groove = smoothstep(0.0, 0.01, border);  // a narrow gap between neighbouring panels
  const double brace_d = std::abs(x - y) / std::numbers::sqrt2;
  const double on_brace = 1 - smoothstep(0.05, 0.07, brace_d);
  const double n = fbm(x, y, 21);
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
  const double wood = 0.8 + 0.2 * std::sin(kTau * (12 * x + 2 * n));
  std::array<double, 3> a{0.35 * wood, 0.22 * wood, 0.1 * wood};
  if (on_frame > 0.5 || rivet > 0) a = {0.3 + 0.2 * n, 0.3 + 0.2 * n, 0.32 + 0.2 * n};
  return {std::clamp(h, 0.0, 1.0), a};
}

// Pebbles: a periodic Voronoi of 24 seeds; each cell a rounded dome, gaps filled with sand.
Sample pebbles(double x, double y) {
  constexpr int kSeeds = 24;
  double f1 = 1e9, f2 = 1e9;
  int id = 0;
  for (int s = 0; s < kSeeds; ++s) {
    const double sx = random01(s, 1), sy = random01(s, 2);
    for (int ox = -1; ox <= 1; ++ox)
      for (int oy = -1; oy <= 1; ++oy) {
        const double d = std::hypot(x - (sx + ox), y - (sy + oy));
        if (d < f1) f2 = f1, f1 = d, id = s;
        else if (d < f2) f2 = d;
      }
  }
  const double edge = (f2 - f1);  // 0 on the cell border
  const double size = 0.55 + 0.45 * random01(std::uint64_t(id), 7);
  const double dome = std::sqrt(std::clamp(edge / 0.09, 0.0, 1.0)) * size;
  const double n = fbm(x, y, 31);
  const double sand = 0.1 + 0.1 * n;
  const double h = std::max(sand, 0.15 + 0.8 * dome);
  const double grey = 0.3 + 0.4 * random01(std::uint64_t(id), 9);
  std::array<double, 3> stone{grey * 1.0, grey * 0.92, grey * 0.85};
  std::array<double, 3> sand_col{0.45 + 0.1 * n, 0.38 + 0.1 * n, 0.27 + 0.1 * n};
  return {std::clamp(h, 0.0, 1.0), h > sand + 0.02 ? stone : sand_col};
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
