// The closed-form crossing of crossing.h, and first_crossings: the same in SIMD lanes. Highway's
// dynamic dispatch compiles the lanes once per target (foreach_target.h re-includes this file);
// the scalar code below them is compiled once (HWY_ONCE). Built with -ffp-contract=off
// (engine/vdm/CMakeLists.txt): the lanes must round like the scalar code.
#include "crossing.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "crossing.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

HWY_BEFORE_NAMESPACE();
namespace mesotile::vdm::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Lanes of first_crossing (issue 14: the crossing was 39% of the bake, one ray at a time). Each
// lane runs the scalar code's double operations in its order (written out below, with the scalar
// expression each mirrors), so an active lane's s and t are first_crossing's bytes; a lane whose
// job ends (its crossing, or the interval's end) takes the next one. What the bake's rays almost never
// need (a piece longer than 0.002 R, the tangent test, libm off the angle table, over 64 pieces)
// marks the lane for first_crossing instead.
class CrossingLanes {
 public:
  using D = hn::ScalableTag<double>;
  using V = hn::Vec<D>;
  using M = hn::Mask<D>;
  static constexpr int kMaxLanes = int(HWY_MAX_BYTES / sizeof(double));  // the arrays below: one vector each

  CrossingLanes(const ArcRay& ray, const ArcAngles& angles, const CellField& field, const PixelLine& line)
      : ray_(ray), angles_(angles), field_(field), line_(line) {}

  // All n jobs, a piece of each lane's DDA per step; a lane whose job ends (a crossing, the
  // interval's end, or a rare path: `fallback`) takes the next job, so the lanes stay full.
  void run(const CrossingJob* jobs, int n, double* s_out, double* t_out, std::vector<int>& fallback) {
    const D d;
    const int lanes = int(hn::Lanes(d));
    const double kNaN = std::numeric_limits<double>::quiet_NaN();
    HWY_ALIGN double lp[kMaxLanes], ls[kMaxLanes], lb[kMaxLanes], act[kMaxLanes];
    int lj[kMaxLanes], lc[kMaxLanes];
    int next = 0;
    auto refill = [&](int i) {
      for (; next < n; ++next) {
        const CrossingJob& q = jobs[next];
        if (!(q.a <= q.b)) {  // first_crossing's loop does not start
          s_out[next] = t_out[next] = kNaN;
          continue;
        }
        lj[i] = next++, lc[i] = 0, lp[i] = q.px0, ls[i] = q.a, lb[i] = q.b, act[i] = 1.0;
        return;
      }
      lj[i] = -1, lc[i] = 0, lp[i] = 0.0, ls[i] = 0.0, lb[i] = 0.0, act[i] = 0.0;  // idle
    };
    for (int i = 0; i < lanes; ++i) refill(i);
    const V cx = hn::Set(d, line_.cx), cy = hn::Set(d, line_.cy), py0 = hn::Set(d, line_.py0);
    const V half = hn::Set(d, 0.5), one = hn::Set(d, 1.0), zero = hn::Zero(d), two = hn::Set(d, 2.0);
    const bool flat = ray_.c == 0.0;
    const V cot = hn::Set(d, ray_.cot), inv_st = hn::Set(d, ray_.inv_st);
    const V cabs = hn::Set(d, std::abs(ray_.c));
    const V nan = hn::Set(d, kNaN);
    HWY_ALIGN double v00a[kMaxLanes], v10a[kMaxLanes], v01a[kMaxLanes], v11a[kMaxLanes], fxa[kMaxLanes], fya[kMaxLanes];
    HWY_ALIGN double sa[kMaxLanes], ta[kMaxLanes], s1a[kMaxLanes], codes[kMaxLanes];
    for (;;) {
      bool any = false;
      for (int i = 0; i < lanes; ++i) any = any || lj[i] >= 0;
      if (!any) break;
      const V px0 = hn::Load(d, lp), bb = hn::Load(d, lb), s0 = hn::Load(d, ls);
      M active = hn::Gt(hn::Load(d, act), zero);
      V rs = nan, rt = nan;
      M fall = hn::Not(hn::FirstN(d, std::size_t(lanes)));  // none
      // s1 = min(b, min(next_border x, next_border y))
      const V s1 = hn::Min(bb, hn::Min(NextBorder(d, px0, line_.cx, line_.inv_cx, s0),
                                       NextBorder(d, py0, line_.cy, line_.inv_cy, s0)));
      const V sm = hn::Mul(half, hn::Add(s0, s1));
      const V fxm = FastFloor(d, hn::Add(px0, hn::Mul(sm, cx))), fym = FastFloor(d, hn::Add(py0, hn::Mul(sm, cy)));
      hn::Store(fxm, d, fxa);
      hn::Store(fym, d, fya);
      for (int i = 0; i < lanes; ++i) {
        if (act[i] == 0.0) {
          v00a[i] = v10a[i] = v01a[i] = v11a[i] = 0.0;
          continue;
        }
        const float* r0 = field_.values + std::size_t(field_.wrap_y((long long)fya[i])) * std::size_t(field_.stride) +
                          std::size_t(field_.wrap_x((long long)fxa[i]));
        const float* r1 = r0 + field_.stride;
        v00a[i] = r0[0], v10a[i] = r0[1], v01a[i] = r1[0], v11a[i] = r1[1];
      }
      const V v00 = hn::Load(d, v00a), v10 = hn::Load(d, v10a), v01 = hn::Load(d, v01a), v11 = hn::Load(d, v11a);
      const V bx = hn::Sub(v10, v00), by = hn::Sub(v01, v00);
      const V bxy = hn::Add(hn::Sub(hn::Sub(v11, v10), v01), v00);                // v11 - v10 - v01 + v00
      const V fx = hn::Sub(hn::Add(px0, hn::Mul(s0, cx)), fxm);                    // px0 + s0 * cx - fxm
      const V fy = hn::Sub(hn::Add(py0, hn::Mul(s0, cy)), fym);
      const V A = hn::Add(hn::Add(hn::Add(v00, hn::Mul(bx, fx)), hn::Mul(by, fy)), hn::Mul(hn::Mul(bxy, fx), fy));
      const V B = hn::Add(hn::Mul(hn::Add(bx, hn::Mul(bxy, fy)), cx), hn::Mul(hn::Add(by, hn::Mul(bxy, fx)), cy));
      const V C = hn::Mul(hn::Mul(bxy, cx), cy);
      const V L = hn::Sub(s1, s0);
      M found = hn::Not(hn::FirstN(d, std::size_t(lanes)));
      if (flat) {
        const V g0 = hn::Sub(hn::Mul(s0, cot), A);
        const M at_start = hn::And(active, hn::Ge(g0, zero));
        rs = hn::IfThenElse(at_start, s0, rs);
        rt = hn::IfThenElse(at_start, hn::Mul(s0, inv_st), rt);
        const V u = FirstQuadraticRoot(d, g0, hn::Sub(cot, B), hn::Neg(C), L);
        const M root = hn::AndNot(at_start, hn::And(active, hn::Eq(u, u)));
        const V su = hn::Add(s0, u);
        rs = hn::IfThenElse(root, su, rs);
        rt = hn::IfThenElse(root, hn::Mul(su, inv_st), rt);
        found = hn::Or(at_start, root);
      } else {
        // curved_piece with one part (L |c| <= 0.002; else first_crossing).
        const M long_piece = hn::And(active, hn::Gt(hn::Mul(L, cabs), hn::Set(d, 0.002)));
        fall = hn::Or(fall, long_piece);
        active = hn::AndNot(long_piece, active);
        const V u0 = hn::Mul(L, zero);  // L * p / parts, p = 0, parts = 1 (x / 1 is x: no division, HB4)
        const V u1 = L;
        const V l = hn::Sub(u1, u0);
        Local Dl;
        fall = hn::Or(fall, hn::And(active, LocalAt(d, hn::Add(s0, u0), Dl)));
        active = hn::AndNot(fall, active);
        const V A0 = hn::Add(A, hn::Mul(u0, hn::Add(B, hn::Mul(u0, C))));  // A + u0 * (B + u0 * C)
        const V B0 = hn::Add(B, hn::Mul(hn::Mul(two, u0), C));               // B + 2.0 * u0 * C
        const V g0 = hn::Sub(Dl.d, A0), g1 = hn::Sub(Dl.d1, B0), g2 = hn::Sub(Dl.d2, C);
        const M at_start = hn::And(active, hn::Ge(g0, zero));
        rs = hn::IfThenElse(at_start, hn::Add(s0, u0), rs);
        rt = hn::IfThenElse(at_start, Dl.t, rt);
        const V iS = Dl.inv_S;
        // 2.0 * st * (|C| + l * cabs) * cabs * cabs * inv_S^4 * l^3, left to right
        V bound = hn::Mul(hn::Mul(two, hn::Set(d, ray_.st)), hn::Add(hn::Abs(Dl.C), hn::Mul(l, cabs)));
        bound = hn::Mul(hn::Mul(bound, cabs), cabs);
        bound = hn::Mul(hn::Mul(hn::Mul(hn::Mul(bound, iS), iS), iS), iS);
        bound = hn::Mul(hn::Mul(hn::Mul(bound, l), l), l);
        const V v = FirstQuadraticRoot(d, g0, g1, g2, l);
        const M open = hn::AndNot(at_start, active);
        const M root = hn::And(open, hn::Eq(v, v));
        const V slope = hn::Add(g1, hn::Mul(hn::Mul(two, g2), v));  // g1 + 2.0 * g2 * v
        const M direct = hn::And(root, hn::Le(bound, hn::Mul(hn::Set(d, 1e-10), slope)));
        rs = hn::IfThenElse(direct, hn::Add(hn::Add(s0, u0), v), rs);
        rt = hn::IfThenElse(direct, hn::Add(Dl.t, hn::Mul(v, hn::Add(Dl.dt, hn::Mul(v, Dl.t2)))), rt);
        const M polish = hn::AndNot(direct, root);
        if (!hn::AllFalse(d, polish)) {
          V ps = zero, pt = zero;
          const M bad = Polish(d, polish, s0, hn::Add(u0, v), u0, u1, g2, A, B, C, ps, pt);
          fall = hn::Or(fall, bad);
          const M good = hn::AndNot(bad, polish);
          rs = hn::IfThenElse(good, ps, rs);
          rt = hn::IfThenElse(good, pt, rt);
          active = hn::AndNot(bad, active);
        }
        // No root in the model: a tangent within its error goes to first_crossing.
        // (Its division only where a lane can be one, no root and g2 < 0: most pieces have a root, HB4.)
        const M none = hn::AndNot(root, open);
        const M peaked_none = hn::And(none, hn::Lt(g2, zero));
        M tangent = peaked_none;
        if (!hn::AllFalse(d, peaked_none)) {
          const V vv = hn::Div(hn::Neg(g1), hn::Mul(two, g2));  // -g1 / (2.0 * g2)
          tangent = hn::And(peaked_none,
                            hn::And(hn::And(hn::Gt(vv, zero), hn::Lt(vv, l)),
                                    hn::Ge(hn::Add(g0, hn::Mul(vv, hn::Add(g1, hn::Mul(vv, g2)))), hn::Mul(hn::Set(d, -2.0), bound))));
        }
        fall = hn::Or(fall, tangent);
        active = hn::AndNot(tangent, active);
        found = hn::And(active, hn::Or(at_start, root));
      }
      // Per lane: 0 next piece, 1 found, 2 none (the interval's end), 3 fallback.
      const M none = hn::AndNot(found, hn::And(active, hn::Ge(s1, bb)));  // if (s1 >= b) break
      const V code = hn::IfThenElse(fall, hn::Set(d, 3.0),
                                    hn::IfThenElse(found, one, hn::IfThenElseZero(none, two)));
      hn::Store(code, d, codes);
      hn::Store(rs, d, sa);
      hn::Store(rt, d, ta);
      hn::Store(s1, d, s1a);
      for (int i = 0; i < lanes; ++i) {
        if (lj[i] < 0) continue;
        if (codes[i] == 0.0 && ++lc[i] < 64) {  // over 64 pieces: first_crossing
          ls[i] = s1a[i];
          continue;
        }
        if (codes[i] == 1.0) s_out[lj[i]] = sa[i], t_out[lj[i]] = ta[i];
        else if (codes[i] == 2.0) s_out[lj[i]] = t_out[lj[i]] = kNaN;
        else fallback.push_back(lj[i]);
        refill(i);
      }
    }
  }

 private:
  struct Local {
    V d, d1, d2, t, dt, t2, inv_S, C;
  };

  // fast_floor: truncation (+ 0.0: (long long) gives +0 for -0), minus one below.
  static V FastFloor(D d, V x) {
    const V t = hn::Add(hn::Trunc(x), hn::Zero(d));
    return hn::Sub(t, hn::IfThenElseZero(hn::Lt(x, t), hn::Set(d, 1.0)));
  }
  // first_crossing's next_border (v uniform across the lanes).
  static V NextBorder(D d, V p0, double v, double inv_v, V s0) {
    if (v == 0.0) return hn::Set(d, std::numeric_limits<double>::infinity());
    const V vv = hn::Set(d, v), iv = hn::Set(d, inv_v), one = hn::Set(d, 1.0);
    const V p = hn::Add(p0, hn::Mul(s0, vv));
    // v > 0: fast_floor(p) + 1.0; else -fast_floor(-p) - 1.0
    const V border = v > 0.0 ? hn::Add(FastFloor(d, p), one) : hn::Sub(hn::Neg(FastFloor(d, hn::Neg(p))), one);
    V s = hn::Mul(hn::Sub(border, p0), iv);
    const V s2 = hn::Mul(hn::Sub(hn::Add(border, hn::Set(d, v > 0.0 ? 1.0 : -1.0)), p0), iv);
    return hn::IfThenElse(hn::Not(hn::Gt(s, s0)), s2, s);  // if (!(s > s0))
  }

  // first_quadratic_root, lane by lane.
  static V FirstQuadraticRoot(D d, V g0, V g1, V g2, V L) {
    const V zero = hn::Zero(d), nan = hn::Set(d, std::numeric_limits<double>::quiet_NaN());
    const M end_below = hn::Lt(hn::Add(g0, hn::Mul(L, hn::Add(g1, hn::Mul(L, g2)))), zero);
    const M peak = hn::And(hn::And(hn::Lt(g2, zero), hn::Gt(g1, zero)), hn::Lt(g1, hn::Mul(hn::Mul(hn::Set(d, -2.0), g2), L)));
    const M no_root = hn::AndNot(peak, end_below);
    auto consider = [&](V u, V best) {  // u > 0 && u <= L && !(u >= best)
      const M take = hn::And(hn::And(hn::Gt(u, zero), hn::Le(u, L)), hn::Not(hn::Ge(u, best)));
      return hn::IfThenElse(take, u, best);
    };
    const M linear = hn::Eq(g2, zero);
    // The linear case's division only where a lane is linear (rare; HB4): elsewhere `lin` is unused.
    V lin = nan;
    if (!hn::AllFalse(d, linear)) lin = hn::IfThenElse(hn::Gt(g1, zero), consider(hn::Div(hn::Neg(g0), g1), nan), nan);
    const V disc = hn::Sub(hn::Mul(g1, g1), hn::Mul(hn::Mul(hn::Set(d, 4.0), g2), g0));
    const V q = hn::Mul(hn::Set(d, -0.5), hn::Add(g1, hn::CopySign(hn::Sqrt(disc), g1)));
    V best = consider(hn::Div(q, g2), nan);
    best = hn::IfThenElse(hn::Ne(q, zero), consider(hn::Div(g0, q), best), best);
    best = hn::IfThenElse(hn::Lt(disc, zero), nan, best);
    return hn::IfThenElse(no_root, nan, hn::IfThenElse(linear, lin, best));
  }

  // ArcRay::local of a curved ray (ArcAngles::at inside); returns the lanes off the table.
  M LocalAt(D d, V s, Local& out) const {
    const V one = hn::Set(d, 1.0);
    const V kf = FastFloor(d, hn::Add(hn::Mul(s, hn::Set(d, angles_.inv_ds())), hn::Set(d, 0.5)));
    const M on = hn::And(hn::Ge(kf, hn::Zero(d)), hn::Lt(kf, hn::Set(d, double(angles_.size()))));
    HWY_ALIGN double ka[kMaxLanes], sk[kMaxLanes], ck[kMaxLanes];
    hn::Store(hn::IfThenElseZero(on, kf), d, ka);
    const int lanes = int(hn::Lanes(d));
    const double* st = angles_.sin_table();
    const double* ct = angles_.cos_table();
    if (angles_.size() == 0) {
      for (int i = 0; i < lanes; ++i) sk[i] = ck[i] = 0.0;
    } else {
      for (int i = 0; i < lanes; ++i) {
        const std::size_t k = std::size_t(ka[i]);
        sk[i] = st[k], ck[i] = ct[k];
      }
    }
    const V e = hn::Mul(hn::Sub(s, hn::Mul(kf, hn::Set(d, angles_.ds()))), hn::Set(d, angles_.inv_R()));
    const V e2 = hn::Mul(e, e);
    constexpr double s3 = 1.0 / 6, s5 = 1.0 / 120, s7 = 1.0 / 5040, c2 = 0.5, c4 = 1.0 / 24, c6 = 1.0 / 720;
    // e * (1 - e2 * (s3 - e2 * (s5 - e2 * s7))), 1 - e2 * (c2 - e2 * (c4 - e2 * c6))
    const V se = hn::Mul(e, hn::Sub(one, hn::Mul(e2, hn::Sub(hn::Set(d, s3), hn::Mul(e2, hn::Sub(hn::Set(d, s5), hn::Mul(e2, hn::Set(d, s7))))))));
    const V ce = hn::Sub(one, hn::Mul(e2, hn::Sub(hn::Set(d, c2), hn::Mul(e2, hn::Sub(hn::Set(d, c4), hn::Mul(e2, hn::Set(d, c6)))))));
    const V vsk = hn::Load(d, sk), vck = hn::Load(d, ck);
    const V sa = hn::Add(hn::Mul(vsk, ce), hn::Mul(vck, se));
    const V ca = hn::Sub(hn::Mul(vck, ce), hn::Mul(vsk, se));
    // ArcRay::local
    const double sign = ray_.c > 0.0 ? 1.0 : -1.0;
    const V vst = hn::Set(d, ray_.st), vct = hn::Set(d, ray_.ct), vR = hn::Set(d, ray_.R), vc = hn::Set(d, ray_.c);
    const V S = hn::Add(hn::Mul(vst, ca), hn::Mul(hn::Set(d, sign * ray_.ct), sa));  // st * ca + sign * ct * sa
    const V C = hn::Sub(hn::Mul(vct, ca), hn::Mul(hn::Set(d, sign * ray_.st), sa));  // ct * ca - sign * st * sa
    const V inv = hn::Div(one, S), inv2 = hn::Mul(inv, inv);
    out.d = ray_.c > 0.0 ? hn::Mul(vR, hn::Sub(one, hn::Mul(vst, inv))) : hn::Mul(vR, hn::Sub(hn::Mul(vst, inv), one));
    out.d1 = hn::Mul(hn::Mul(vst, C), inv2);
    // -0.5 * c * st * (S * S + 2.0 * C * C) * inv2 * inv
    const V sum = hn::Add(hn::Mul(S, S), hn::Mul(hn::Mul(hn::Set(d, 2.0), C), C));
    out.d2 = hn::Mul(hn::Mul(hn::Mul(hn::Mul(hn::Set(d, -0.5 * ray_.c), vst), sum), inv2), inv);
    out.t = hn::Mul(hn::Mul(vR, sa), inv);
    out.dt = hn::Mul(vst, inv2);
    out.t2 = hn::Mul(hn::Mul(hn::Mul(hn::Mul(hn::Neg(vc), vst), C), inv2), inv);  // -c * st * C * inv2 * inv
    out.inv_S = inv;
    out.C = C;
    return hn::Not(on);
  }

  // curved_piece's polish (Newton on the exact gap from u in [lo, hi]) for the lanes of `m`:
  // s0 + u and the t to first order; returns the lanes that went off the angle table.
  M Polish(D d, M m, V s0, V u, V lo, V hi, V g2, V A, V B, V C, V& s_out, V& t_out) const {
    const V zero = hn::Zero(d), two = hn::Set(d, 2.0);
    M run = m;
    M bad = hn::Not(hn::FirstN(d, hn::Lanes(d)));
    Local e{zero, zero, zero, zero, zero, zero, zero, zero};
    V at = u;
    const V ag2 = hn::Abs(g2);
    for (int it = 0; it < 8 && !hn::AllFalse(d, run); ++it) {
      Local x;
      bad = hn::Or(bad, hn::And(run, LocalAt(d, hn::Add(s0, u), x)));
      run = hn::AndNot(bad, run);
      const V g = hn::Sub(x.d, hn::Add(A, hn::Mul(u, hn::Add(B, hn::Mul(u, C)))));  // e.d - (A + u * (B + u * C))
      const V dg = hn::Sub(x.d1, hn::Add(B, hn::Mul(hn::Mul(two, u), C)));          // e.d1 - (B + 2.0 * u * C)
      e.t = hn::IfThenElse(run, x.t, e.t);
      e.dt = hn::IfThenElse(run, x.dt, e.dt);
      at = hn::IfThenElse(run, u, at);
      run = hn::And(run, hn::Gt(dg, zero));  // if (!(dg > 0.0)) break
      const V h = hn::Div(g, dg);
      const V un = hn::Sub(u, h);
      const V cl = hn::IfThenElse(hn::Lt(un, lo), lo, hn::IfThenElse(hn::Lt(hi, un), hi, un));  // std::clamp
      u = hn::IfThenElse(run, cl, u);
      run = hn::AndNot(hn::Le(hn::Mul(hn::Mul(ag2, h), h), hn::Mul(hn::Set(d, 1e-15), dg)), run);
    }
    s_out = hn::Add(s0, u);
    t_out = hn::Add(e.t, hn::Mul(e.dt, hn::Sub(u, at)));
    return bad;
  }

  const ArcRay& ray_;
  const ArcAngles& angles_;
  const CellField& field_;
  const PixelLine& line_;
};

void FirstCrossings(const ArcRay& ray, const ArcAngles& angles, const CellField& field, const PixelLine& line,
                    const CrossingJob* jobs, int n, double* s_out, double* t_out) {
  CrossingLanes lanes(ray, angles, field, line);
  thread_local std::vector<int> fallback;
  fallback.clear();
  lanes.run(jobs, n, s_out, t_out, fallback);
  for (const int j : fallback) {
    const CrossingJob& q = jobs[j];
    const PixelLine own(q.px0, line.py0, line.cx, line.cy);
    const Crossing x = first_crossing(ray, angles, field, own, q.a, q.b);
    s_out[j] = x.s, t_out[j] = x.t;
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace mesotile::vdm::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace mesotile::vdm::detail {

HWY_EXPORT(FirstCrossings);
void first_crossings(const ArcRay& ray, const ArcAngles& angles, const CellField& field, const PixelLine& line,
                     const CrossingJob* jobs, int n, double* s_out, double* t_out) {
  HWY_DYNAMIC_DISPATCH(FirstCrossings)(ray, angles, field, line, jobs, n, s_out, t_out);
}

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
#endif  // HWY_ONCE
