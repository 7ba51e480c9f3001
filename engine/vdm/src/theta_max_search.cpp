// Highway's dynamic dispatch: this file is compiled once per target (SSE2 .. AVX-512) through
// foreach_target.h, and search_theta_max calls the best one the CPU runs. Built with
// -ffp-contract=off (engine/vdm/CMakeLists.txt): the lanes must round like the scalar walk.
#include "theta_max_search.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "theta_max_search.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>

HWY_BEFORE_NAMESPACE();
namespace mesotile::vdm::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void SearchThetaMax(const SearchField& f, const SearchSlice& s, const float* x0, const float* y0, float step_x, float step_y,
                    int count, float* best_tan, int* best_k) {
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  const int lanes = int(hn::Lanes(df));
  constexpr int kMaxLanes = 64;
  HWY_ALIGN float bx[kMaxLanes], by[kMaxLanes], out_tan[kMaxLanes];
  HWY_ALIGN int out_k[kMaxLanes];
  const auto vsx = hn::Set(df, step_x), vsy = hn::Set(df, step_y), vc = hn::Set(df, s.c), one = hn::Set(df, 1.0f);
  const auto zero = hn::Zero(df);
  const auto mask_x = hn::Set(di, f.mask_x), mask_y = hn::Set(di, f.mask_y), stride = hn::Set(di, f.stride);
  const auto ione = hn::Set(di, 1);
  for (int base = 0; base < count; base += lanes) {
    const int used = std::min(lanes, count - base);
    for (int i = 0; i < lanes; ++i) {
      const int src = base + std::min(i, used - 1);  // pad with the last walk
      bx[i] = x0[src];
      by[i] = y0[src];
    }
    const auto vx0 = hn::Load(df, bx), vy0 = hn::Load(df, by);
    auto best = hn::Set(df, s.tan_lo);
    auto kbest = hn::Set(di, -1);
    auto active = hn::FirstN(df, std::size_t(used));
    for (int k = 1; k <= s.search_end; ++k) {
      // A lane is done once no point from here on can be seen above its best.
      active = hn::AndNot(hn::Le(hn::Set(df, s.bound_tan[k]), best), active);
      if (hn::AllFalse(df, active)) break;
      const auto fk = hn::Set(df, float(k));
      const auto px = hn::Add(vx0, hn::Mul(fk, vsx)), py = hn::Add(vy0, hn::Mul(fk, vsy));
      // floor as the scalar walk does it: truncation, minus one below zero.
      const auto ix = hn::Sub(hn::ConvertTo(di, px), hn::IfThenElseZero(hn::RebindMask(di, hn::Lt(px, zero)), ione));
      const auto iy = hn::Sub(hn::ConvertTo(di, py), hn::IfThenElseZero(hn::RebindMask(di, hn::Lt(py, zero)), ione));
      const auto ax = hn::Sub(px, hn::ConvertTo(df, ix)), ay = hn::Sub(py, hn::ConvertTo(df, iy));
      const auto index = hn::Add(hn::Mul(hn::And(iy, mask_y), stride), hn::And(ix, mask_x));
      const auto r00 = hn::GatherIndex(df, f.values, index);
      const auto r01 = hn::GatherIndex(df, f.values + 1, index);
      const auto r10 = hn::GatherIndex(df, f.values + f.stride, index);
      const auto r11 = hn::GatherIndex(df, f.values + f.stride + 1, index);
      const auto top = hn::Add(r00, hn::Mul(ax, hn::Sub(r01, r00)));
      const auto bottom = hn::Add(r10, hn::Mul(ax, hn::Sub(r11, r10)));
      const auto dk = hn::Add(top, hn::Mul(ay, hn::Sub(bottom, top)));
      const auto cd = hn::Mul(vc, dk);
      const auto num = hn::Mul(hn::Sub(one, cd), hn::Set(df, s.sin_a[k]));
      const auto den = hn::Add(hn::Set(df, s.vers_a[k]), hn::Mul(cd, hn::Set(df, s.cos_a[k])));
      const auto improve = hn::And(active, hn::Gt(num, hn::Mul(best, den)));
      best = hn::IfThenElse(improve, hn::Div(num, den), best);
      kbest = hn::IfThenElse(hn::RebindMask(di, improve), hn::Set(di, k), kbest);
    }
    hn::Store(best, df, out_tan);
    hn::Store(kbest, di, out_k);
    for (int i = 0; i < used; ++i) best_tan[base + i] = out_tan[i], best_k[base + i] = out_k[i];
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace mesotile::vdm::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace mesotile::vdm::detail {
HWY_EXPORT(SearchThetaMax);
void search_theta_max(const SearchField& field, const SearchSlice& slice, const float* x0, const float* y0, float step_x,
                      float step_y, int count, float* best_tan, int* best_k) {
  HWY_DYNAMIC_DISPATCH(SearchThetaMax)(field, slice, x0, y0, step_x, step_y, count, best_tan, best_k);
}
}  // namespace mesotile::vdm::detail
#endif
