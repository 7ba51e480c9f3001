// The VDM bake. DESIGN section 3, in two marchers:
// * march_reference: the formulas evaluated at fixed steps of t, bisection at the crossing.
// * the production bake: the trajectory (s(t), depth(t)) of a ray depends on theta and c only, not
//   on the texel or the azimuth, so it is computed once per (theta, c) with adaptive steps (at most
//   `march_step` height-map pixels of arc and a quarter of the maximal depth per step) and every
//   texel and azimuth then only samples the height field along it; the crossing is refined by
//   Illinois regula falsi on the exact formulas (exact for a linear crossing, e.g. constant depth).
#include <mesotile/core/error.h>
#include <mesotile/vdm/bake.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <numbers>
#include <sstream>
#include <thread>

namespace mesotile::vdm {

RayPoint ray_point(double t, double theta, double c) {
  const double u = t * std::sin(theta);
  const double w = t * std::cos(theta);
  if (c == 0.0) return {u, w};
  if (c > 0.0) {  // convex: centre at depth R
    const double R = 1.0 / c;
    const double r = std::hypot(u, R - w);
    return {R * std::atan2(u, R - w), R - r};
  }
  const double R = -1.0 / c;  // concave: centre at height R
  const double r = std::hypot(u, R + w);
  return {R * std::atan2(u, R + w), r - R};
}

namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;

// How far a ray must travel: to depth m (the deepest point of the field) where that is reached
// (a guaranteed hit), else to where a convex ray leaves the shell (t = 2 R cos(theta)).
struct RayExtent {
  double t_end = 0;
  bool guaranteed_hit = true;
};

RayExtent ray_extent(double theta, double c, double m) {
  const double ct = std::cos(theta);
  if (m <= 0.0) return {0.0, true};
  if (c == 0.0) return {m / ct, true};
  if (c > 0.0) {
    const double R = 1.0 / c;
    if (R * (1.0 - std::sin(theta)) >= m) {
      const double disc = std::max(0.0, R * R * ct * ct - 2.0 * R * m + m * m);
      return {R * ct - std::sqrt(disc), true};
    }
    return {2.0 * R * ct, false};
  }
  const double R = -1.0 / c;
  return {-R * ct + std::sqrt(R * R * ct * ct + 2.0 * R * m + m * m), true};
}

// The d stored for a miss: the distance to the ray's deepest point in the shell, R cos(theta).
// It is smooth in theta and c, and at constant depth it is where the last hitting ray touches,
// so hit and fill meet continuously at theta_max (interpolation and the SVD stay well behaved).
double miss_fill(double theta, double c) { return c > 0.0 ? std::cos(theta) / c : 0.0; }

double depth_below(const HeightField& field, double depth, double x, double y) {
  return depth * (1.0 - field.sample(x, y));
}

// f(t) = ray depth - delta(position): >= 0 once the ray is inside the mesostructure.
struct RayFunction {
  const HeightField& field;
  double depth, x, y, theta, cphi, sphi, c;
  double operator()(double t) const {
    const RayPoint p = ray_point(t, theta, c);
    return p.depth - depth_below(field, depth, x + p.s * cphi, y + p.s * sphi);
  }
};

}  // namespace

RayResult march_reference(const HeightField& field, double depth, double x, double y, double theta, double phi,
                          double c, double step) {
  MESOTILE_ASSERT(step > 0.0, "reference march step");
  const RayFunction f{field, depth, x, y, theta, std::cos(phi), std::sin(phi), c};
  const double m = depth * (1.0 - field.min_value());
  const RayExtent extent = ray_extent(theta, c, m);
  double t_prev = 0.0, f_prev = f(0.0);
  if (f_prev >= 0.0) return {0.0, true};
  const long steps = std::max(1L, long(std::ceil(extent.t_end / step)));
  for (long k = 1; k <= steps; ++k) {
    const double t = k == steps ? extent.t_end : double(k) * step;
    double ft = f(t);
    if (k == steps && extent.guaranteed_hit) ft = std::max(ft, 0.0);  // depth m reached: rounding only
    if (ft >= 0.0) {
      double a = t_prev, b = t;
      for (int i = 0; i < 200 && b - a > 1e-13; ++i) {
        const double mid = 0.5 * (a + b);
        (f(mid) >= 0.0 ? b : a) = mid;
      }
      return {0.5 * (a + b), true};
    }
    t_prev = t;
    f_prev = ft;
  }
  return {miss_fill(theta, c), false};
}

namespace {

struct Trajectory {
  double theta = 0, c = 0;
  bool guaranteed_hit = true;
  std::vector<double> t, s, depth;
  std::vector<float> s_f, depth_f;  // float copies for the coarse march (the crossing is refined in double)
  // reach[k]: the last sample within SkipGrid::kReachPixels of arc travel from sample k.
  std::vector<std::uint32_t> reach;
  std::size_t apex = 0;  // the deepest sample (depth rises to it, then falls: convex rays)
  double max_depth(std::size_t a, std::size_t b) const {
    if (apex >= a && apex <= b) return depth[apex];
    return std::max(depth[a], depth[b]);
  }
};

// Empty-space skipping: per 8x8-pixel cell, the highest height over the cell and its 8
// neighbours (periodic). Every point within kReachPixels of a point in the cell has its bilinear
// footprint inside those 9 cells, so a ray segment of that length whose depth stays below
// depth * (1 - that height) cannot hit, and its samples are skipped. Exact, not a heuristic.
struct SkipGrid {
  static constexpr int kCell = 8;
  static constexpr double kReachPixels = kCell - 1.5;
  int width = 0, height = 0, gw = 0, gh = 0;
  std::vector<double> min_delta;  // depth * (1 - max H) over the 3x3 cells
  std::vector<float> min_delta_f;  // the same, rounded down to float (stays conservative)
  // Largest |delta(i+1, j) - delta(i, j)| and |delta(i, j+1) - delta(i, j)| (per pixel) over the 3x3
  // cells: the bilinear field's slope bounds there (a bilinear derivative is a convex
  // combination of neighbour differences), valid for every point within kReachPixels.
  std::vector<float> slope_x, slope_y;
  SkipGrid(const HeightField& f, double depth) : width(f.width()), height(f.height()) {
    gw = (width + kCell - 1) / kCell;
    gh = (height + kCell - 1) / kCell;
    std::vector<float> cell(std::size_t(gw) * gh, 0.0f);
    for (int j = 0; j < height; ++j)
      for (int i = 0; i < width; ++i) {
        float& c = cell[std::size_t(j / kCell) * gw + i / kCell];
        c = std::max(c, f.at(i, j));
      }
    min_delta.resize(cell.size());
    for (int cj = 0; cj < gh; ++cj)
      for (int ci = 0; ci < gw; ++ci) {
        float h = 0.0f;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) h = std::max(h, cell[std::size_t((cj + dj + gh) % gh) * gw + (ci + di + gw) % gw]);
        min_delta[std::size_t(cj) * gw + ci] = depth * (1.0 - h);
      }
    std::vector<float> cx(cell.size(), 0.0f), cy(cell.size(), 0.0f);
    for (int j = 0; j < height; ++j)
      for (int i = 0; i < width; ++i) {
        const std::size_t c = std::size_t(j / kCell) * gw + i / kCell;
        cx[c] = std::max(cx[c], float(depth * std::abs(double(f.at(i + 1, j)) - f.at(i, j))));
        cy[c] = std::max(cy[c], float(depth * std::abs(double(f.at(i, j + 1)) - f.at(i, j))));
        // the pair reaching into this cell from the left / above
        const std::size_t cl = std::size_t(j / kCell) * gw + ((i + 1) % width) / kCell;
        const std::size_t cu = std::size_t(((j + 1) % height) / kCell) * gw + i / kCell;
        cx[cl] = std::max(cx[cl], float(depth * std::abs(double(f.at(i + 1, j)) - f.at(i, j))));
        cy[cu] = std::max(cy[cu], float(depth * std::abs(double(f.at(i, j + 1)) - f.at(i, j))));
      }
    slope_x.assign(cell.size(), 0.0f);
    slope_y.assign(cell.size(), 0.0f);
    for (int cj = 0; cj < gh; ++cj)
      for (int ci = 0; ci < gw; ++ci)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const std::size_t src = std::size_t((cj + dj + gh) % gh) * gw + (ci + di + gw) % gw, dst = std::size_t(cj) * gw + ci;
            slope_x[dst] = std::max(slope_x[dst], cx[src] * 1.0001f + 1e-9f);
            slope_y[dst] = std::max(slope_y[dst], cy[src] * 1.0001f + 1e-9f);
          }
    min_delta_f.resize(min_delta.size());
    for (std::size_t k = 0; k < min_delta.size(); ++k)
      min_delta_f[k] = std::nextafter(float(min_delta[k]), -1.0f);
  }
  // The same cell from pixel coordinates p = x * width - 0.5 (DeltaField's convention).
  std::size_t cell_at_pixel(float px, float py) const {
    const float qx = px + 0.5f, qy = py + 0.5f;
    const int i = int(qx) - (qx < 0.0f), j = int(qy) - (qy < 0.0f);
    const int wi = ((i % width) + width) % width, wj = ((j % height) + height) % height;
    return std::size_t(std::min(gh - 1, wj / kCell)) * gw + std::min(gw - 1, wi / kCell);
  }
  double at(double x, double y) const {
    const double px = x * width, py = y * width;  // pixel units
    double wx = px - width * std::floor(px / width), wy = py - height * std::floor(py / height);
    const int ci = std::min(gw - 1, int(wx) / kCell), cj = std::min(gh - 1, int(wy) / kCell);
    return min_delta[std::size_t(cj) * gw + ci];
  }
};

// The coarse march's view of the height field (the profile showed HeightField::sample, in double
// with a floating modulo per call, at 63% of the bake): delta = depth (1 - H) in float, with one
// wrapped column and row appended so the second texel of a bilinear sample never wraps, and
// power-of-two masks instead of a modulo where the map allows. Coordinates are in pixels
// (p = x * width - 0.5, the HeightField::sample convention).
struct DeltaField {
  int w = 0, h = 0, stride = 0;
  bool pow2 = false;
  std::vector<float> v;
  DeltaField(const HeightField& f, double depth) : w(f.width()), h(f.height()), stride(f.width() + 1) {
    pow2 = (w & (w - 1)) == 0 && (h & (h - 1)) == 0;
    v.resize(std::size_t(stride) * (h + 1));
    for (int j = 0; j <= h; ++j)
      for (int i = 0; i <= w; ++i) v[std::size_t(j) * stride + i] = float(depth * (1.0 - double(f.at(i, j))));
  }
  int wrap_x(int i) const { return pow2 ? (i & (w - 1)) : ((i % w) + w) % w; }
  int wrap_y(int j) const { return pow2 ? (j & (h - 1)) : ((j % h) + h) % h; }
  float sample(float px, float py) const {
    // floor without libm: truncation, minus one below zero (at a negative whole number this picks
    // the texel to the left with weight 1, the same value).
    const int ix = int(px) - (px < 0.0f), iy = int(py) - (py < 0.0f);
    const float ax = px - float(ix), ay = py - float(iy);
    const int i = wrap_x(ix), j = wrap_y(iy);
    const float* r0 = v.data() + std::size_t(j) * stride + i;
    const float* r1 = r0 + stride;
    const float top = r0[0] + ax * (r0[1] - r0[0]);
    const float bottom = r1[0] + ax * (r1[1] - r1[0]);
    return top + ay * (bottom - top);
  }
};

Trajectory make_trajectory(double theta, double c, double m, double step_s, double step_depth, double pixel) {
  Trajectory tr;
  tr.theta = theta;
  tr.c = c;
  const RayExtent extent = ray_extent(theta, c, m);
  tr.guaranteed_hit = extent.guaranteed_hit;
  const double st = std::sin(theta), ct = std::cos(theta);
  double t = 0.0;
  for (;;) {
    const RayPoint p = ray_point(t, theta, c);
    tr.t.push_back(t);
    tr.s.push_back(p.s);
    tr.depth.push_back(p.depth);
    if (t >= extent.t_end) break;
    // Rates of arc position and depth along the ray (derivatives of the DESIGN 3 formulas).
    double ds = st, dd = ct;
    if (c != 0.0) {
      const double R = 1.0 / std::abs(c);
      const double u = t * st, w = t * ct;
      if (c > 0.0) {
        const double r2 = u * u + (R - w) * (R - w);
        ds = R * (st * (R - w) + u * ct) / r2;
        dd = ((R - w) * ct - u * st) / std::sqrt(r2);
      } else {
        const double r2 = u * u + (R + w) * (R + w);
        ds = R * R * st / r2;
        dd = (u * st + (R + w) * ct) / std::sqrt(r2);
      }
    }
    double dt = std::min(step_s / std::max(std::abs(ds), 1e-12), step_depth / std::max(std::abs(dd), 1e-12));
    dt = std::max(dt, 1e-9);
    t = t + dt >= extent.t_end || tr.t.size() > (std::size_t(1) << 22) ? extent.t_end : t + dt;
  }
  const std::size_t n = tr.t.size();
  tr.s_f.assign(tr.s.begin(), tr.s.end());
  tr.depth_f.assign(tr.depth.begin(), tr.depth.end());
  tr.apex = std::size_t(std::max_element(tr.depth.begin(), tr.depth.end()) - tr.depth.begin());
  tr.reach.resize(n);
  const double reach = SkipGrid::kReachPixels * pixel;
  std::size_t j = 0;
  for (std::size_t k = 0; k < n; ++k) {
    j = std::max(j, k);
    // Never past n - 2: the last sample is always evaluated (a guaranteed hit is forced there).
    while (j + 2 < n && tr.s[j + 1] - tr.s[k] <= reach) ++j;
    tr.reach[k] = std::uint32_t(j);
  }
  return tr;
}

RayResult march_trajectory(const Trajectory& tr, const HeightField& field, const DeltaField& delta, const SkipGrid& skip,
                           double depth, double x, double y, double cphi, double sphi) {
  const std::size_t n = tr.t.size();
  const RayFunction fn{field, depth, x, y, tr.theta, cphi, sphi, tr.c};
  // The crossing test in double at sample k (the old marcher's value, bit for bit).
  auto exact = [&](std::size_t k) {
    const double f = tr.depth[k] - depth_below(field, depth, x + tr.s[k] * cphi, y + tr.s[k] * sphi);
    return k + 1 == n && tr.guaranteed_hit ? std::max(f, 0.0) : f;
  };
  const float x0 = float(x * field.width() - 0.5), y0 = float(y * field.width() - 0.5);
  const float cx = float(cphi * field.width()), cy = float(sphi * field.width());
  const float* s_f = tr.s_f.data();
  const float* depth_f = tr.depth_f.data();
  const float ax = std::abs(cx), ay = std::abs(cy);  // |d pixel / d arc| along x and y
  const float margin = 1e-3f * float(depth);            // float error of the coarse test, with room
  std::size_t cell = 0;
  double f_prev = 0.0;
  bool have_prev = false;
  std::size_t next_check = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const float px = x0 + s_f[k] * cx, py = y0 + s_f[k] * cy;
    if (k >= next_check && k + 1 < n) {
      const std::size_t j = tr.reach[k];
      cell = skip.cell_at_pixel(px, py);
      if (j > k && tr.max_depth(k, j) < skip.min_delta_f[cell]) {
        k = j;  // samples k .. j cannot hit; continue after j
        have_prev = false;
        next_check = j + 1;
        continue;
      }
      next_check = j;  // deep enough to possibly hit: march sample by sample up to j, then check again
    }
    // Coarse test in float with a margin; a candidate is confirmed in double, so the bracket is
    // the one the double marcher finds.
    const float fc = depth_f[k] - delta.sample(px, py);
    if (fc < -margin && !(k + 1 == n && tr.guaranteed_hit)) {
      // Lipschitz skip (exact): up to reach[k], delta changes by at most `slope` per tile of arc,
      // so f(j) <= f(k) + (depth(j) - depth(k)) + slope (s(j) - s(k)): every following sample
      // where that bound stays below zero is above the surface without sampling the field.
      if (k >= next_check) cell = skip.cell_at_pixel(px, py);
      const float slope = ax * skip.slope_x[cell] + ay * skip.slope_y[cell];
      const float gap = -fc - margin;
      const std::size_t limit = std::min<std::size_t>(tr.reach[k], next_check > k ? next_check : tr.reach[k]);
      std::size_t j = k;
      while (j < limit && depth_f[j + 1] - depth_f[k] + slope * (s_f[j + 1] - s_f[k]) < gap) ++j;
      k = j;
      have_prev = false;
      continue;
    }
    const double f = exact(k);
    if (f >= 0.0) {
      if (k == 0) return {0.0, true};
      if (!have_prev) f_prev = std::min(exact(k - 1), -1e-300);
      double a = tr.t[k - 1], fa = f_prev, b = tr.t[k], fb = f;
      double t = b;
      int side = 0;
      for (int i = 0; i < 12; ++i) {
        if (fb - fa <= 0.0) break;
        t = b - fb * (b - a) / (fb - fa);
        if (!(t > a && t < b)) { t = std::clamp(t, a, b); break; }
        const double ft = fn(t);
        if (std::abs(ft) <= 1e-13 * (depth + 1.0)) break;
        if (ft < 0.0) {
          a = t, fa = ft;
          if (side == -1) fb *= 0.5;
          side = -1;
        } else {
          b = t, fb = ft;
          if (side == 1) fa *= 0.5;
          side = 1;
        }
        if (b - a < 1e-13) break;
      }
      return {t, true};
    }
    f_prev = f;
    have_prev = true;
  }
  return {miss_fill(tr.theta, tr.c), false};
}

// theta_max refinement grid of a convex slice: every angle up to asin(1 - m c) surely hits (the ray
// reaches depth R (1 - sin(theta)) >= m), so only [theta_lo, pi/2) is searched.
struct ThetaMaxGrid {
  double theta_lo = kHalfPi;
  std::vector<Trajectory> rays;  // angle theta_lo + (pi/2 - theta_lo) * f / kFine
  static constexpr int kFine = 64;
  double angle(int f) const { return theta_lo + (kHalfPi - theta_lo) * double(f) / kFine; }
};

void validate(const BakeParameters& p, const HeightField& field) {
  auto fail = [](const std::string& what, const std::string& expected) {
    throw Error(ErrorId::InvalidValue, "", "bake parameter " + what, expected);
  };
  if (field.width() <= 0) fail("height field is empty", "a height field");
  if (p.texels < 1 || p.polar_angles < 2 || p.azimuths < 1 || p.curvatures < 1) fail("count out of range", "texels >= 1, polar_angles >= 2, azimuths >= 1, curvatures >= 1");
  if (!(p.depth > 0.0)) fail("depth", "depth > 0");
  if (!(p.max_polar_angle_deg > 0.0 && p.max_polar_angle_deg < 90.0)) fail("max_polar_angle", "(0, 90) degrees");
  if (!(p.curvature_max >= 0.0) || p.depth * p.curvature_max >= 1.0) fail("curvature_max", "0 <= curvature_max < 1 / depth");
  if (!(p.march_step > 0.0)) fail("march_step", "> 0");
}

}  // namespace

std::uint64_t bake_ray_count(const TableDimensions& dims) { return dims.samples(); }

ViewDependentTable bake_table(const HeightField& field, const BakeParameters& p, const BakeOptions& options) {
  validate(p, field);
  const TableDimensions dims = table_dimensions(p, field.width(), field.height());
  check_memory_budget(dims, p.compression_rank, options.memory_budget_bytes);
  const auto start = std::chrono::steady_clock::now();

  ViewDependentTable table;
  table.dims = dims;
  table.aspect = field.aspect();
  table.depth = p.depth;
  table.max_polar_angle = p.max_polar_angle_deg * std::numbers::pi / 180.0;
  table.curvature_max = p.curvature_max;
  table.theta = polar_angle_samples(dims.n_theta, table.max_polar_angle);
  table.phi = azimuth_samples(dims.n_phi);
  table.curvature = curvature_samples(dims.n_c, p.curvature_max);
  table.distance.assign(dims.samples(), 0.0f);
  table.coverage.assign(dims.samples(), 0);
  table.theta_max.assign(dims.theta_max_samples(), float(kHalfPi));

  const double m = p.depth * (1.0 - field.min_value());
  const double pixel = 1.0 / field.width();
  const double step_s = p.march_step * pixel;
  const SkipGrid skip(field, p.depth);
  const DeltaField delta(field, p.depth);
  const double step_depth = std::max(m, 1e-9) / 4.0;
  std::vector<Trajectory> rays;  // [c][theta]
  std::vector<ThetaMaxGrid> grids(std::size_t(dims.n_c));
  for (int ci = 0; ci < dims.n_c; ++ci) {
    const double c = table.curvature[std::size_t(ci)];
    for (int ti = 0; ti < dims.n_theta; ++ti)
      rays.push_back(make_trajectory(table.theta[std::size_t(ti)], c, m, step_s, step_depth, pixel));
    if (c > 0.0 && m > 0.0) {
      ThetaMaxGrid& g = grids[std::size_t(ci)];
      g.theta_lo = std::asin(std::max(0.0, 1.0 - m * c));
      for (int f = 0; f < ThetaMaxGrid::kFine; ++f) g.rays.push_back(make_trajectory(g.angle(f), c, m, step_s, step_depth, pixel));
    }
  }

  const std::uint64_t items = std::uint64_t(dims.n_c) * dims.n_phi * dims.ny;  // one texel row each
  const std::uint64_t rays_per_item = std::uint64_t(dims.nx) * dims.n_theta;
  std::atomic<std::uint64_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mutex;
  std::condition_variable finished;
  int running = 0;

  auto work = [&] {
    try {
      for (;;) {
        if (failed.load(std::memory_order_relaxed)) break;
        if (options.cancel && options.cancel->load(std::memory_order_relaxed)) break;
        const std::uint64_t item = next.fetch_add(1);
        if (item >= items) break;
        const int y = int(item % dims.ny);
        const int pi = int(item / dims.ny % dims.n_phi);
        const int ci = int(item / (std::uint64_t(dims.ny) * dims.n_phi));
        const double cphi = std::cos(table.phi[std::size_t(pi)]), sphi = std::sin(table.phi[std::size_t(pi)]);
        const ThetaMaxGrid& grid = grids[std::size_t(ci)];
        for (int x = 0; x < dims.nx; ++x) {
          const double tx = table.texel_x(x), ty = table.texel_y(y);
          int last_hit = -1, first_miss = dims.n_theta;
          for (int ti = 0; ti < dims.n_theta; ++ti) {
            const Trajectory& tr = rays[std::size_t(ci) * dims.n_theta + ti];
            const RayResult r = march_trajectory(tr, field, delta, skip, p.depth, tx, ty, cphi, sphi);
            const std::size_t i = table.index(x, y, ti, pi, ci);
            table.distance[i] = float(r.distance);
            table.coverage[i] = r.hit ? 1 : 0;
            if (r.hit && first_miss == dims.n_theta) last_hit = ti;
            if (!r.hit && first_miss == dims.n_theta) first_miss = ti;
          }
          if (grid.rays.empty()) continue;  // flat or concave: every ray hits, theta_max = pi/2
          // Bracket [lo hits, hi misses] on the fine grid, narrowed by the coarse samples.
          int lo = 0, hi = ThetaMaxGrid::kFine;  // hi == kFine: "pi/2" (a virtual miss)
          const double span = kHalfPi - grid.theta_lo;
          if (last_hit >= 0 && table.theta[std::size_t(last_hit)] > grid.theta_lo)
            lo = std::clamp(int(std::floor((table.theta[std::size_t(last_hit)] - grid.theta_lo) / span * ThetaMaxGrid::kFine)), 0, ThetaMaxGrid::kFine - 1);
          if (first_miss < dims.n_theta)
            hi = std::clamp(int(std::ceil((table.theta[std::size_t(first_miss)] - grid.theta_lo) / span * ThetaMaxGrid::kFine)), lo + 1, ThetaMaxGrid::kFine);
          while (hi - lo > 1) {
            const int mid = (lo + hi) / 2;
            const RayResult r = march_trajectory(grid.rays[std::size_t(mid)], field, delta, skip, p.depth, tx, ty, cphi, sphi);
            (r.hit ? lo : hi) = mid;
          }
          const double theta_hit = grid.angle(lo);
          const double theta_miss = hi == ThetaMaxGrid::kFine ? kHalfPi : grid.angle(hi);
          table.theta_max[table.theta_max_index(x, y, pi, ci)] =
              float(hi == ThetaMaxGrid::kFine ? kHalfPi : 0.5 * (theta_hit + theta_miss));
        }
        done.fetch_add(rays_per_item, std::memory_order_relaxed);
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
    std::lock_guard lock(mutex);
    --running;
    finished.notify_all();
  };

  int threads = options.threads > 0 ? options.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  threads = int(std::min<std::uint64_t>(std::uint64_t(threads), std::max<std::uint64_t>(1, items)));
  std::vector<std::thread> pool;
  {
    std::lock_guard lock(mutex);
    running = threads;
  }
  for (int i = 0; i < threads; ++i) pool.emplace_back(work);
  const std::uint64_t total = bake_ray_count(dims);
  auto report = [&] {
    if (!options.progress) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    options.progress(BakeProgress{done.load(), total, elapsed});
  };
  {
    std::unique_lock lock(mutex);
    while (running > 0) {
      finished.wait_for(lock, std::chrono::milliseconds(100));
      lock.unlock();
      report();
      lock.lock();
    }
  }
  for (auto& t : pool) t.join();
  report();
  if (error) std::rethrow_exception(error);
  if (options.cancel && options.cancel->load()) throw Error(ErrorId::Cancelled, "", "bake cancelled");
  return table;
}

}  // namespace mesotile::vdm
