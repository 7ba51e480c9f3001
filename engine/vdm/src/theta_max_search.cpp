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

// floor as the scalar walk does it: truncation, minus one below zero (the all-ones lanes of the
// mask are -1). Pixel coordinates are far inside int32: with AVX2 the bare truncation, without
// the range fix-up of Highway's ConvertTo (8 of a step's ~95 instructions, HB4).
template <class DI, class VF>
HWY_INLINE hn::Vec<DI> FloorToInt(DI di, VF p) {
#if HWY_TARGET == HWY_AVX2
  const hn::Vec<DI> t{_mm256_cvttps_epi32(p.raw)};
#else
  const hn::Vec<DI> t = hn::ConvertTo(di, p);
#endif
  const hn::Rebind<float, DI> df;
  return hn::Add(t, hn::VecFromMask(di, hn::RebindMask(di, hn::Lt(p, hn::Zero(df)))));
}

#if HWY_TARGET == HWY_AVX2
// The 8 x 8 transpose of r (r[i] lane j -> r[j] lane i): 32-bit interleaves, 64-bit interleaves
// (both within 128-bit halves), then the halves exchanged. Shuffles only: the bits move as they are.
template <class DF, class VF>
HWY_INLINE void Transpose8(DF df, VF* r) {
  const hn::Repartition<double, DF> dd;
  auto lo64 = [&](VF a, VF b) { return hn::BitCast(df, hn::InterleaveLower(dd, hn::BitCast(dd, a), hn::BitCast(dd, b))); };
  auto hi64 = [&](VF a, VF b) { return hn::BitCast(df, hn::InterleaveUpper(dd, hn::BitCast(dd, a), hn::BitCast(dd, b))); };
  // t[2m] = r[2m][0] r[2m+1][0] r[2m][1] r[2m+1][1] | the same for lanes 4, 5; t[2m+1]: lanes 2, 3 | 6, 7.
  VF t[8];
  for (int m = 0; m < 4; ++m) {
    t[2 * m] = hn::InterleaveLower(df, r[2 * m], r[2 * m + 1]);
    t[2 * m + 1] = hn::InterleaveUpper(df, r[2 * m], r[2 * m + 1]);
  }
  // u[j] (j < 4): rows 0-3 of lane j | of lane j + 4; u[4 + j]: the same of rows 4-7.
  const VF u[8] = {lo64(t[0], t[2]), hi64(t[0], t[2]), lo64(t[1], t[3]), hi64(t[1], t[3]),
                   lo64(t[4], t[6]), hi64(t[4], t[6]), lo64(t[5], t[7]), hi64(t[5], t[7])};
  for (int j = 0; j < 4; ++j) {
    r[j] = hn::ConcatLowerLower(df, u[4 + j], u[j]);
    r[j + 4] = hn::ConcatUpperUpper(df, u[4 + j], u[j]);
  }
}
#endif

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
  // Steps a block: 64 of 16 / 32 / 64 (callgrind, bricks, 128 texels x 1 azimuth x 8 x 32: the
  // search 1.75 / 1.70 / 1.68 G instructions, 2.8 / 1.5 / 0.9 M branch misses; each slice's loop
  // over a block ends once, mispredicted); the unused steps at a search's end are few of its
  // thousands.
  constexpr int kBlock = 64;
  static_assert(kBlock % kSearchGroup == 0, "blocks of whole groups");
  HWY_ALIGN float block_delta[kBlock * kMaxLanes];
  // Per group of the block, each lane's smallest delta (the slices' group bounds).
  HWY_ALIGN float group_min[(kBlock / kSearchGroup) * kMaxLanes];
  bool any_groups = false;
  for (int j = 0; j < n_slices; ++j) any_groups = any_groups || slices[j].group_bounds != nullptr;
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
        const auto ix = FloorToInt(di, px), iy = FloorToInt(di, py);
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
      }
      if (any_groups)
        for (int g = 0; g < (k1 - k0 + 1) / kSearchGroup; ++g) {
          const float* src = block_delta + std::size_t(g) * kSearchGroup * std::size_t(lanes);
          auto m = hn::Load(df, src);
          for (int i = 1; i < kSearchGroup; ++i) m = hn::Min(m, hn::Load(df, src + std::size_t(i) * std::size_t(lanes)));
          hn::Store(m, df, group_min + std::size_t(g) * std::size_t(lanes));
        }
      if (keep && std::size_t(k0) < keep->stride) {
        // The walks' own view of the block's samples, lane by lane (each walk scans its own row).
        // With AVX2 and full vectors, 8 steps at a time by an 8 x 8 transpose (8 stores of 8
        // samples, HB4: 54 M of the search's 782 M instructions fewer than lane by lane, bricks
        // 128 texels x 1 azimuth x 8 x 16, callgrind); else a full vector's lanes by
        // constant index (unrolled: 80 M of 2.3 G instructions fewer than the loop through memory,
        // HB3), a partly filled one by the loop.
        const int kept_last = int(std::min<std::size_t>(std::size_t(k1), keep->stride - 1));
        int k = k0;
#if HWY_TARGET == HWY_AVX2
        if (used == 8 && lanes == 8) {
          for (; k + 7 <= kept_last; k += 8) {
            const float* src = block_delta + std::size_t(k - k0) * 8;
            decltype(hn::Zero(df)) r[8];
            for (int i = 0; i < 8; ++i) r[i] = hn::Load(df, src + i * 8);
            Transpose8(df, r);
            for (int i = 0; i < 8; ++i) hn::StoreU(r[i], df, keep->delta + std::size_t(i) * keep->stride + std::size_t(k));
          }
        }
#endif
        for (; k <= kept_last; ++k) {
          float* const out = keep->delta + std::size_t(k);
          const float* src = block_delta + std::size_t(k - k0) * std::size_t(lanes);
          if (used == int(hn::MaxLanes(df))) {
            const auto dk = hn::Load(df, src);
            for (std::size_t i = 0; i < hn::MaxLanes(df); ++i) out[i * keep->stride] = hn::ExtractLane(dk, i);
          } else {
            for (int i = 0; i < used; ++i) out[std::size_t(i) * keep->stride] = src[i];
          }
        }
        kept_end = kept_last;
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
        auto test = [&](int k) {
          active = hn::AndNot(hn::Le(hn::Set(df, s.bound_tan[k]), best), active);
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
        };
        // Whether the lanes are all done is asked once every 4 steps (HB4): a step after that
        // changes nothing (no lane active, no improvement), so the state is the same as when the
        // loop stopped at once, and so is the block a slice finishes in.
        // Group by group (blocks start at k = 1 + a multiple of kSearchGroup): a group that the
        // slice's bounds rule out only moves the active lanes on, as its steps would have (best
        // unchanged: a lane ends where the group's smallest bound_tan ends it).
        bool lanes_done = false;
        auto ruled_out = [&](const float* b, const float* lane_min) {
          if (!(b[2] > 0.0f)) return false;  // cos_a > 0 throughout: the monotone case
          const auto cd = hn::Mul(c, hn::Load(df, lane_min));
          const auto num = hn::Mul(hn::Sub(one, cd), hn::Set(df, b[0]));
          const auto den = hn::Add(hn::Set(df, b[1]), hn::Mul(cd, hn::Set(df, b[2])));
          if (!hn::AllFalse(df, hn::And(active, hn::Gt(num, hn::Mul(best, den))))) return false;
          active = hn::AndNot(hn::Le(hn::Set(df, b[3]), best), active);
          lanes_done = hn::AllFalse(df, active);
          return true;
        };
        int k = k0;
        while (k <= last && !lanes_done) {
          const int stop = std::min(last, k + kSearchGroup - 1);
          if (s.group_bounds && stop == k + kSearchGroup - 1) {
            const std::size_t g = std::size_t(k - 1) / kSearchGroup, gb = std::size_t(k - k0) / kSearchGroup;
            if (ruled_out(s.group_bounds + 4 * g, group_min + gb * std::size_t(lanes))) {
              k = stop + 1;
              continue;
            }
          }
          for (; k + 3 <= stop && !lanes_done; k += 4) {
            test(k), test(k + 1), test(k + 2), test(k + 3);
            lanes_done = hn::AllFalse(df, active);
          }
          for (; k <= stop && !lanes_done; ++k) {
            test(k);
            lanes_done = hn::AllFalse(df, active);
          }
        }
        hn::Store(best, df, state_best + o);
        hn::Store(kb, di, state_k + o);
        if (lanes_done || s.search_end <= k1) {  // done within the block (all lanes, or its samples ended)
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
void search_group_bounds(const SearchSlice& slice, std::vector<float>& group_bounds) {
  group_bounds.clear();
  for (int k0 = 1; k0 + kSearchGroup - 1 <= slice.search_end; k0 += kSearchGroup) {
    const float* a = slice.sin_a + k0;
    const float* v = slice.vers_a + k0;
    const float* co = slice.cos_a + k0;
    const float* b = slice.bound_tan + k0;
    group_bounds.push_back(*std::max_element(a, a + kSearchGroup));
    group_bounds.push_back(*std::min_element(v, v + kSearchGroup));
    group_bounds.push_back(*std::min_element(co, co + kSearchGroup));
    group_bounds.push_back(*std::min_element(b, b + kSearchGroup));
  }
}
void search_theta_max(const SearchField& field, const SearchSlice& slice, const float* x0, const float* y0, float step_x,
                      float step_y, int count, float* best_tan, int* best_k) {
  search_theta_max(field, &slice, 1, x0, y0, step_x, step_y, count, best_tan, best_k);
}
}  // namespace mesotile::vdm::detail
#endif
