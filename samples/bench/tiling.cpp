// mesotile-bench tiling: the cost of engine-made tile coordinates (tiling::parametrize, DESIGN 6)
// and how it grows with the mesh, issue 12's target being at most 2 s for 100k triangles on the
// project's 2-core machine. parametrize's sparse factorizations (CHOLMOD on OpenBLAS) use both
// cores for their dense blocks, and so do the rounding's tries of separate_cones and the two
// post-processes when both roundings are judged; the rest of it is single-threaded.
#include "tiling.h"

#include <mesotile/core/log.h>
#include <mesotile/core/paths.h>
#include <mesotile/geometry/procedural.h>
#include <mesotile/geometry/subdivision.h>
#include <mesotile/scene/gltf.h>
#include <mesotile/tiling/tiling.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <set>
#include <vector>

namespace mesotile::bench {

namespace {

using Clock = std::chrono::steady_clock;

// A size is run `repetitions` times unless one run takes longer than this, and a family's next
// (doubled) size is skipped when its predicted time is over the budget: the section stays under
// about ten minutes on the 2-core machine however slow the tiling is.
constexpr double kRepeatBelowSeconds = 20;
constexpr double kRunBudgetSeconds = 240;

struct Family {
  std::string name;
  // A mesh of about `triangles` triangles, closed and of fixed shape at every resolution.
  std::function<geometry::TriangleMesh(int triangles)> make;
};

int rounded(double v) { return std::max(3, int(std::lround(v))); }

std::vector<Family> families() {
  return {
      // Torus R = 1, r = 0.35: segments / sides = R / r keeps its quads about square.
      {"torus", [](int t) {
         const int sides = rounded(std::sqrt(t / (2.0 * (1.0 / 0.35))));
         return geometry::make_torus(1.0f, 0.35f, rounded(t / (2.0 * sides)), sides, 1, 1);
       }},
      // UV sphere r = 0.5, twice as many segments as rings: genus 0 with triangle fans at the
      // poles, where the field has to place its cones.
      {"uv_sphere", [](int t) {
         const int rings = rounded(std::sqrt(t / 4.0));
         return geometry::make_uv_sphere(0.5f, rounded(t / (2.0 * rings)), rings);
       }},
      // The (2,3) torus knot of assets/meshes/ (segments / sides = 16): curved in every direction.
      {"torus_knot", [](int t) {
         const int sides = rounded(std::sqrt(t / 32.0));
         return geometry::make_torus_knot(2, 3, 1.0f, 0.4f, 0.18f, rounded(t / (2.0 * sides)), sides, 2);
       }},
  };
}

struct Case {
  std::string family;
  geometry::TriangleMesh mesh;
};

struct Row {
  std::string family;
  std::size_t triangles = 0, vertices = 0;
  std::vector<double> seconds;  // sorted
  double growth = 0;            // d log(time) / d log(triangles) from the family's previous size; 0 for the first
  tiling::TileParametrization result;
  double median() const { return seconds[seconds.size() / 2]; }
};

}  // namespace

nlohmann::ordered_json run_tiling(bool quick) {
  const int repetitions = quick ? 1 : 3;
  std::vector<int> sizes = {10'000, 25'000, 50'000, 100'000, 200'000, 400'000};
  if (quick) sizes.resize(4);
  tiling::TilingOptions options;
  options.tile_size = 0.1;  // metres, on objects about 1 to 2 m across (mesotile-inspect's default)

  // The BLAS thread count changes the factorizations' time most: printed with the table. Unset
  // (and OMP_NUM_THREADS unset), the tiling pins OpenBLAS to one thread (parametrization.cpp).
  const char* blas_threads = std::getenv("OPENBLAS_NUM_THREADS");
  if (!blas_threads && std::getenv("OMP_NUM_THREADS")) blas_threads = "unset, OMP_NUM_THREADS set";
  std::printf("\ntiling::parametrize (tile %.2f m, symmetry %d, align %s; CHOLMOD on OpenBLAS, OPENBLAS_NUM_THREADS=%s; %d run%s each)\n",
              options.tile_size, options.symmetry, tiling::alignment_name(options.align), blas_threads ? blas_threads : "unset: 1, as the tiling pins it",
              repetitions, repetitions == 1 ? "" : "s");
  std::printf("%-12s %9s %8s %8s %8s %6s %6s %6s %6s %6s %6s %8s %8s %5s\n", "mesh", "triangles", "median s", "min s", "max s", "growth",
              "cones", "cut", "defect", "flip", "degen", "in 20%", "aniso95", "warn");
  // parametrize logs its warnings; in a table of 20 runs they would bury it, so they are listed
  // once per mesh below the table instead. Unless MESOTILE_LOG=debug asks for everything: then
  // parametrize's time per phase (docs/TILING.md "Time") is printed with each run.
  struct Skipped {
    std::string family;
    int triangles;
    double predicted_seconds;
  };
  std::vector<Skipped> skipped;
  const log::Level previous_threshold = log::threshold();
  if (previous_threshold != log::Level::Debug) log::set_threshold(log::Level::Error);
  std::vector<Row> rows;
  auto run = [&](const std::string& family, const geometry::TriangleMesh& mesh) {
    Row row;
    row.family = family;
    row.triangles = mesh.triangle_count();
    row.vertices = mesh.vertex_count();
    for (int r = 0; r < repetitions; ++r) {
      const auto t0 = Clock::now();
      row.result = tiling::parametrize(mesh, options, family + " " + std::to_string(row.triangles));
      row.seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
      // A run this long varies by a few per cent at most (the spread of the shorter sizes shows
      // it); repeating it would only make the section take half an hour.
      if (row.seconds.back() > kRepeatBelowSeconds) break;
    }
    std::sort(row.seconds.begin(), row.seconds.end());
    if (!rows.empty() && rows.back().family == family)
      row.growth = std::log(row.median() / rows.back().median()) / std::log(double(row.triangles) / double(rows.back().triangles));
    const auto& s = row.result.stats;
    char growth[16] = "-";
    if (row.growth != 0) std::snprintf(growth, sizeof growth, "%.2f", row.growth);
    std::printf("%-12s %9zu %8.3f %8.3f %8.3f %6s %6zu %6zu %6zu %6zu %6zu %7.1f%% %8.3f %5zu\n", family.c_str(), row.triangles, row.median(),
                row.seconds.front(), row.seconds.back(), growth,
                row.result.cones.size(), s.cut_edges, s.defect_edges, s.flipped_faces, s.degenerate_faces, 100 * s.scale_within_20,
                s.anisotropy_95, row.result.warnings.size());
    std::fflush(stdout);
    rows.push_back(std::move(row));
  };
  for (const auto& f : families())
    for (int t : sizes) {
      run(f.name, f.make(t));
      // The next size would take about (next / this)^growth times as long; past the budget it is reported
      // as skipped with that prediction instead of run.
      if (t == sizes.back()) break;
      const Row& last = rows.back();
      const double growth = last.growth > 0 ? last.growth : 1.5;
      const int next = *std::upper_bound(sizes.begin(), sizes.end(), t);
      const double predicted = last.median() * std::pow(double(next) / double(last.triangles), growth);
      if (predicted > kRunBudgetSeconds) {
        std::printf("%-12s %9d skipped: about %.0f s predicted (growth %.2f), over the %.0f s budget of one run\n", f.name.c_str(), next,
                    predicted, growth, kRunBudgetSeconds);
        skipped.push_back({f.name, next, predicted});
        break;
      }
    }
  // Spot, a scanned-and-remeshed model rather than a formula, Loop-subdivided to the same range.
  if (const auto shared = paths::shared_asset_dir()) {
    const auto spot = *shared / "models/spot/spot_triangulated.gltf";
    if (std::filesystem::exists(spot)) {
      scene::GltfOptions go;
      go.load_images = false;
      go.prepare_surfaces = false;
      const geometry::TriangleMesh base = scene::load_gltf(spot, go).meshes.at(0).mesh;
      for (int level = 0; level <= (quick ? 2 : 3); ++level) run("spot", level ? geometry::subdivide(base, level) : base);
    }
  }
  log::set_threshold(previous_threshold);

  std::string target;
  for (const auto& r : rows)
    if (r.family != "spot" && r.triangles > 90'000 && r.triangles < 110'000) {
      char line[96];
      std::snprintf(line, sizeof line, "%s%s %.2f s", target.empty() ? "" : ", ", r.family.c_str(), r.median());
      target += line;
    }
  std::printf("100k-triangle target (<= 2 s on 2 cores): %s\n", target.c_str());
  for (const auto& r : rows) {
    if (r.result.warnings.empty()) continue;
    std::set<std::string> unique(r.result.warnings.begin(), r.result.warnings.end());
    for (const auto& w : unique) std::printf("warning (%s %zu): %s\n", r.family.c_str(), r.triangles, w.c_str());
  }

  nlohmann::ordered_json json = nlohmann::ordered_json::array();
  for (const auto& r : rows) {
    const auto& s = r.result.stats;
    json.push_back({{"mesh", r.family},
                    {"triangles", r.triangles},
                    {"vertices", r.vertices},
                    {"repetitions", r.seconds.size()},
                    {"seconds_median", r.median()},
                    {"seconds_min", r.seconds.front()},
                    {"seconds_max", r.seconds.back()},
                    {"growth", r.growth},
                    {"cones", r.result.cones.size()},
                    {"cone_index_sum_quarters", s.cone_index_sum_quarters},
                    {"euler_characteristic", s.euler_characteristic},
                    {"cut_edges", s.cut_edges},
                    {"rotation_seams", s.rotation_seams},
                    {"defect_edges", s.defect_edges},
                    {"flipped_faces", s.flipped_faces},
                    {"degenerate_faces", s.degenerate_faces},
                    {"max_transition_error", s.max_transition_error},
                    {"scale_within_20", s.scale_within_20},
                    {"anisotropy_95", s.anisotropy_95},
                    {"tile_width_median", s.tile_width_median},
                    {"warnings", r.result.warnings}});
  }
  for (const auto& k : skipped)
    json.push_back({{"mesh", k.family}, {"triangles", k.triangles}, {"skipped", true}, {"predicted_seconds", k.predicted_seconds}});
  return json;
}

}  // namespace mesotile::bench
