// The theta_max search of the bake's convex slices (engine/vdm/src/bake.cpp, docs/VDM.md "Bake"),
// across the texels of a row: one SIMD lane per texel (Highway, dynamic dispatch to the widest
// vector unit the CPU has), every sample of each line in lock step. Internal to engine/vdm.
#pragma once

#include <cstddef>
#include <vector>

namespace mesotile::vdm::detail {

// delta = depth (1 - H) of a map whose width and height are powers of two, with wrapped columns
// (stride - width >= 1 of them) and one wrapped row appended (bake.cpp's DeltaField): value (i, j)
// at values[j * stride + i], i < stride, j <= height.
struct SearchField {
  const float* values = nullptr;
  int stride = 0;
  int mask_x = 0, mask_y = 0;  // width - 1, height - 1
};

// One convex slice, per sample k = 0 .. search_end: sin, cos and 1 - cos of alpha = k ds / R, and
// tan(pi/2 - alpha/2) (the most any point there can be seen under) rounded up to float.
struct SearchSlice {
  const float* sin_a = nullptr;
  const float* cos_a = nullptr;
  const float* vers_a = nullptr;
  const float* bound_tan = nullptr;
  int search_end = 0;
  float c = 0;       // curvature
  float tan_lo = 0;  // tan of the angle below which every ray surely hits (the search's start)
  // Optional (null: every sample is tested), search_group_bounds() fills it: per group g of
  // kSearchGroup samples k = 1 + g kSearchGroup .. (g + 1) kSearchGroup, the groups up to
  // search_end, four floats: the largest sin_a, the smallest vers_a, cos_a and bound_tan. Where
  // cos_a stays positive, the float tangent's numerator can only fall and its denominator only
  // rise from these values and a lane's smallest delta over the group (every operation rounds
  // monotonically, all operands >= 0); where that bound improves on no active lane's best, the
  // group's tests are passed over and only its bound_tan ends lanes: the same result as testing
  // every sample (HB4).
  const float* group_bounds = nullptr;
};

// Groups of 16 samples: of 4, 8, 16 and 32 the fewest instructions (HB4, callgrind, bricks 128
// texels x 1 azimuth x 8 x 16: the search 0.60 / 0.53 / 0.51 / 0.53 G; quarters of 4 inside a
// group that is not ruled out, 0.55 G).
inline constexpr int kSearchGroup = 16;
// The group bounds of a slice whose tables and search_end are set.
void search_group_bounds(const SearchSlice& slice, std::vector<float>& group_bounds);

// For each of `count` walks starting at pixel (x0[i], y0[i]) and moving (step_x, step_y) pixels a
// sample: the largest tan Theta = (1 - c delta) sin(alpha) / (1 - cos(alpha) + c delta cos(alpha))
// over samples k = 1 .. until bound_tan[k] <= the best so far, in float, exactly as the scalar
// walk computes it (same operations, no fused multiply-add), and the sample where it is reached
// (-1: nothing above tan_lo). The walk is in `best_tan[i]`, `best_k[i]`.
// Where a vector's walks share y0 and x0 rises across them (a row's texels), a step whose lanes
// span less than two (four) vectors' width of one pixel row, and whose two (four) vectors from the
// first lane's wrapped column lie inside the stride, reads the four corners with 4 (8) vector
// loads and lane permutes instead of 4 gathers: the same values, so the same result.
void search_theta_max(const SearchField& field, const SearchSlice& slice, const float* x0, const float* y0, float step_x,
                      float step_y, int count, float* best_tan, int* best_k);
// Where the walks may read the search's samples: lane i's delta at sample k in
// delta[i * stride + k], for k < stride (the walks read no further than their rows). Only for
// count <= lanes.
struct SearchSamples {
  float* delta = nullptr;
  std::size_t stride = 0;
};

// The same for `n_slices` convex slices of one row at once (their walks sample the same line, so
// each step's bilinear sample is taken once for all slices still searching): slice j's results
// in best_tan[j * count + i], best_k[j * count + i], the same as search_theta_max of that slice
// alone. With `keep` (count <= search_lanes()), the samples 1 .. the returned k are stored there.
int search_theta_max(const SearchField& field, const SearchSlice* slices, int n_slices, const float* x0, const float* y0,
                     float step_x, float step_y, int count, float* best_tan, int* best_k, const SearchSamples* keep = nullptr);

// The lanes of the vectors search_theta_max runs on (the CPU's widest Highway target).
int search_lanes();

}  // namespace mesotile::vdm::detail
