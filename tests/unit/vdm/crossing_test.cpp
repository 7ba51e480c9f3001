// The bake's closed-form crossing inside bilinear cells (engine/vdm/src/crossing.h) against a
// brute-force fine march of the same gap g(s) = D(s) - delta(s), flat and curved rays, on random
// cells, across cell borders, and at tangent (grazing) contacts.
#include "crossing.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

using namespace mesotile::vdm::detail;

namespace {

// A periodic n x n map of delta values with the wrapped column and row appended (bake.cpp's layout).
struct TestField {
  int n = 4;
  std::vector<float> v;
  CellField cells() const { return CellField{v.data(), n + 1, Wrap(n), Wrap(n)}; }
  float at(long long i, long long j) const {
    const Wrap w(n);
    return v[std::size_t(w(j)) * std::size_t(n + 1) + std::size_t(w(i))];
  }
  // The bilinear field in double, as the reference marcher samples it.
  double sample(double px, double py) const {
    const double fx = std::floor(px), fy = std::floor(py);
    const double ax = px - fx, ay = py - fy;
    const long long i = (long long)fx, j = (long long)fy;
    const double top = at(i, j) + ax * (double(at(i + 1, j)) - at(i, j));
    const double bottom = at(i, j + 1) + ax * (double(at(i + 1, j + 1)) - at(i, j + 1));
    return top + ay * (bottom - top);
  }
};

TestField random_field(std::mt19937& rng, int n, double depth) {
  std::uniform_real_distribution<double> u(0.0, depth);
  TestField f;
  f.n = n;
  f.v.resize(std::size_t(n + 1) * (n + 1));
  std::vector<float> base(std::size_t(n) * n);
  for (float& x : base) x = float(u(rng));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) f.v[std::size_t(j) * (n + 1) + i] = base[std::size_t(j % n) * n + std::size_t(i % n)];
  return f;
}

double gap(const ArcRay& ray, const TestField& f, const PixelLine& l, double s) {
  return ray.depth(s) - f.sample(l.px0 + s * l.cx, l.py0 + s * l.cy);
}

// The first s in [a, b] with gap >= 0 by `steps` equal steps and bisection to 1e-15; NaN if none.
double brute_force(const ArcRay& ray, const TestField& f, const PixelLine& l, double a, double b, int steps) {
  double prev = a;
  if (gap(ray, f, l, a) >= 0.0) return a;
  for (int k = 1; k <= steps; ++k) {
    const double s = a + (b - a) * k / steps;
    if (gap(ray, f, l, s) >= 0.0) {
      double lo = prev, hi = s;
      for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
        const double mid = 0.5 * (lo + hi);
        (gap(ray, f, l, mid) >= 0.0 ? hi : lo) = mid;
      }
      return hi;
    }
    prev = s;
  }
  return std::nan("");
}

// The ray's arc angles tabled as the bake tables them, every 0.01 tile units of arc (fine enough
// for the table's series at |c| <= 2; the bake's step is half a pixel).
ArcAngles angles_for(const ArcRay& ray, double s_max) {
  return ray.c == 0.0 ? ArcAngles() : ArcAngles(ray.R, 0.01, int(s_max / 0.01) + 3);
}

}  // namespace

TEST(Crossing, ArcAnglesAndTheRaysDerivativesMatchLibm) {
  const double ds = 0.5 / 256;
  for (double c : {0.5, -0.5, 2.0, -2.0, 0.0078}) {
    for (double theta : {0.2, 0.9, 1.5}) {
      const ArcRay ray(theta, c);
      const ArcAngles angles(ray.R, ds, 400);
      for (double s : {0.0, 0.3 * ds, 17.49 * ds, 100.5 * ds, 250.0 * ds}) {
        double sa = 0, ca = 0;
        angles.at(s, sa, ca);
        EXPECT_NEAR(sa, std::sin(s / ray.R), 2e-16) << s;
        EXPECT_NEAR(ca, std::cos(s / ray.R), 2e-16) << s;
        if (std::isinf(ray.depth(s + 1e-4)) || std::isinf(ray.depth(s)) || ray.depth(s + 1e-4) < -1e300) continue;
        const ArcRay::Local l = ray.local(s, angles);
        EXPECT_NEAR(l.d, ray.depth(s), 1e-13 * (1 + std::abs(l.d)));
        EXPECT_NEAR(l.t, ray.distance(s), 1e-13 * (1 + l.t));
        const double h = 1e-5;
        if (s >= h) {
          EXPECT_NEAR(l.d1, (ray.depth(s + h) - ray.depth(s - h)) / (2 * h), 1e-6 * (1 + std::abs(l.d1)));
          EXPECT_NEAR(2 * l.d2, (ray.depth(s + h) - 2 * ray.depth(s) + ray.depth(s - h)) / (h * h), 1e-3 * (1 + std::abs(l.d2)));
          EXPECT_NEAR(l.dt, (ray.distance(s + h) - ray.distance(s - h)) / (2 * h), 1e-6 * (1 + l.dt));
        }
      }
    }
  }
}

TEST(Crossing, MatchesABruteForceMarchOnRandomBilinearCells) {
  // Random 4x4 periodic fields, lines in any direction across 1 to 3 pixels (so 1 to 6 cells, the
  // border cases of the DDA included), flat and curved rays (|c| up to 2 tile units^-1, many times
  // the bake's curvature per pixel). The brute force takes 20000 steps and bisects; where it
  // finds a crossing the solver must find the same s (to 1e-9) and t; where the solver finds one
  // the brute force stepped over, the gap must be >= 0 there (a real, thin crossing).
  std::mt19937 rng(20261220);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double depth = 0.06;
  const double pixels = 4.0;  // per tile unit of arc: a 4-pixel tile
  int checked = 0, crossings = 0, thin = 0, curved = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    const TestField f = random_field(rng, 4, depth);
    const double phi = 2 * std::numbers::pi * uni(rng);
    const double cs[] = {0.0, 0.5, -0.5, 2.0, -2.0};
    const double c = cs[trial % 5];
    const double theta = 0.15 + 1.4 * uni(rng);
    const ArcRay ray(theta, c);
    const PixelLine line{4 * uni(rng) - 0.5, 4 * uni(rng) - 0.5, std::cos(phi) * pixels, std::sin(phi) * pixels};
    // A segment from where the ray is still above: start at s = a with D(a) small.
    const double ds = 0.5 / pixels;
    const double a = ds * std::floor(2 * uni(rng));
    const double b = a + (1.0 + 2.0 * uni(rng)) / pixels;
    // Stay inside the shell and before a concave asymptote.
    if (c > 0 && b / ray.R >= std::numbers::pi - 2 * theta) continue;
    if (c < 0 && b / ray.R >= 0.9 * theta) continue;
    if (!(gap(ray, f, line, a) < 0.0)) continue;
    const ArcAngles angles = angles_for(ray, b + ds);
    const Crossing x = first_crossing(ray, angles, f.cells(), line, a, b);
    const double bf = brute_force(ray, f, line, a, b, 20000);
    ++checked;
    curved += c != 0.0;
    if (bf == bf) {
      ++crossings;
      ASSERT_TRUE(x.s == x.s) << "trial " << trial << ": missed the crossing at " << bf;
      if (x.s < bf - 1e-9) {  // an earlier, thinner crossing the brute force stepped over
        ASSERT_GE(gap(ray, f, line, x.s), -1e-12) << "trial " << trial;
        ++thin;
      } else {
        ASSERT_NEAR(x.s, bf, 1e-9) << "trial " << trial << " theta " << theta << " c " << c;
      }
      ASSERT_NEAR(x.t, ray.distance(x.s), 1e-9 * (1 + x.t)) << "trial " << trial;
    } else if (x.s == x.s) {
      ASSERT_GE(gap(ray, f, line, x.s), -1e-12) << "trial " << trial << ": a crossing the brute force did not see";
      ++thin;
    }
  }
  EXPECT_GT(checked, 2000);
  EXPECT_GT(crossings, checked / 4);
  EXPECT_GT(curved, checked / 2);
  EXPECT_LT(thin, checked / 100) << "thin crossings are rare at 20000 steps";
  std::printf("checked %d, crossings %d (curved rays %d), thin crossings only the solver saw %d\n", checked, crossings, curved, thin);
}

TEST(Crossing, TangentAndGrazingContacts) {
  // A flat ray along the diagonal of one cell (p = (u, u), so delta = v00 + (bx + by) u + bxy u^2
  // with bxy > 0): g = -v00 + (cot(theta) - bx - by) u - bxy u^2, whose vertex at u = 1/2 is
  // bxy / 4 - v00. A crossing of width 2 sqrt(eps / bxy) when the vertex is at +eps, none at -eps.
  const double bx = 0.05, by = 0.05, bxy = 0.4;
  const ArcRay ray(std::atan(1.0 / (bx + by + bxy)), 0.0);  // cot(theta) = bx + by + bxy
  const PixelLine line{0.0, 0.0, 1.0, 1.0};
  for (double eps : {1e-6, 1e-9, 1e-12, -1e-12, -1e-9, -1e-6}) {
    TestField f;
    f.n = 4;
    f.v.assign(25, 0.5f);
    // Corners in double then float: recompute the vertex from the float values.
    const float v00 = float(bxy / 4 - eps), v10 = float(v00 + bx), v01 = float(v00 + by);
    const float v11 = float(double(v10) + v01 - v00 + bxy);
    f.v[0] = v00, f.v[1] = v10, f.v[5] = v01, f.v[6] = v11;
    const double B = (double(v10) - v00) + (double(v01) - v00), C = double(v11) - v10 - v01 + v00;
    const double g1 = ray.cot - B;
    const double top = -double(v00) + g1 * g1 / (4 * C);  // the true vertex value
    const Crossing x = first_crossing(ray, ArcAngles(), f.cells(), line, 0.0, 0.9);
    if (top > 0) {
      const double expected = (g1 - std::sqrt(g1 * g1 - 4 * C * v00)) / (2 * C);
      ASSERT_TRUE(x.s == x.s) << eps;
      EXPECT_NEAR(x.s, expected, 1e-12 + 1e-3 * std::sqrt(top / C)) << eps;
    } else {
      EXPECT_FALSE(x.s == x.s) << eps << ": found " << x.s;
    }
  }
  // Curved rays grazing a random cell: shift the cell's four values by one constant so that the
  // gap's maximum over the piece is +eps or -eps (found by a fine search), then solve.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  int grazing = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    TestField f = random_field(rng, 4, 0.06);
    const double c = trial % 2 ? 1.5 : -1.5, theta = 0.4 + 1.1 * uni(rng);
    const ArcRay curved(theta, c);
    const double phi = 2 * std::numbers::pi * uni(rng);
    // Inside cell (1, 1): start at its centre, half a pixel's travel either way stays inside.
    const PixelLine l{1.5 - 0.4 * std::cos(phi), 1.5 - 0.4 * std::sin(phi), std::cos(phi) * 4, std::sin(phi) * 4};
    const double a = 0.0, b = 0.8 / 4;
    if (c < 0 && b / curved.R >= 0.9 * theta) continue;
    if (c > 0 && b / curved.R >= std::numbers::pi - 2 * theta) continue;
    // Where g peaks inside (a, b) (golden section on the fine maximum); skip monotone gaps.
    int best_k = 0;
    double best = -1e300;
    for (int k = 0; k <= 2000; ++k) {
      const double g = gap(curved, f, l, a + (b - a) * k / 2000);
      if (g > best) best = g, best_k = k;
    }
    if (best_k < 50 || best_k > 1950) continue;
    double lo = a + (b - a) * (best_k - 1) / 2000, hi = a + (b - a) * (best_k + 1) / 2000;
    for (int it = 0; it < 100; ++it) {
      const double m1 = lo + (hi - lo) * 0.382, m2 = lo + (hi - lo) * 0.618;
      (gap(curved, f, l, m1) < gap(curved, f, l, m2) ? lo : hi) = (gap(curved, f, l, m1) < gap(curved, f, l, m2) ? m1 : m2);
    }
    const double s_peak = 0.5 * (lo + hi), peak = gap(curved, f, l, s_peak);
    for (double eps : {1e-7, -1e-7}) {
      TestField g = f;
      // delta += peak - eps at cell (1, 1)'s corners (a constant shift of the bilinear patch).
      for (int j = 1; j <= 2; ++j)
        for (int i = 1; i <= 2; ++i) g.v[std::size_t(j) * 5 + i] = float(double(f.v[std::size_t(j) * 5 + i]) + peak - eps);
      const double shifted_peak = gap(curved, g, l, s_peak);  // eps up to float rounding of the shift
      if (std::abs(shifted_peak) < 2e-8) continue;            // the float shift ate eps
      if (!(gap(curved, g, l, a) < 0)) continue;
      const ArcAngles angles = angles_for(curved, b);
      const Crossing x = first_crossing(curved, angles, g.cells(), l, a, b);
      ++grazing;
      if (shifted_peak > 0) {
        const double bf = brute_force(curved, g, l, a, s_peak, 20000);
        ASSERT_TRUE(x.s == x.s) << "trial " << trial << " peak " << shifted_peak;
        ASSERT_TRUE(bf == bf);
        EXPECT_NEAR(x.s, bf, 1e-9 + 1e-3 * (s_peak - bf)) << "trial " << trial;
      } else {
        EXPECT_FALSE(x.s == x.s) << "trial " << trial << " peak " << shifted_peak << " found " << x.s;
      }
    }
  }
  EXPECT_GT(grazing, 100);
}

TEST(Crossing, LanesGiveTheScalarSolversBytes) {
  // first_crossings (the bake's crossings of one ray across a row's texels, in SIMD lanes) must
  // give first_crossing's s and t bit for bit, job by job: the lanes do its double operations in
  // the same order, and hand the rare paths to it. Two sets: the bake's setting (a 256-pixel map,
  // half-pixel walk steps, its curvatures, jobs of one step between walk samples, every lane on
  // the fast path but where a piece is long), and the coarse cells of the brute-force test above
  // (|c| up to 2, segments of 1 to 3 pixels: many pieces, the long-piece, tangent and off-table
  // fallbacks). 37 jobs a call: a partly filled last vector on every target.
  // Every SIMD target this CPU runs (AVX-512 8 lanes, AVX2 4, SSE4 2, ...), each through the
  // dispatch as the bake calls it.
  auto same = [](double x, double y) { return (x != x && y != y) || std::memcmp(&x, &y, sizeof x) == 0; };
  std::size_t jobs_checked = 0, with_crossing = 0, curved = 0;
  const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
  struct Restore {
    ~Restore() { hwy::SetSupportedTargetsForTest(0); }  // the CPU's own again, also after a failure
  } restore;
  for (const std::int64_t target : targets) {
    SCOPED_TRACE(hwy::TargetName(target));
    hwy::SetSupportedTargetsForTest(target);
    std::mt19937 rng(20261221);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    for (int set = 0; set < 2; ++set) {
      const int n = set == 0 ? 256 : 4;
      const double depth = 0.06;
      const TestField f = random_field(rng, n, depth);
      const double ds = 0.5 / n;
      const double cs[] = {0.0, 0.0078, -0.0078, 0.125, -0.125, 0.5, -0.5, 2.0, -2.0};
      for (int trial = 0; trial < 600; ++trial) {
        const double c = cs[trial % (set == 0 ? 7 : 9)];
        const double theta = set == 0 ? 1.5358 * (1 - std::pow(1 - (1 + trial / 7 % 7) / 7.0, 2)) : 0.15 + 1.4 * uni(rng);
        const ArcRay ray(theta, c);
        const double phi = 2 * std::numbers::pi * uni(rng);
        const PixelLine line{0.0, n * uni(rng) - 0.5, std::cos(phi) * n, std::sin(phi) * n};
        const ArcAngles angles = c == 0.0 ? ArcAngles() : ArcAngles(ray.R, ds, 600);
        std::vector<CrossingJob> jobs;
        for (int j = 0; j < 37; ++j) {
          const double p0 = n * uni(rng) - 0.5;
          int k = 1 + int(uni(rng) * 2);
          if (set == 0) {  // the walk's interval: the first step whose end is at or below the surface
            const PixelLine own{p0, line.py0, line.cx, line.cy};
            k = 1;
            while (k < 500 && gap(ray, f, own, k * ds) < 0.0) ++k;
          }
          const double aa = (k - 1) * ds, bb = set == 0 ? k * ds : aa + (1.0 + 2.0 * uni(rng)) / n;
          if (c > 0 && bb / ray.R >= std::numbers::pi - 2 * theta) continue;  // inside the shell
          if (c < 0 && bb / ray.R >= 0.9 * theta) continue;                    // before the asymptote
          jobs.push_back({p0, aa, bb, 0});
        }
        const int count = int(jobs.size());
        std::vector<double> s(jobs.size()), t(jobs.size());
        first_crossings(ray, angles, f.cells(), line, jobs.data(), count, s.data(), t.data());
        for (int j = 0; j < count; ++j) {
          const CrossingJob& q = jobs[std::size_t(j)];
          const PixelLine own{q.px0, line.py0, line.cx, line.cy};
          const Crossing x = first_crossing(ray, angles, f.cells(), own, q.a, q.b);
          ASSERT_TRUE(same(x.s, s[std::size_t(j)]) && same(x.t, t[std::size_t(j)]))
              << "set " << set << " trial " << trial << " job " << j << ": " << x.s << " " << s[std::size_t(j)] << ", " << x.t
              << " " << t[std::size_t(j)];
          ++jobs_checked;
          with_crossing += x.s == x.s;
          curved += c != 0.0;
        }
      }
    }
  }
  EXPECT_GT(targets.size(), 0u);
  EXPECT_GT(jobs_checked, 30000u * targets.size());
  EXPECT_GT(with_crossing, jobs_checked / 2);
  EXPECT_GT(curved, jobs_checked / 2);
  std::printf("targets %zu, jobs %zu, with a crossing %zu, curved %zu\n", targets.size(), jobs_checked, with_crossing, curved);
}
