// The exact first crossing of a bake ray with the bilinear height field between two walk samples
// (engine/vdm/src/bake.cpp, docs/VDM.md "Bake"). Internal to engine/vdm; the unit tests use it.
//
// Along the walk's line the field is bilinear per cell (the square between four texel centres), so
// inside one cell delta restricted to the line is a quadratic in the arc position s. The segment
// between two samples is cut at the cells' borders (a DDA over the pixel grid, Amanatides & Woo
// 1987); in each piece the gap g(s) = D(s) - delta(s) is solved in closed form: exactly for a flat
// ray (D linear in s, so g is a quadratic), and for a curved one on the second-order Taylor model of
// D at the piece's start (a remainder of D^(3) L^3 / 6 over a piece of L <= half a pixel), polished by
// Newton steps on the exact D. D, D' and D'' come from the angle at the circle's centre through a
// table of sin/cos per walk sample and a short series for the rest: no libm call per evaluation.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <vector>

namespace mesotile::vdm::detail {

// A periodic pixel index over n pixels: a mask where n is a power of two, else a modulo.
struct Wrap {
  int n = 1;
  bool pow2 = true;
  explicit Wrap(int n_) : n(n_), pow2((n_ & (n_ - 1)) == 0) {}
  int operator()(long long i) const { return pow2 ? int(i & (n - 1)) : int(((i % n) + n) % n); }
};

// delta values of a periodic map with one wrapped column and row appended (bake.cpp's DeltaField):
// value (i, j) at values[j * stride + i], i < width + 1, j < height + 1.
struct CellField {
  const float* values = nullptr;
  int stride = 0;
  Wrap wrap_x{1}, wrap_y{1};
};

// sin and cos of alpha = s / R: a table at every sample s_k = k ds, and a series in the rest
// e = (s - s_k) / R, |e| <= ds / (2R), for sin e and cos e (to e^7: double precision).
class ArcAngles {
 public:
  ArcAngles() = default;
  ArcAngles(double R, double ds, int samples);
  void at(double s, double& sin_a, double& cos_a) const;
  // The table, for the lanes of first_crossings (the same arithmetic as at()).
  const double* sin_table() const { return sin_.data(); }
  const double* cos_table() const { return cos_.data(); }
  std::size_t size() const { return sin_.size(); }
  double inv_R() const { return inv_R_; }
  double ds() const { return ds_; }
  double inv_ds() const { return inv_ds_; }

 private:
  double inv_R_ = 0, ds_ = 0, inv_ds_ = 0;
  std::vector<double> sin_, cos_;
};

// A bake ray of DESIGN 3 as depth D(s) below the reference surface at arc position s (the law of
// sines in the circle, docs/VDM.md):
//   flat    D = s / tan(theta),                           t = s / sin(theta)
//   convex  D = R (1 - sin(theta) / sin(theta + alpha)),  t = R sin(alpha) / sin(theta + alpha)
//   concave D = R (sin(theta) / sin(theta - alpha) - 1),  t = R sin(alpha) / sin(theta - alpha)
// with alpha = s / R. Both curved cases: D' = sin(theta) C / S^2, D'' = -+ sin(theta) (S^2 + 2 C^2)
// / (R S^3) (convex -, concave +), S and C the sine and cosine of theta +- alpha.
struct ArcRay {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double theta = 0, c = 0, R = 0, st = 0, ct = 0;
  ArcRay(double theta_, double c_)
      : theta(theta_), c(c_), R(c_ == 0.0 ? 0.0 : 1.0 / std::abs(c_)), st(std::sin(theta_)), ct(std::cos(theta_)),
        inv_st(1.0 / st), cot(ct / st) {}
  double inv_st = 0, cot = 0;  // 1 / sin(theta), cos(theta) / sin(theta)
  // libm forms (the walk's tables). -inf once a convex ray has left the shell, +inf past a concave
  // ray's asymptote.
  double depth(double s) const {
    if (c == 0.0) return s * ct / st;
    const double a = s / R;
    if (c > 0.0) return a >= std::numbers::pi - 2.0 * theta ? -kInf : R * (1.0 - st / std::sin(theta + a));
    return a >= theta ? kInf : R * (st / std::sin(theta - a) - 1.0);
  }
  double distance(double s) const {
    if (c == 0.0) return s / st;
    const double a = s / R;
    return R * std::sin(a) / std::sin(c > 0.0 ? theta + a : theta - a);
  }
  // The arc position where D reaches m (+inf where it never does: a convex ray whose apex is
  // shallower). theta > 0.
  double deep_arc(double m) const {
    if (c == 0.0) return m * st / ct;
    if (c > 0.0) return R * (1.0 - st) >= m ? R * (std::asin(st / (1.0 - m / R)) - theta) : kInf;
    return R * (theta - std::asin(st / (1.0 + m / R)));
  }
  // D, D' and D'' / 2 at s, and the distance t with dt/ds = sin(theta) / S^2 (1 / sin(theta)
  // flat), through the table (no libm); the arc s must lie inside the shell.
  // t2 = t'' / 2 = -c sin(theta) C / S^3; inv_S and C: 1 / sin and cos of theta +- alpha (1, 0
  // flat).
  struct Local {
    double d = 0, d1 = 0, d2 = 0, t = 0, dt = 0, t2 = 0, inv_S = 1, C = 0;
  };
  Local local(double s, const ArcAngles& angles) const {
    if (c == 0.0) return {s * cot, cot, 0.0, s * inv_st, inv_st, 0.0, 1.0, 0.0};
    double sa = 0, ca = 0;
    angles.at(s, sa, ca);
    const double sign = c > 0.0 ? 1.0 : -1.0;
    const double S = st * ca + sign * ct * sa, C = ct * ca - sign * st * sa;
    const double inv = 1.0 / S, inv2 = inv * inv;
    const double d = c > 0.0 ? R * (1.0 - st * inv) : R * (st * inv - 1.0);
    const double d1 = st * C * inv2;
    const double d2 = -0.5 * c * st * (S * S + 2.0 * C * C) * inv2 * inv;  // c = sign / R
    return {d, d1, d2, R * sa * inv, st * inv2, -c * st * C * inv2 * inv, inv, C};
  }
};

// The walk's line in pixel coordinates: p(s) = (px0 + s cx, py0 + s cy) (p = x * width - 0.5).
// inv_cx, inv_cy: 1 / cx and 1 / cy (0 where those are 0), once per line, not per crossing.
struct PixelLine {
  double px0 = 0, py0 = 0, cx = 0, cy = 0;
  double inv_cx = 0, inv_cy = 0;
  PixelLine(double px0_, double py0_, double cx_, double cy_)
      : px0(px0_), py0(py0_), cx(cx_), cy(cy_), inv_cx(cx_ == 0.0 ? 0.0 : 1.0 / cx_), inv_cy(cy_ == 0.0 ? 0.0 : 1.0 / cy_) {}
};

// The first s in [a, b] where D(s) >= delta(s) on the bilinear field and the ray's distance t
// there, or s = NaN where there is none (a tangent the float walk saw and double does not).
// g(a) >= 0 gives a.
struct Crossing {
  double s = 0, t = 0;
};
Crossing first_crossing(const ArcRay& ray, const ArcAngles& angles, const CellField& field, const PixelLine& line, double a,
                      double b);

// The smallest u in (0, L] with g0 + g1 u + g2 u^2 >= 0, given g0 < 0; NaN where there is none.
double first_quadratic_root(double g0, double g1, double g2, double L);

// One crossing to solve: the line (px0 + s cx, py0 + s cy) on [a, b]; `tag` is the caller's.
struct CrossingJob {
  double px0 = 0, a = 0, b = 0;
  std::size_t tag = 0;
};
// first_crossing of one ray for `n` jobs at once, in SIMD lanes (Highway, dynamic dispatch): job j
// runs along line (jobs[j].px0 + s cx, py0 + s cy) (line's px0 is not read) on [jobs[j].a,
// jobs[j].b]; its s and t land in s_out[j], t_out[j], the same bytes as first_crossing's (the
// lanes do its double operations in the same order; crossing.cpp is built without fused
// multiply-add). A lane that needs one of first_crossing's rare paths (a piece over 0.002 R of
// arc, a tangent within the model's error, a point off the angle table, a long DDA) is handed to
// first_crossing itself.
void first_crossings(const ArcRay& ray, const ArcAngles& angles, const CellField& field, const PixelLine& line,
                     const CrossingJob* jobs, int n, double* s_out, double* t_out);

}  // namespace mesotile::vdm::detail
