// The closed-form crossing of crossing.h.
#include "crossing.h"

#include <algorithm>
#include <limits>

namespace mesotile::vdm::detail {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// floor without libm (x86-64's baseline has no rounding instruction): truncation, minus one below.
inline double fast_floor(double x) {
  const double t = double((long long)x);
  return t - (x < t ? 1.0 : 0.0);
}
}  // namespace

ArcAngles::ArcAngles(double R, double ds, int samples) : inv_R_(1.0 / R), ds_(ds), inv_ds_(1.0 / ds) {
  // The series below is exact to double for |e| <= 0.02 (its next term e^9 / 9! < 1e-21); coarser
  // tables (tiny maps, huge curvature) use libm throughout.
  if (0.5 * ds / R > 0.02) samples = 0;
  sin_.resize(std::size_t(std::max(samples, 0)));
  cos_.resize(sin_.size());
  for (std::size_t k = 0; k < sin_.size(); ++k) {
    const double a = double(k) * ds / R;
    sin_[k] = std::sin(a);
    cos_[k] = std::cos(a);
  }
}

void ArcAngles::at(double s, double& sin_a, double& cos_a) const {
  const double kf = fast_floor(s * inv_ds_ + 0.5);
  if (!(kf >= 0.0 && kf < double(sin_.size()))) {  // off the table (not on the walk's samples)
    sin_a = std::sin(s * inv_R_), cos_a = std::cos(s * inv_R_);
    return;
  }
  const std::size_t k = std::size_t(kf);
  const double e = (s - kf * ds_) * inv_R_, e2 = e * e;
  // |e| <= ds / 2R <= 0.02 (the constructor): the next terms are below 1e-21.
  constexpr double s3 = 1.0 / 6, s5 = 1.0 / 120, s7 = 1.0 / 5040, c2 = 0.5, c4 = 1.0 / 24, c6 = 1.0 / 720;
  const double se = e * (1.0 - e2 * (s3 - e2 * (s5 - e2 * s7)));
  const double ce = 1.0 - e2 * (c2 - e2 * (c4 - e2 * c6));
  sin_a = sin_[k] * ce + cos_[k] * se;
  cos_a = cos_[k] * ce - sin_[k] * se;
}

double first_quadratic_root(double g0, double g1, double g2, double L) {
  // No root when the end is below zero too, unless a falling parabola peaks above zero in between
  // (a double crossing inside the piece): most pieces without a root end here, without a sqrt.
  if (g0 + L * (g1 + L * g2) < 0.0 && !(g2 < 0.0 && g1 > 0.0 && g1 < -2.0 * g2 * L)) return kNaN;
  double best = kNaN;
  auto consider = [&](double u) {
    if (u > 0.0 && u <= L && !(u >= best)) best = u;
  };
  if (g2 == 0.0) {
    if (g1 > 0.0) consider(-g0 / g1);
    return best;
  }
  const double disc = g1 * g1 - 4.0 * g2 * g0;
  if (disc < 0.0) return kNaN;  // g2 < 0 and the vertex stays below zero
  // The numerically stable pair (no cancellation): q = -(g1 + sign(g1) sqrt(disc)) / 2, roots
  // q / g2 and g0 / q.
  const double q = -0.5 * (g1 + std::copysign(std::sqrt(disc), g1));
  consider(q / g2);
  if (q != 0.0) consider(g0 / q);
  return best;
}

namespace {

// A curved ray on one cell's piece: delta = A + B u + C u^2 for u in [0, L] (u = s - s0), g(0) < 0
// not yet known. Sub-pieces of at most 0.002 R of arc (the bake's half-pixel steps are shorter
// than that on its curvatures; the tests' coarse cells are not), each solved on the Taylor model
// of D at its start, the root then polished by Newton on the exact D. Where the model has no root
// but its maximum is within the model's error of zero (a tangent), the exact gap's maximum decides.
Crossing curved_piece(const ArcRay& ray, const ArcAngles& angles, double s0, double L, double A, double B, double C) {
  const double cabs = std::abs(ray.c);
  const int parts = L * cabs <= 0.002 ? 1 : int(std::ceil(L * cabs / 0.002));
  auto exact = [&](double u, double& g, double& dg, ArcRay::Local& e) {
    e = ray.local(s0 + u, angles);
    g = e.d - (A + u * (B + u * C));
    dg = e.d1 - (B + 2.0 * u * C);
  };
  // Newton from u on the exact gap, kept in [lo, hi]; t from the last evaluation to first order.
  // A step of h leaves an error of about |g''| h^2 / (2 g') (g'' from the model, 2 g2): once that
  // is below 1e-15 there is no need to evaluate again (one evaluation, mostly).
  auto polish = [&](double u, double lo, double hi, double g2) -> Crossing {
    ArcRay::Local e;
    double g = 0, dg = 0, at = u;
    for (int it = 0; it < 8; ++it) {
      exact(u, g, dg, e);
      at = u;
      if (!(dg > 0.0)) break;  // flat or falling: keep u
      const double h = g / dg;
      u = std::clamp(u - h, lo, hi);
      if (std::abs(g2) * h * h <= 1e-15 * dg) break;
    }
    return {s0 + u, e.t + e.dt * (u - at)};
  };
  for (int p = 0; p < parts; ++p) {
    const double u0 = L * p / parts, u1 = p + 1 == parts ? L : L * (p + 1) / parts, l = u1 - u0;
    const ArcRay::Local D = ray.local(s0 + u0, angles);
    // delta about u0: A0 + B0 v + C v^2, v = u - u0.
    const double A0 = A + u0 * (B + u0 * C), B0 = B + 2.0 * u0 * C;
    const double g0 = D.d - A0, g1 = D.d1 - B0, g2 = D.d2 - C;
    if (g0 >= 0.0) return {s0 + u0, D.t};
    // The model's error over [0, l]: |D^(3)| <= 6 sin(theta) |C| / (R^2 S^4) (csc has third
    // derivative -csc cot (6 csc^2 - 1)), with |C| + l / R for C's change over the sub-piece and
    // twice that for S's, times l^3 / 6.
    const double inv_S = D.inv_S;
    const double bound = 2.0 * ray.st * (std::abs(D.C) + l * cabs) * cabs * cabs * inv_S * inv_S * inv_S * inv_S * l * l * l;
    const double v = first_quadratic_root(g0, g1, g2, l);
    if (v == v) {
      // Below 1e-10 of a tile of error in s (t is stored in float: 3e-9 at the least t of the
      // bake's depths) the model's root and its t (to second order) stand.
      const double slope = g1 + 2.0 * g2 * v;
      if (bound <= 1e-10 * slope) return {s0 + u0 + v, D.t + v * (D.dt + v * D.t2)};
      return polish(u0 + v, u0, u1, g2);
    }
    // No root in the model. A tangent within the model's error: the exact maximum, from the
    // model's vertex by Newton on g' = 0 (g'' from the model), decides.
    if (g2 < 0.0) {
      const double vv = -g1 / (2.0 * g2);
      if (vv > 0.0 && vv < l && g0 + vv * (g1 + vv * g2) >= -2.0 * bound) {
        double u = u0 + vv, g = 0, dg = 0;
        ArcRay::Local e;
        for (int it = 0; it < 6; ++it) {
          exact(u, g, dg, e);
          u = std::clamp(u - dg / (2.0 * g2), u0, u1);
        }
        exact(u, g, dg, e);
        if (g >= 0.0) {
          // The first root lies in (u0, u], where the gap rises to its peak: bisect on the exact gap.
          double lo = u0, hi = u;
          for (int it = 0; it < 60 && hi - lo > 1e-15 * (1.0 + s0 + hi); ++it) {
            const double mid = 0.5 * (lo + hi);
            double gm = 0, dm = 0;
            exact(mid, gm, dm, e);
            (gm >= 0.0 ? hi : lo) = mid;
          }
          ArcRay::Local eh;
          double gh = 0, dh = 0;
          exact(hi, gh, dh, eh);
          return {s0 + hi, eh.t};
        }
      }
    }
  }
  return {kNaN, kNaN};
}

}  // namespace

Crossing first_crossing(const ArcRay& ray, const ArcAngles& angles, const CellField& field, const PixelLine& line, double a,
                      double b) {
  const double cx = line.cx, cy = line.cy;
  const double inv_cx = line.inv_cx, inv_cy = line.inv_cy;
  // The next pixel-grid line crossed after s0 along one axis (p = p0 + s v): the DDA's step.
  auto next_border = [](double p0, double v, double inv_v, double s0) {
    if (v == 0.0) return std::numeric_limits<double>::infinity();
    const double p = p0 + s0 * v;
    const double border = v > 0.0 ? fast_floor(p) + 1.0 : -fast_floor(-p) - 1.0;
    double s = (border - p0) * inv_v;
    if (!(s > s0)) s = (border + (v > 0.0 ? 1.0 : -1.0) - p0) * inv_v;
    return s;
  };
  double s0 = a;
  for (int piece = 0; piece < 1 << 20 && s0 <= b; ++piece) {
    const double s1 = std::min(b, std::min(next_border(line.px0, cx, inv_cx, s0), next_border(line.py0, cy, inv_cy, s0)));
    // The cell of the piece: the one holding its midpoint (the field is continuous across borders,
    // so a rounding sliver on the wrong side changes nothing).
    const double sm = 0.5 * (s0 + s1);
    const double fxm = fast_floor(line.px0 + sm * cx), fym = fast_floor(line.py0 + sm * cy);
    const float* r0 = field.values + std::size_t(field.wrap_y((long long)fym)) * std::size_t(field.stride) +
                      std::size_t(field.wrap_x((long long)fxm));
    const float* r1 = r0 + field.stride;
    const double v00 = r0[0], v10 = r0[1], v01 = r1[0], v11 = r1[1];
    const double bx = v10 - v00, by = v01 - v00, bxy = v11 - v10 - v01 + v00;
    const double fx = line.px0 + s0 * cx - fxm, fy = line.py0 + s0 * cy - fym;
    // delta along the piece: A + B u + C u^2, u = s - s0.
    const double A = v00 + bx * fx + by * fy + bxy * fx * fy;
    const double B = (bx + bxy * fy) * cx + (by + bxy * fx) * cy;
    const double C = bxy * cx * cy;
    const double L = s1 - s0;
    if (ray.c == 0.0) {
      // Flat: D is linear, so the gap is exactly this quadratic.
      const double g0 = s0 * ray.cot - A;
      if (g0 >= 0.0) return {s0, s0 * ray.inv_st};
      const double u = first_quadratic_root(g0, ray.cot - B, -C, L);
      if (u == u) return {s0 + u, (s0 + u) * ray.inv_st};
    } else {
      const Crossing x = curved_piece(ray, angles, s0, L, A, B, C);
      if (x.s == x.s) return x;
    }
    if (s1 >= b) break;
    s0 = s1;
  }
  return {kNaN, kNaN};
}

}  // namespace mesotile::vdm::detail
