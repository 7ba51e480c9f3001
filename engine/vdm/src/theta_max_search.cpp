// Highway's dynamic dispatch: this file is compiled once per target (SSE2 .. AVX-512) through
// foreach_target.h, and search_theta_max calls the best one the CPU runs. Built with
// -ffp-contract=off (engine/vdm/CMakeLists.txt): the lanes must round like the scalar walk.
#include "theta_max_search.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "theta_max_search.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/aligned_allocator.h>
#include <hwy/highway.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

HWY_BEFORE_NAMESPACE();
namespace mesotile::vdm::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Lane i of the two vectors (lo, hi) at offset o_i in [0, 2 lanes): a lookup in each and a blend
// (Highway 1.0 has no two-table lookup; AVX-512's vpermt2ps in its place measured no faster).
template <class DF, class VF, class VI>
HWY_INLINE VF LookupTwo(DF df, VF lo, VF hi, VI o) {
  const hn::RebindToSigned<DF> di;
  const auto high = hn::Set(di, int(hn::Lanes(df)) - 1);
  const auto index = hn::IndicesFromVec(df, hn::And(o, high));
  return hn::IfThenElse(hn::RebindMask(df, hn::Gt(o, high)), hn::TableLookupLanes(hi, index), hn::TableLookupLanes(lo, index));
}
// The same over four vectors, o_i in [0, 4 lanes).
template <class DF, class VF, class VI>
HWY_INLINE VF LookupFour(DF df, VF v0, VF v1, VF v2, VF v3, VI o) {
  const hn::RebindToSigned<DF> di;
  const auto two = hn::Set(di, 2 * int(hn::Lanes(df)));
  return hn::IfThenElse(hn::RebindMask(df, hn::Gt(two, o)), LookupTwo(df, v0, v1, o), LookupTwo(df, v2, v3, hn::Sub(o, two)));
}

// All convex slices of a row at once (issue 14): their walks sample the same line (the samples
// s_k = k ds do not depend on the curvature), so each step's bilinear sample, three quarters of a
// step's operations, is taken once for every slice still searching. Each slice's lanes see the
// same sequence of operations as in a search of that slice alone: the same bytes.
int SearchThetaMax(const SearchField& f, const SearchSlice* slices, int n_slices, const float* x0, const float* y0,
                   float step_x, float step_y, int count, float* best_tan, int* best_k, const SearchSamples* keep) {
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  const int lanes = int(hn::Lanes(df));
  constexpr int kMaxLanes = 64;
  HWY_ALIGN float bx[kMaxLanes], by[kMaxLanes];
  // Per slice: the best tangent, its sample and the active lanes (a mask as a vector of all-ones
  // lanes), kept in memory between blocks of steps (more slices than vector registers).
  const std::size_t states = std::size_t(n_slices) * std::size_t(lanes);
  const auto best_buffer = hwy::AllocateAligned<float>(states), active_buffer = hwy::AllocateAligned<float>(states);
  const auto k_buffer = hwy::AllocateAligned<std::int32_t>(states);
  float* const state_best = best_buffer.get();
  float* const state_active = active_buffer.get();
  std::int32_t* const state_k = k_buffer.get();
  std::vector<int> live(static_cast<std::size_t>(n_slices));
  int k_end = 0;
  for (int j = 0; j < n_slices; ++j) k_end = std::max(k_end, slices[j].search_end);
  const auto vsx = hn::Set(df, step_x), vsy = hn::Set(df, step_y), one = hn::Set(df, 1.0f);
  const auto zero = hn::Zero(df);
  const auto mask_x = hn::Set(di, f.mask_x), mask_y = hn::Set(di, f.mask_y), stride = hn::Set(di, f.stride);
  const auto ione = hn::Set(di, 1);
  HWY_ALIGN float lane_delta[kMaxLanes];
  // Steps a block: 64 of 16 / 32 / 64 (callgrind, bricks, 128 texels x 1 azimuth x 8 x 32: the
  // search 1.75 / 1.70 / 1.68 G instructions, 2.8 / 1.5 / 0.9 M branch misses; each slice's loop
  // over a block ends once, mispredicted); the unused steps at a search's end are few of its
  // thousands.
  constexpr int kBlock = 64;
  HWY_ALIGN float block_delta[kBlock * kMaxLanes];
  int kept_end = 0;
  for (int base = 0; base < count; base += lanes) {
    const int used = std::min(lanes, count - base);
    for (int i = 0; i < lanes; ++i) {
      const int src = base + std::min(i, used - 1);  // pad with the last walk
      bx[i] = x0[src];
      by[i] = y0[src];
    }
    // The row case (see the header): one y for all lanes, x non-decreasing across them, so lane 0
    // and the last lane bound the pixels a step reads.
    bool row = true;
    for (int i = 1; i < lanes; ++i) row = row && by[i] == by[0] && bx[i] >= bx[i - 1];
    const auto vx0 = hn::Load(df, bx), vy0 = hn::Load(df, by);
    int n_live = 0;
    for (int j = 0; j < n_slices; ++j) {
      float* b = state_best + std::size_t(j) * lanes;
      hn::Store(hn::Set(df, slices[j].tan_lo), df, b);
      hn::Store(hn::Set(di, -1), di, state_k + std::size_t(j) * lanes);
      hn::Store(hn::VecFromMask(df, hn::FirstN(df, std::size_t(used))), df, state_active + std::size_t(j) * lanes);
      if (slices[j].search_end >= 1) live[std::size_t(n_live++)] = j;
    }
    // Blocks of kBlock steps: first every step's sample, then each live slice's tests of the
    // block's samples with its state in registers (loaded and stored once a block, not once a
    // step). A slice's tests see the same samples in the same order as step by step; the samples
    // of a block's steps after the last slice is done are taken but unused (kept for the walks).
    for (int k0 = 1; k0 <= k_end && n_live > 0; k0 += kBlock) {
      const int k1 = std::min(k_end, k0 + kBlock - 1);
      for (int k = k0; k <= k1; ++k) {
        const auto fk = hn::Set(df, float(k));
        const auto px = hn::Add(vx0, hn::Mul(fk, vsx)), py = hn::Add(vy0, hn::Mul(fk, vsy));
        // floor as the scalar walk does it: truncation, minus one below zero.
        const auto ix = hn::Sub(hn::ConvertTo(di, px), hn::IfThenElseZero(hn::RebindMask(di, hn::Lt(px, zero)), ione));
        const auto iy = hn::Sub(hn::ConvertTo(di, py), hn::IfThenElseZero(hn::RebindMask(di, hn::Lt(py, zero)), ione));
        const auto ax = hn::Sub(px, hn::ConvertTo(df, ix)), ay = hn::Sub(py, hn::ConvertTo(df, iy));
        auto r00 = zero, r01 = zero, r10 = zero, r11 = zero;
        // The row case: the first and last lane's pixel, read from the lanes' own floor (scalar
        // float operations and conversions to get them were 5% of the search's instructions).
        bool loaded = false;
        if (row) {
          const int ia = hn::GetLane(ix), ib = hn::ExtractLane(ix, std::size_t(lanes) - 1), jc = hn::GetLane(iy);
          // Lane i reads columns ix_i and ix_i + 1, at offsets o_i = ix_i - ia <= ib + 1 - ia from the
          // first lane's wrapped column (ia & mask_x): two vectors hold them, inside the row's
          // appended wrapped columns.
          const int column = ia & f.mask_x;
          const int span = ib + 1 - ia;
          const float* p0 = f.values + std::size_t(jc & f.mask_y) * std::size_t(f.stride) + std::size_t(column);
          const float* p1 = p0 + f.stride;
          const auto o0 = hn::Sub(ix, hn::Set(di, ia)), o1 = hn::Add(o0, ione);
          if (span < 2 * lanes && column + 2 * lanes <= f.stride) {
            const auto a0 = hn::LoadU(df, p0), a1 = hn::LoadU(df, p0 + lanes);
            const auto b0 = hn::LoadU(df, p1), b1 = hn::LoadU(df, p1 + lanes);
            r00 = LookupTwo(df, a0, a1, o0);
            r01 = LookupTwo(df, a0, a1, o1);
            r10 = LookupTwo(df, b0, b1, o0);
            r11 = LookupTwo(df, b0, b1, o1);
            loaded = true;
          } else if (span < 4 * lanes && column + 4 * lanes <= f.stride) {  // texels 3-4 pixels apart
            const auto a0 = hn::LoadU(df, p0), a1 = hn::LoadU(df, p0 + lanes), a2 = hn::LoadU(df, p0 + 2 * lanes),
                       a3 = hn::LoadU(df, p0 + 3 * lanes);
            const auto b0 = hn::LoadU(df, p1), b1 = hn::LoadU(df, p1 + lanes), b2 = hn::LoadU(df, p1 + 2 * lanes),
                       b3 = hn::LoadU(df, p1 + 3 * lanes);
            r00 = LookupFour(df, a0, a1, a2, a3, o0);
            r01 = LookupFour(df, a0, a1, a2, a3, o1);
            r10 = LookupFour(df, b0, b1, b2, b3, o0);
            r11 = LookupFour(df, b0, b1, b2, b3, o1);
            loaded = true;
          }
        }
        if (!loaded) {
          const auto index = hn::Add(hn::Mul(hn::And(iy, mask_y), stride), hn::And(ix, mask_x));
          r00 = hn::GatherIndex(df, f.values, index);
          r01 = hn::GatherIndex(df, f.values + 1, index);
          r10 = hn::GatherIndex(df, f.values + f.stride, index);
          r11 = hn::GatherIndex(df, f.values + f.stride + 1, index);
        }
        const auto top = hn::Add(r00, hn::Mul(ax, hn::Sub(r01, r00)));
        const auto bottom = hn::Add(r10, hn::Mul(ax, hn::Sub(r11, r10)));
        const auto dk = hn::Add(top, hn::Mul(ay, hn::Sub(bottom, top)));
        hn::Store(dk, df, block_delta + std::size_t(k - k0) * std::size_t(lanes));
        if (keep && std::size_t(k) < keep->stride) {
          // The walks' own view of this sample, lane by lane (each walk scans its own row).
          // A full vector's lanes by constant index (unrolled: 80 M of 2.3 G instructions fewer in
          // the search of a 128-texel test table than the loop through memory, callgrind), a
          // partly filled one by the loop.
          float* const out = keep->delta + std::size_t(k);
          if (used == int(hn::MaxLanes(df))) {
            for (std::size_t i = 0; i < hn::MaxLanes(df); ++i) out[i * keep->stride] = hn::ExtractLane(dk, i);
          } else {
            hn::Store(dk, df, lane_delta);
            for (int i = 0; i < used; ++i) out[std::size_t(i) * keep->stride] = lane_delta[i];
          }
          kept_end = k;
        }
      }
      // Per slice: a lane is done once no point from here on can be seen above its best, a slice
      // once all its lanes are (or its samples end); the others test this block's samples. A
      // slice that is done leaves the list in place of the last one (the order of the slices is
      // free: their states are apart).
      for (int n = 0; n < n_live;) {
        const int j = live[std::size_t(n)];
        const SearchSlice& s = slices[j];
        const std::size_t o = std::size_t(j) * lanes;
        auto best = hn::Load(df, state_best + o);
        auto active = hn::MaskFromVec(hn::Load(df, state_active + o));
        auto kb = hn::Load(di, state_k + o);
        const auto c = hn::Set(df, s.c);
        const int last = std::min(k1, s.search_end);
        int k = k0;
        for (; k <= last; ++k) {
          active = hn::AndNot(hn::Le(hn::Set(df, s.bound_tan[k]), best), active);
          if (hn::AllFalse(df, active)) break;
          const auto cd = hn::Mul(c, hn::Load(df, block_delta + std::size_t(k - k0) * std::size_t(lanes)));
          const auto num = hn::Mul(hn::Sub(one, cd), hn::Set(df, s.sin_a[k]));
          const auto den = hn::Add(hn::Set(df, s.vers_a[k]), hn::Mul(cd, hn::Set(df, s.cos_a[k])));
          const auto improve = hn::And(active, hn::Gt(num, hn::Mul(best, den)));
          // Improvements thin out along a line: divide only on the steps that have one (same
          // lanes, same quotient).
          if (!hn::AllFalse(df, improve)) {
            best = hn::IfThenElse(improve, hn::Div(num, den), best);
            kb = hn::IfThenElse(hn::RebindMask(di, improve), hn::Set(di, k), kb);
          }
        }
        hn::Store(best, df, state_best + o);
        hn::Store(kb, di, state_k + o);
        if (k <= k1) {  // done within the block (all lanes, or its samples ended)
          live[std::size_t(n)] = live[std::size_t(--n_live)];
          continue;
        }
        hn::Store(hn::VecFromMask(df, active), df, state_active + o);
        ++n;
      }
    }
    for (int j = 0; j < n_slices; ++j)
      for (int i = 0; i < used; ++i) {
        const std::size_t o = std::size_t(j) * lanes + std::size_t(i), out = std::size_t(j) * std::size_t(count) + std::size_t(base + i);
        best_tan[out] = state_best[o], best_k[out] = state_k[o];
      }
  }
  return kept_end;
}
int SearchLanes() { return int(hn::Lanes(hn::ScalableTag<float>())); }

}  // namespace HWY_NAMESPACE
}  // namespace mesotile::vdm::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace mesotile::vdm::detail {
HWY_EXPORT(SearchThetaMax);
HWY_EXPORT(SearchLanes);
int search_theta_max(const SearchField& field, const SearchSlice* slices, int n_slices, const float* x0, const float* y0,
                     float step_x, float step_y, int count, float* best_tan, int* best_k, const SearchSamples* keep) {
  return HWY_DYNAMIC_DISPATCH(SearchThetaMax)(field, slices, n_slices, x0, y0, step_x, step_y, count, best_tan, best_k, keep);
}
int search_lanes() { return HWY_DYNAMIC_DISPATCH(SearchLanes)(); }
void search_theta_max(const SearchField& field, const SearchSlice& slice, const float* x0, const float* y0, float step_x,
                      float step_y, int count, float* best_tan, int* best_k) {
  search_theta_max(field, &slice, 1, x0, y0, step_x, step_y, count, best_tan, best_k);
}
}  // namespace mesotile::vdm::detail
#endif
