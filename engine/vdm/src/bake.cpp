// The VDM bake. DESIGN section 3, in two marchers:
// * march_reference: the formulas evaluated at fixed steps of t, bisection at the crossing.
// * the production bake: one walk per (texel, azimuth, curvature slice) along the line of the
//   azimuth, sampling the height field every `march_step` pixels of arc, resolves all polar angles
//   at once (their hits are ordered by theta) and, on convex slices, finds the largest angle that
//   hits as the largest angle under which the texel sees the surface; empty space is skipped with
//   exact max-height bounds over 4- and 16-pixel cells; the crossing between two samples is solved
//   in closed form per bilinear cell (crossing.h), queued per ray and solved across a row's texels
//   in SIMD lanes (first_crossings). The comment above `using detail::ArcRay` derives it.
#include <mesotile/core/error.h>
#include <mesotile/vdm/bake.h>

#include "crossing.h"
#include "theta_max_search.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <limits>
#include <mutex>
#include <numbers>
#include <sstream>
#include <thread>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- The production bake: one walk per (texel, azimuth, curvature) resolves every polar angle.
//
// A ray's arc position s grows with t, so each ray is a function depth = D(s) over the line from
// the texel along the azimuth. Solving the DESIGN 3 circles for the radial line at alpha = s |c|
// through the circle's centre (law of sines in the triangle entry point, centre, ray point):
//   flat:    D = s / tan(theta),                           t = s / sin(theta)
//   convex:  D = R (1 - sin(theta) / sin(theta + alpha)),  t = R sin(alpha) / sin(theta + alpha)
//   concave: D = R (sin(theta) / sin(theta - alpha) - 1),  t = R sin(alpha) / sin(theta - alpha)
// dD/dtheta has the sign of -sin(alpha): at every s a larger angle is shallower. So the first hits
// are ordered by theta, and one walk along the line, sampling the height field every `march_step`
// pixels of arc, resolves the polar angles in increasing order, each at the first sample where
// delta(s) <= D_theta(s); the crossing is then solved per bilinear cell (crossing.h). A convex ray leaves
// the shell at alpha = pi - 2 theta (a miss); the largest angle that still hits is the largest
// angle Theta(s) under which the entry point sees a surface point (arc s, depth delta(s)):
//   tan Theta = rho sin(alpha) / (1 - rho cos(alpha)),  rho = 1 - c delta(s)   (convex),
// at most pi/2 - alpha/2 (delta = 0), which ends the search.
using detail::ArcRay;

using detail::Wrap;

// Empty-space skipping: per cell of `cell` pixels, the highest height over the cell and its 8
// neighbours (periodic). Every point within reach_pixels() of a point in the cell has its bilinear
// footprint inside those 9 cells, so a ray segment of that length whose depth stays below
// depth * (1 - that height) cannot hit, and its samples are skipped. Exact, not a heuristic.
// With slopes: the largest |delta(i+1, j) - delta(i, j)| and |delta(i, j+1) - delta(i, j)| over
// the same 9 cells bound the bilinear field's slope there (a bilinear derivative is a convex
// combination of neighbour differences), which gives the Lipschitz skip of the walk.
struct SkipGrid {
  int cell = 8, shift = 3, gw = 0, gh = 0;  // cell = 1 << shift pixels
  Wrap wrap_x, wrap_y;
  std::vector<float> min_delta;         // depth * (1 - max H) over the 3x3 cells, rounded down to float
  std::vector<float> slope_x, slope_y;  // depth per pixel, rounded up
  SkipGrid(const HeightField& f, double depth, int cell_shift)
      : cell(1 << cell_shift), shift(cell_shift), wrap_x(f.width()), wrap_y(f.height()) {
    gw = (f.width() + cell - 1) / cell;
    gh = (f.height() + cell - 1) / cell;
    const std::size_t cells = std::size_t(gw) * gh;
    std::vector<float> top(cells, 0.0f), cx(cells, 0.0f), cy(cells, 0.0f);
    auto index = [&](int i, int j) { return std::size_t(wrap_y(j) / cell) * gw + std::size_t(wrap_x(i) / cell); };
    for (int j = 0; j < f.height(); ++j)
      for (int i = 0; i < f.width(); ++i) {
        top[index(i, j)] = std::max(top[index(i, j)], f.at(i, j));
        const float sx = float(depth * std::abs(double(f.at(i + 1, j)) - f.at(i, j)));
        const float sy = float(depth * std::abs(double(f.at(i, j + 1)) - f.at(i, j)));
        for (std::size_t c : {index(i, j), index(i + 1, j)}) cx[c] = std::max(cx[c], sx);  // the pair touches both cells
        for (std::size_t c : {index(i, j), index(i, j + 1)}) cy[c] = std::max(cy[c], sy);
      }
    min_delta.assign(cells, 0.0f);
    slope_x.assign(cells, 0.0f);
    slope_y.assign(cells, 0.0f);
    for (int cj = 0; cj < gh; ++cj)
      for (int ci = 0; ci < gw; ++ci) {
        float h = 0.0f, sx = 0.0f, sy = 0.0f;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const std::size_t src = std::size_t((cj + dj + gh) % gh) * gw + (ci + di + gw) % gw;
            h = std::max(h, top[src]), sx = std::max(sx, cx[src]), sy = std::max(sy, cy[src]);
          }
        const std::size_t dst = std::size_t(cj) * gw + ci;
        min_delta[dst] = std::nextafter(float(depth * (1.0 - h)), -1.0f);
        slope_x[dst] = sx * 1.0001f + 1e-9f;
        slope_y[dst] = sy * 1.0001f + 1e-9f;
      }
  }
  double reach_pixels() const { return cell - 1.5; }
  // The cell of pixel coordinates p = x * width - 0.5 (DeltaField's convention).
  std::size_t at_pixel(float px, float py) const {
    const float qx = px + 0.5f, qy = py + 0.5f;
    const int i = int(qx) - (qx < 0.0f), j = int(qy) - (qy < 0.0f);
    return std::size_t(wrap_y(j) >> shift) * gw + std::size_t(wrap_x(i) >> shift);  // a shift: the walk's hottest index
  }
};

// The walk's view of the height field: delta = depth (1 - H) in float, with wrapped columns and one
// row appended so the second texel of a bilinear sample never wraps, and power-of-two masks
// instead of a modulo where the map allows. Coordinates are in pixels (p = x * width - 0.5, the
// HeightField::sample convention). The profile of the first fast bake showed HeightField::sample
// (double, a floating modulo per call) at 63% of the time.
struct DeltaField {
  int stride = 0;
  Wrap wrap_x, wrap_y;
  std::vector<float> v;
  // kExtraColumns wrapped columns appended, not one: the SIMD theta_max search reads a row's span
  // of pixels with two or four vector loads from the first lane's wrapped column (up to four
  // AVX-512 vectors, 64 floats), so a span across the map's edge needs no gather
  // (theta_max_search.h).
  static constexpr int kExtraColumns = 65;
  DeltaField(const HeightField& f, double depth)
      : stride(f.width() + kExtraColumns), wrap_x(f.width()), wrap_y(f.height()) {
    v.resize(std::size_t(stride) * (f.height() + 1));
    for (int j = 0; j <= f.height(); ++j)
      for (int i = 0; i < stride; ++i) v[std::size_t(j) * stride + i] = float(depth * (1.0 - double(f.at(i, j))));
  }
  float sample(float px, float py) const {
    // floor without libm: truncation, minus one below zero (at a negative whole number this picks
    // the texel to the left with weight 1, the same value).
    const int ix = int(px) - (px < 0.0f), iy = int(py) - (py < 0.0f);
    const float ax = px - float(ix), ay = py - float(iy);
    const float* r0 = v.data() + std::size_t(wrap_y(iy)) * stride + wrap_x(ix);
    const float* r1 = r0 + stride;
    const float top = r0[0] + ax * (r0[1] - r0[0]);
    const float bottom = r1[0] + ax * (r1[1] - r1[0]);
    return top + ay * (bottom - top);
  }
  // The same in double (theta_max's finish).
  double sample(double px, double py) const {
    auto floor = [](double v) { return double((long long)v) - (v < double((long long)v) ? 1.0 : 0.0); };  // no libm
    const double fx = floor(px), fy = floor(py);
    const double ax = px - fx, ay = py - fy;
    const float* r0 = v.data() + std::size_t(wrap_y((long long)fy)) * stride + std::size_t(wrap_x((long long)fx));
    const float* r1 = r0 + stride;
    const double top = r0[0] + ax * (double(r0[1]) - r0[0]);
    const double bottom = r1[0] + ax * (double(r1[1]) - r1[0]);
    return top + ay * (bottom - top);
  }
};

// One curvature slice's rays, sampled at s_k = k * ds.
struct Slice {
  double c = 0, R = 0;
  std::vector<ArcRay> rays;               // per polar angle
  std::vector<std::vector<float>> depth;  // per polar angle: D(s_k); +inf from the first sample where D >= m (a sure hit)
  std::vector<int> apex;                  // per polar angle: the deepest sample (rows rise to it, then fall)
  // Convex slices: every angle below theta_lo = asin(1 - m c) reaches depth m and surely hits; the
  // largest angle that hits is searched in [theta_lo, pi/2) up to sample search_end. search_rows
  // holds D of kSearchRays angles spread over that range (-inf out of the shell): the row of the
  // largest one at most the best angle seen bounds, from below, where a larger angle can be seen.
  static constexpr int kSearchRays = 64;
  bool search = false;
  double theta_lo = kHalfPi;
  double tan_lo = 0;  // tan(theta_lo)
  int search_end = -1;
  std::vector<float> sin_a, cos_a, vers_a;  // per sample: sin, cos and 1 - cos of alpha
  std::vector<double> bound_tan;            // per sample: tan(pi/2 - alpha/2), the most a point there can be seen under
  std::vector<float> bound_tan_up;          // the same rounded up to float (the SIMD search)
  std::vector<float> group_bounds;          // the SIMD search's (theta_max_search.h)
  std::vector<std::vector<float>> search_rows;
  std::vector<int> search_apex;
  std::vector<double> search_tan;  // tan of the search rays' angles
  std::vector<double> ray_tan;     // tan of the polar angles
  std::vector<double> deep;        // per polar angle: the arc where D reaches m (crossing.h)
  detail::ArcAngles angles;        // sin and cos of alpha at every sample (curved slices)
  int last(std::size_t i) const { return int(depth[i].size()) - 1; }
  // The largest search ray whose angle is at most atan(tan_theta).
  std::size_t search_index(double tan_theta, std::size_t from) const {
    while (from + 1 < search_tan.size() && search_tan[from + 1] <= tan_theta) ++from;
    return from;
  }
};

Slice make_slice(const std::vector<double>& thetas, double c, double m, double ds) {
  Slice sl;
  sl.c = c;
  sl.R = c == 0.0 ? 0.0 : 1.0 / std::abs(c);
  constexpr int kMaxSamples = 1 << 22;
  constexpr float kFloatInf = std::numeric_limits<float>::infinity();
  for (double theta : thetas) {
    const ArcRay ray(theta, c);
    sl.rays.push_back(ray);
    sl.ray_tan.push_back(std::tan(theta));
    std::vector<float> d;
    if (ray.st > 0.0)
      for (int k = 0; k < kMaxSamples; ++k) {
        const double v = ray.depth(k * ds);
        if (v >= m || k + 1 == kMaxSamples) {
          d.push_back(kFloatInf);
          break;
        }
        if (v == -kInf) break;  // out of the shell: a miss if nothing was hit before
        d.push_back(float(v));
      }
    if (d.empty()) d.push_back(kFloatInf);  // theta = 0: the hit is straight below the entry
    sl.apex.push_back(int(std::max_element(d.begin(), d.end()) - d.begin()));
    sl.depth.push_back(std::move(d));
    sl.deep.push_back(ray.st > 0.0 ? ray.deep_arc(m) : 0.0);
  }
  if (c > 0.0 && m > 0.0) {
    sl.search = true;
    sl.theta_lo = std::asin(std::max(0.0, 1.0 - m * c));
    sl.tan_lo = std::tan(sl.theta_lo);
    sl.search_end = int(std::min<double>(kMaxSamples - 1, std::ceil(sl.R * (std::numbers::pi - 2.0 * sl.theta_lo) / ds)));
    for (int k = 0; k <= sl.search_end; ++k) {
      const double a = k * ds / sl.R, h = std::sin(0.5 * a);
      sl.sin_a.push_back(float(std::sin(a)));
      sl.cos_a.push_back(float(std::cos(a)));
      sl.vers_a.push_back(float(2.0 * h * h));
      sl.bound_tan.push_back(k == 0 ? kInf : 1.0 / std::tan(0.5 * a));
      const float up = float(sl.bound_tan.back());
      sl.bound_tan_up.push_back(double(up) < sl.bound_tan.back() ? std::nextafter(up, kFloatInf) : up);
    }
    detail::SearchSlice tables;
    tables.sin_a = sl.sin_a.data(), tables.cos_a = sl.cos_a.data(), tables.vers_a = sl.vers_a.data();
    tables.bound_tan = sl.bound_tan_up.data(), tables.search_end = sl.search_end;
    detail::search_group_bounds(tables, sl.group_bounds);
    for (int f = 0; f < Slice::kSearchRays; ++f) {
      const ArcRay ray(sl.theta_lo + (kHalfPi - sl.theta_lo) * f / Slice::kSearchRays, c);
      sl.search_tan.push_back(f == 0 ? -kInf : std::tan(ray.theta));  // the first row serves any angle from theta_lo
      std::vector<float> d(std::size_t(sl.search_end) + 1);
      for (int k = 0; k <= sl.search_end; ++k) d[std::size_t(k)] = std::nextafter(float(ray.depth(k * ds)), kFloatInf);
      sl.search_apex.push_back(int(std::max_element(d.begin(), d.end()) - d.begin()));
      sl.search_rows.push_back(std::move(d));
    }
  }
  if (c != 0.0) {
    std::size_t samples = std::size_t(std::max(0, sl.search_end)) + 2;
    for (const auto& d : sl.depth) samples = std::max(samples, d.size() + 2);
    sl.angles = detail::ArcAngles(sl.R, ds, int(samples));
  }
  return sl;
}


struct WalkResult {
  std::vector<double> distance;  // per polar angle
  std::vector<char> hit;
  // With `jobs` (a list per polar angle): the crossings the walk finds go there, tagged `tag`, to
  // be solved later in SIMD lanes (first_crossings); their distance entries hold 0 until then.
  std::vector<detail::CrossingJob>* jobs = nullptr;
  std::size_t tag = 0;
  double theta_max = kHalfPi;
  bool on_top = false;  // the texel sits on the field's highest point: every ray hits, theta_max pi/2
};

// Everything a walk reads.
struct Walker {
  const DeltaField& delta;
  const SkipGrid& fine;
  const SkipGrid& coarse;
  detail::CellField cells;  // the same values as `delta`, for crossing.h
  double ds = 0;        // tile units of arc per sample
  double pixels = 0;    // height-map pixels per tile unit
  int fine_reach = 0;   // samples a fine / coarse cell check covers
  int coarse_reach = 0;

  // The distance to the first s in (a, b] with D(s) >= delta(s): the closed-form crossing per
  // bilinear cell (crossing.h), on [a, min(b, where D reaches m)] (past that the float row is a
  // sure hit, and D may not be finite). None in double (a tangent the float walk saw): the end.
  double refine(const Slice& sl, std::size_t i, double a, double b, const detail::PixelLine& pl) const {
    const double end = std::max(a, std::min(b, sl.deep[i]));
    const detail::Crossing x = detail::first_crossing(sl.rays[i], sl.angles, cells, pl, a, end);
    return x.s == x.s ? x.t : sl.rays[i].local(end, sl.angles).t;
  }
  // refine, or its interval kept for later (WalkResult::jobs).
  void resolve(const Slice& sl, std::size_t i, double a, double b, const detail::PixelLine& pl, WalkResult& out) const {
    if (!out.jobs) {
      out.distance[i] = refine(sl, i, a, b, pl);
      return;
    }
    out.jobs[i].push_back({pl.px0, a, std::max(a, std::min(b, sl.deep[i])), out.tag});
  }
  // The distance of a crossing solved by first_crossings (s NaN: none, as in refine).
  static double crossing_distance(const Slice& sl, std::size_t i, double s, double t, double end) {
    return s == s ? t : sl.rays[i].local(end, sl.angles).t;
  }

  // Where a walk starts and how it moves, in height-map pixels (float: what the samples use).
  struct Line {
    double px0 = 0, py0 = 0, cx = 0, cy = 0;  // start; pixels per tile unit of arc
    float fx0 = 0, fy0 = 0, fcx = 0, fcy = 0;  // start; pixels per sample
  };
  Line line(double x, double y, double cphi, double sphi) const {
    Line l;
    l.px0 = x * pixels - 0.5, l.py0 = y * pixels - 0.5;
    l.cx = cphi * pixels, l.cy = sphi * pixels;
    l.fx0 = float(l.px0), l.fy0 = float(l.py0), l.fcx = float(l.cx * ds), l.fcy = float(l.cy * ds);
    return l;
  }

  // theta_max from the best sample of the search (k_best < 1: none above theta_lo, tan_best its
  // tangent). Between samples (the peak may sit on a crest between two): the best of the quarter
  // and half steps to either side, all true values of Theta (a fitted vertex overshoots at a
  // crest's kink).
  double finish_theta_max(const Slice& sl, const Line& l, double tan_best, int k_best) const {
    // Theta of the surface point at arc s and field depth dl, in tangent form: 1 - rho cos(alpha)
    // is written vers(alpha) + c dl cos(alpha), vers = sin^2 / (1 + cos) (its precision near
    // grazing); one atan at the end (atan2 where the denominator is not positive, alpha >= pi/2).
    double theta_other = 0.0;
    if (k_best >= 1) {
      const double s0 = k_best * ds;
      for (double f : {0.0, -0.5, -0.25, 0.25, 0.5}) {
        const double s = s0 + f * ds;
        const double dl = delta.sample(l.px0 + s * l.cx, l.py0 + s * l.cy);
        double sa = 0, ca = 0;
        sl.angles.at(s, sa, ca);
        const double cd = sl.c * dl;
        const double num = (1.0 - cd) * sa, den = sa * sa / (1.0 + ca) + cd * ca;
        if (den > 0.0) {
          if (num > tan_best * den) tan_best = num / den;
        } else {
          theta_other = std::max(theta_other, std::atan2(num, den));
        }
      }
    }
    return std::max(std::atan(tan_best), theta_other);
  }
  // The tangent the walk's float arithmetic gives at sample k (the SIMD search keeps the float).
  double seen_tan(const Slice& sl, const Line& l, int k) const {
    const float dk = delta.sample(l.fx0 + float(k) * l.fcx, l.fy0 + float(k) * l.fcy);
    const float cd = float(sl.c) * dk;
    const std::size_t a = std::size_t(k);
    return double((1.0f - cd) * sl.sin_a[a]) / double(sl.vers_a[a] + cd * sl.cos_a[a]);
  }

  // The first k in [k, stop] where the field reaches the ray, delta[k] <= row[k]; stop + 1 if none.
  // The walks' scans of the search's samples were most of their time (issue 14, HB3's profile), a
  // scalar compare and branch per sample: with SSE2 (x86-64's baseline) eight samples, then four,
  // take packed compares, one branch and a bit scan for the first one; the same k either way (the
  // same ordered <=).
  static int first_reaching(const float* delta, const float* row, int k, int stop) {
#if defined(__SSE2__)
    for (; k + 7 <= stop; k += 8) {
      const int reached = _mm_movemask_ps(_mm_cmple_ps(_mm_loadu_ps(delta + k), _mm_loadu_ps(row + k))) |
                          _mm_movemask_ps(_mm_cmple_ps(_mm_loadu_ps(delta + k + 4), _mm_loadu_ps(row + k + 4))) << 4;
      if (reached != 0) return k + std::countr_zero(unsigned(reached));
    }
    for (; k + 3 <= stop; k += 4) {
      const int reached = _mm_movemask_ps(_mm_cmple_ps(_mm_loadu_ps(delta + k), _mm_loadu_ps(row + k)));
      if (reached != 0) return k + std::countr_zero(unsigned(reached));
    }
#else
    while (k + 3 <= stop &&
           !((delta[k] <= row[k]) | (delta[k + 1] <= row[k + 1]) | (delta[k + 2] <= row[k + 2]) | (delta[k + 3] <= row[k + 3])))
      k += 4;
#endif
    for (; k <= stop; ++k)
      if (delta[k] <= row[k]) break;
    return k;
  }

  // Samples of a walk's line taken already (by the SIMD theta_max search, the same float
  // operations): delta of sample k at delta[k], k = 1 .. end.
  struct Taken {
    const float* delta = nullptr;
    int end = 0;
  };
  // One walk. `search`: also the theta_max search of a convex slice (else the caller runs it
  // across the row's texels, theta_max_search.h). `taken_in`: samples to scan before sampling.
  void walk(const Slice& sl, double x, double y, double cphi, double sphi, WalkResult& out, bool search = true,
            const Taken* taken_in = nullptr) const {
    const Taken taken = taken_in ? *taken_in : Taken{};
    const std::size_t n = sl.rays.size();
    out.distance.assign(n, 0.0);
    out.hit.assign(n, 0);
    out.theta_max = kHalfPi;
    out.on_top = false;
    const Line l = line(x, y, cphi, sphi);
    const double px0 = l.px0, py0 = l.py0;
    const detail::PixelLine pl{l.px0, l.py0, l.cx, l.cy};
    const double d0 = delta.sample(px0, py0);
    if (d0 <= 0.0) {  // on the highest point: every ray hits where it enters
      out.hit.assign(n, 1);
      out.on_top = true;
      return;
    }
    std::size_t i = 0;
    for (; i < n && sl.rays[i].st == 0.0; ++i) out.distance[i] = d0, out.hit[i] = true;  // straight down
    // The smallest unresolved angle's row of D and its last sample, in locals (the loop's tests
    // read them every sample; through the vectors they were reloaded after each store).
    const float* rows_i = nullptr;
    int last_i = -1;
    auto track = [&] {
      rows_i = i < n ? sl.depth[i].data() : nullptr;
      last_i = i < n ? sl.last(i) : -1;
    };
    track();
    const float fx0 = l.fx0, fy0 = l.fy0, fcx = l.fcx, fcy = l.fcy;
    const float slope_per_x = std::abs(fcx), slope_per_y = std::abs(fcy);  // pixels per sample along x and y
    const bool search_here = sl.search && search;
    bool searching = search_here;
    // The best angle seen, in tangent form (an update is one division; atan once at the end).
    double tan_best = sl.search ? sl.tan_lo : 0.0;
    float tan_best_f = float(tan_best);
    std::size_t search_f = 0;
    int k_best = -1;
    // The deepest ray that still matters, as a row of D per sample: the smallest unresolved angle,
    // or the searched angles above the best one seen, whichever is deeper. Every skip below proves
    // that the row stays above the surface.
    const float* row = nullptr;
    int row_end = -1, row_apex = 0;
    auto pick_row = [&] {
      row = nullptr, row_end = -1;
      if (i < n && (!searching || sl.ray_tan[i] <= tan_best)) {
        row = sl.depth[i].data(), row_end = sl.last(i), row_apex = sl.apex[i];
      } else if (searching) {
        search_f = sl.search_index(tan_best, search_f);
        row = sl.search_rows[search_f].data(), row_end = sl.search_end, row_apex = sl.search_apex[search_f];
      }
    };
    pick_row();
    auto row_max = [&](int a, int b) {  // rows rise to their apex, then fall
      b = std::min(b, row_end);
      return row_apex >= a && row_apex <= b ? row[row_apex] : std::max(row[a], row[b]);
    };
    int next_check = 0;
    int k_start = 1;
    if (!searching && taken.end >= 1) {
      // The samples are taken already (a load each, no bilinear sample): a plain scan for the
      // first sample where delta <= D of the smallest unresolved angle is cheaper than the skips,
      // which prove what it reads. The same first samples, so the same crossings.
      const float* const dl = taken.delta;
      int k = 1;
      while (i < n && k <= taken.end && k <= last_i) {
        const int stop = std::min(taken.end, last_i);
        k = first_reaching(dl, rows_i, k, stop);
        if (k > stop) break;
        const float dk = dl[k];
        while (dk <= rows_i[std::size_t(k)]) {  // angle i hits between samples k - 1 and k, maybe the next ones too
          resolve(sl, i, (k - 1) * ds, k * ds, pl, out);
          out.hit[i] = true;
          ++i;
          track();
          if (!rows_i || k > last_i) break;
        }
        ++k;
      }
      if (i == n) return;
      k_start = k;
      pick_row();
    }
    for (int k = k_start;; ++k) {
      // Angles whose rays left the shell before sample k missed, and every larger one with them.
      if (rows_i && k > last_i) {
        for (; i < n; ++i) out.distance[i] = miss_fill(sl.rays[i].theta, sl.c), out.hit[i] = false;
        track();
        pick_row();
      }
      if (searching && (k > sl.search_end || sl.bound_tan[std::size_t(k)] <= tan_best)) {
        searching = false;
        pick_row();
      }
      if (!row) break;
      const float px = fx0 + float(k) * fcx, py = fy0 + float(k) * fcy;
      const std::size_t cell = fine.at_pixel(px, py);
      if (k >= next_check) {
        if (k + coarse_reach <= row_end && row_max(k, k + coarse_reach) < coarse.min_delta[coarse.at_pixel(px, py)]) {
          k += coarse_reach;
          continue;
        }
        if (row_max(k, k + fine_reach) < fine.min_delta[cell]) {
          k += fine_reach;
          continue;
        }
        next_check = k + std::max(1, fine_reach / 2);  // deep enough to hit: sample (and Lipschitz-skip) a while
      }
      const float dk = delta.sample(px, py);
      bool resolved = false;
      while (rows_i && k <= last_i && dk <= rows_i[std::size_t(k)]) {
        resolve(sl, i, (k - 1) * ds, k * ds, pl, out);
        out.hit[i] = true;
        ++i;
        track();
        resolved = true;
      }
      if (searching) {
        const float cd = float(sl.c) * dk;
        const std::size_t a = std::size_t(k);
        const float num = (1.0f - cd) * sl.sin_a[a], den = sl.vers_a[a] + cd * sl.cos_a[a];
        if (num > tan_best_f * den) {
          tan_best = double(num) / double(den), tan_best_f = float(tan_best), k_best = k;
          resolved = true;
        }
      }
      if (resolved) {
        pick_row();
        if (!row || k > row_end) continue;
      }
      // Lipschitz skip (exact): within the fine cell's reach delta falls by at most `slope` per
      // sample, so every following sample where row + slope (j - k) stays below delta(k) is above
      // the surface without sampling the field.
      const float slope = slope_per_x * fine.slope_x[cell] + slope_per_y * fine.slope_y[cell];
      const int limit = std::min(k + fine_reach, row_end);
      int j = k;
      while (j < limit && row[j + 1] + slope * float(j + 1 - k) < dk) ++j;
      k = j;
    }
    if (search_here) out.theta_max = finish_theta_max(sl, l, tan_best, k_best);
  }
};

// The table's arrays are hundreds of MB at paper size: ask for transparent huge pages (Linux,
// where THP is "madvise") before they are first touched, so the zero-fill faults in 2 MB pages, not
// 4 kB ones, and the walks' writes, 8 planes apart, miss the TLB less. Only a hint.
template <typename T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
#if defined(__linux__)
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(v.data()) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(v.data() + n)) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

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

  const double m = p.depth * (1.0 - field.min_value());
  const double pixel = 1.0 / field.width();
  const DeltaField delta(field, p.depth);
  const SkipGrid fine(field, p.depth, 2), coarse(field, p.depth, 4);  // 4 and 16 pixels: the best pair by instruction count (callgrind)
  Walker walker{delta, fine, coarse, detail::CellField{delta.v.data(), delta.stride, delta.wrap_x, delta.wrap_y}};
  walker.ds = p.march_step * pixel;
  walker.pixels = field.width();
  walker.fine_reach = int(std::floor(fine.reach_pixels() / p.march_step));
  walker.coarse_reach = int(std::floor(coarse.reach_pixels() / p.march_step));
  std::vector<Slice> slices;
  for (int ci = 0; ci < dims.n_c; ++ci) slices.push_back(make_slice(table.theta, table.curvature[std::size_t(ci)], m, walker.ds));

  // One item: a texel row of one azimuth, every curvature slice (issue 14: the slices' walks
  // follow the same lines, so the convex slices' theta_max searches share each sample).
  const std::uint64_t items = std::uint64_t(dims.n_phi) * dims.ny;
  const std::uint64_t rays_per_item = std::uint64_t(dims.nx) * dims.n_theta * dims.n_c;
  std::atomic<std::uint64_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mutex;
  std::condition_variable finished;
  int running = 0;
  // The table's arrays (hundreds of MB at paper size) are zero-filled by this thread while the
  // workers already walk (the fill was a serial ~5% before them): until it is done they keep
  // their rows aside. 0: filling, 1: ready, 2: the fill failed (rows dropped).
  std::atomic<int> fill_state{0};
  std::condition_variable filled;

  // The SIMD search needs power-of-two wraps (masks in the lanes); other maps search in the walk.
  const bool simd_search = options.simd_theta_max_search && delta.wrap_x.pow2 && delta.wrap_y.pow2;
  const detail::SearchField search_field{delta.v.data(), delta.stride, field.width() - 1, field.height() - 1};
  std::vector<int> search_slices;  // the convex slices searched across a row's texels
  std::vector<detail::SearchSlice> search_params;
  for (int ci = 0; ci < dims.n_c; ++ci) {
    const Slice& sl = slices[std::size_t(ci)];
    if (!(sl.search && simd_search)) continue;
    search_slices.push_back(ci);
    search_params.push_back(detail::SearchSlice{sl.sin_a.data(), sl.cos_a.data(), sl.vers_a.data(), sl.bound_tan_up.data(),
                                                sl.search_end, float(sl.c), float(sl.tan_lo), sl.group_bounds.data()});
  }
  // The search's vectors: a group of texels per search, its samples kept for the walks.
  const int lanes = detail::search_lanes();
  const int group = search_slices.empty() ? dims.nx : lanes;
  // The samples kept reach as far as the search's and the walks' rows both do (the walks read
  // no further than their rows; the search may go much further on nearly flat convex slices).
  int max_search_end = 0, max_row = 0;
  for (const auto& sp : search_params) max_search_end = std::max(max_search_end, sp.search_end);
  for (const Slice& sl : slices)
    for (std::size_t i = 0; i < sl.depth.size(); ++i) max_row = std::max(max_row, sl.last(i));
  const std::size_t kept_stride = std::size_t(std::min(max_search_end, max_row)) + 1;
  const std::size_t nx = std::size_t(dims.nx), n_theta = std::size_t(dims.n_theta), n_c = std::size_t(dims.n_c);
  // An item's results, plane by plane as the table holds them: distance and coverage
  // [c][theta][x], theta_max [c][x] (each plane's nx values are consecutive in the table).
  const std::size_t item_rays = n_c * n_theta * nx, item_texels = n_c * nx;
  auto work = [&] {
    try {
      std::vector<float> row_distance(item_rays), row_theta_max(item_texels);
      std::vector<std::uint8_t> row_coverage(item_rays);
      std::vector<std::uint64_t> kept_items;
      std::vector<float> kept_distance, kept_theta_max;
      std::vector<std::uint8_t> kept_coverage;
      auto store = [&](std::uint64_t item, const float* d, const std::uint8_t* cov, const float* tm) {
        const int y = int(item % dims.ny);
        const int pi = int(item / dims.ny);
        for (int ci = 0; ci < dims.n_c; ++ci) {
          for (int ti = 0; ti < dims.n_theta; ++ti) {
            const std::size_t i = table.index(0, y, ti, pi, ci), j = (std::size_t(ci) * n_theta + std::size_t(ti)) * nx;
            std::copy(d + j, d + j + nx, table.distance.data() + i);
            std::copy(cov + j, cov + j + nx, table.coverage.data() + i);
          }
          std::copy(tm + std::size_t(ci) * nx, tm + std::size_t(ci + 1) * nx, table.theta_max.data() + table.theta_max_index(0, y, pi, ci));
        }
      };
      auto store_kept = [&] {
        if (fill_state.load(std::memory_order_acquire) == 1)
          for (std::size_t k = 0; k < kept_items.size(); ++k)
            store(kept_items[k], kept_distance.data() + k * item_rays, kept_coverage.data() + k * item_rays,
                  kept_theta_max.data() + k * item_texels);
        kept_items.clear(), kept_distance.clear(), kept_coverage.clear(), kept_theta_max.clear();
      };
      WalkResult r;
      // The row's crossings per (slice, polar angle), solved in SIMD lanes after its walks (the
      // scalar path, simd_theta_max_search false, solves each in its walk); tag: the texel.
      const bool batch_crossings = options.simd_theta_max_search;
      std::vector<std::vector<detail::CrossingJob>> jobs(n_c * n_theta);
      std::vector<double> job_s, job_t;
      std::vector<Walker::Line> lines(nx);
      std::vector<float> x0(nx), y0(nx), best_tan(search_slices.size() * nx);
      std::vector<int> best_k(search_slices.size() * nx);
      std::vector<char> on_top(nx);
      std::vector<float> kept_delta(std::size_t(lanes) * kept_stride);
      const detail::SearchSamples keep{kept_delta.data(), kept_stride};
      for (;;) {
        if (failed.load(std::memory_order_relaxed)) break;
        if (options.cancel && options.cancel->load(std::memory_order_relaxed)) break;
        const std::uint64_t item = next.fetch_add(1);
        if (item >= items) break;
        const int y = int(item % dims.ny);
        const int pi = int(item / dims.ny);
        const double cphi = std::cos(table.phi[std::size_t(pi)]), sphi = std::sin(table.phi[std::size_t(pi)]);
        for (int x = 0; x < dims.nx; ++x) {
          const Walker::Line l = walker.line(table.texel_x(x), table.texel_y(y), cphi, sphi);
          lines[std::size_t(x)] = l, x0[std::size_t(x)] = l.fx0, y0[std::size_t(x)] = l.fy0;
        }
        // Groups of one vector's texels: the convex slices' theta_max search across them, one SIMD
        // lane each, keeps its samples, which every slice's walk of those texels then reads.
        for (int g0 = 0; g0 < dims.nx; g0 += group) {
          const int gn = std::min(group, dims.nx - g0);
          int taken_end = 0;
          if (!search_slices.empty())
            taken_end = detail::search_theta_max(search_field, search_params.data(), int(search_params.size()), x0.data() + g0,
                                                 y0.data() + g0, lines[0].fcx, lines[0].fcy, gn, best_tan.data(), best_k.data(),
                                                 &keep);
          for (int ci = 0; ci < dims.n_c; ++ci) {
            const Slice& slice = slices[std::size_t(ci)];
            const bool row_search = slice.search && simd_search;
            for (int x = g0; x < g0 + gn; ++x) {
              const Walker::Taken taken{kept_delta.data() + std::size_t(x - g0) * kept_stride, taken_end};
              r.jobs = batch_crossings ? jobs.data() + std::size_t(ci) * n_theta : nullptr;
              r.tag = std::size_t(x);
              walker.walk(slice, table.texel_x(x), table.texel_y(y), cphi, sphi, r, !row_search, &taken);
              for (int ti = 0; ti < dims.n_theta; ++ti) {
                const std::size_t j = (std::size_t(ci) * n_theta + std::size_t(ti)) * nx + std::size_t(x);
                row_distance[j] = float(r.distance[std::size_t(ti)]);
                row_coverage[j] = r.hit[std::size_t(ti)] ? 1 : 0;
              }
              row_theta_max[std::size_t(ci) * nx + std::size_t(x)] = float(r.theta_max);
              on_top[std::size_t(x)] = r.on_top;  // the same for every slice (the texel's height)
            }
          }
          for (std::size_t q = 0; q < search_slices.size(); ++q) {
            const Slice& slice = slices[std::size_t(search_slices[q])];
            float* tm = row_theta_max.data() + std::size_t(search_slices[q]) * nx;
            for (int x = g0; x < g0 + gn; ++x) {
              const std::size_t xs = std::size_t(x);
              if (on_top[xs]) continue;  // pi/2 already
              const int kb = best_k[q * std::size_t(gn) + std::size_t(x - g0)];
              const double tan_best = kb >= 1 ? walker.seen_tan(slice, lines[xs], kb) : slice.tan_lo;
              tm[xs] = float(walker.finish_theta_max(slice, lines[xs], tan_best, kb));
            }
          }
        }
        // The row's crossings, one ray (slice, polar angle) at a time across its texels.
        for (int ci = 0; ci < dims.n_c; ++ci)
          for (int ti = 0; ti < dims.n_theta; ++ti) {
            std::vector<detail::CrossingJob>& jb = jobs[std::size_t(ci) * n_theta + std::size_t(ti)];
            if (jb.empty()) continue;
            const Slice& slice = slices[std::size_t(ci)];
            const Walker::Line& l0 = lines[0];  // a row's lines differ only in px0 (each job has its own)
            const detail::PixelLine pl{l0.px0, l0.py0, l0.cx, l0.cy};
            job_s.resize(jb.size()), job_t.resize(jb.size());
            detail::first_crossings(slice.rays[std::size_t(ti)], slice.angles, walker.cells, pl, jb.data(), int(jb.size()),
                                    job_s.data(), job_t.data());
            float* plane = row_distance.data() + (std::size_t(ci) * n_theta + std::size_t(ti)) * nx;
            for (std::size_t q = 0; q < jb.size(); ++q)
              plane[jb[q].tag] = float(Walker::crossing_distance(slice, std::size_t(ti), job_s[q], job_t[q], jb[q].b));
            jb.clear();
          }
        if (fill_state.load(std::memory_order_acquire) == 0) {
          kept_items.push_back(item);
          kept_distance.insert(kept_distance.end(), row_distance.begin(), row_distance.end());
          kept_coverage.insert(kept_coverage.end(), row_coverage.begin(), row_coverage.end());
          kept_theta_max.insert(kept_theta_max.end(), row_theta_max.begin(), row_theta_max.end());
        } else {
          if (!kept_items.empty()) store_kept();
          if (fill_state.load(std::memory_order_relaxed) == 1)
            store(item, row_distance.data(), row_coverage.data(), row_theta_max.data());
        }
        done.fetch_add(rays_per_item, std::memory_order_relaxed);
      }
      if (!kept_items.empty()) {
        std::unique_lock lock(mutex);
        filled.wait(lock, [&] { return fill_state.load() != 0; });
        lock.unlock();
        store_kept();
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
  {
    int state = 2;
    try {
      reserve_huge(table.distance, dims.samples());
      reserve_huge(table.coverage, dims.samples());
      table.distance.assign(dims.samples(), 0.0f);
      table.coverage.assign(dims.samples(), 0);
      table.theta_max.assign(dims.theta_max_samples(), float(kHalfPi));
      state = 1;
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
    std::lock_guard lock(mutex);
    fill_state.store(state, std::memory_order_release);
    filled.notify_all();
  }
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
