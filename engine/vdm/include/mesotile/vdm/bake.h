// The VDM bake (DESIGN section 3): periodic ray marching of the full-resolution bilinear height
// field for every texel, polar angle, azimuth and curvature slice.
#pragma once

#include <mesotile/vdm/height_field.h>
#include <mesotile/vdm/view_dependent_table.h>

#include <atomic>
#include <cstdint>
#include <functional>

namespace mesotile::vdm {

// Where a ray entering the reference surface at tile point (x, y) is after travelling t:
// arc position s along the azimuth and depth below the reference surface (DESIGN 3 circles).
struct RayPoint {
  double s = 0;
  double depth = 0;
};
RayPoint ray_point(double t, double theta, double curvature);

struct RayResult {
  double distance = 0;  // along the ray, tile units; for a miss, the fill value
  bool hit = false;
};

// The plain reference marcher: fixed steps of `step` tile units of t, the DESIGN 3 formulas
// evaluated at every step, then bisection to 1e-12. Slow; tests and the bench check the
// production bake against it.
RayResult march_reference(const HeightField& field, double depth, double x, double y, double theta, double phi,
                          double curvature, double step);

struct BakeProgress {
  std::uint64_t rays_done = 0;
  std::uint64_t rays_total = 0;
  double elapsed_seconds = 0;
};

struct BakeOptions {
  int threads = 0;  // 0: std::thread::hardware_concurrency()
  std::uint64_t memory_budget_bytes = std::uint64_t(2) << 30;
  // Called from the calling thread about every 100 ms and once at the end.
  std::function<void(const BakeProgress&)> progress;
  // When it becomes true the bake stops and throws Error(Cancelled); nothing is returned.
  const std::atomic<bool>* cancel = nullptr;
  // The theta_max search of convex slices across a row's texels in SIMD lanes (Highway); false:
  // inside each texel's walk (the scalar path; the tests compare the two). Same result either way.
  bool simd_theta_max_search = true;
};

// The table. The bytes are the same for any thread count. Throws Error(MemoryBudget) before
// allocating when the table does not fit options.memory_budget_bytes, Error(Cancelled) on cancel.
ViewDependentTable bake_table(const HeightField& field, const BakeParameters& params, const BakeOptions& options = {});

// The number of rays a bake traces (table samples plus the theta_max refinement bound).
std::uint64_t bake_ray_count(const TableDimensions& dims);

}  // namespace mesotile::vdm
