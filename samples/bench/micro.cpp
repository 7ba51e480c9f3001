// The bench's repeatable small measurements, through Google Benchmark (repetitions, median, items per
// second): the walk and the reference marcher per shipped height map on a small table, and the SVD.
// The whole-bake and whole-frame measurements of main.cpp stay plain timers (one run of each is
// seconds long; Google Benchmark's repetition model does not fit them on a shared 2-core machine).
#include "micro.h"

#include <mesotile/core/paths.h>
#include <mesotile/vdm/bake.h>
#include <mesotile/vdm/compression.h>
#include <mesotile/vdm/height_field.h>

#include <benchmark/benchmark.h>

#include <memory>
#include <numbers>
#include <string>
#include <vector>

namespace mesotile::bench {

namespace {

vdm::BakeParameters small_table() { return table_sampling(16, 8, 8, 5); }

void register_material(const std::string& name) {
  const auto field = std::make_shared<vdm::HeightField>(vdm::load_height_field(paths::asset_dir() / "textures" / (name + "_height.png"), {}));
  benchmark::RegisterBenchmark(("walk/" + name).c_str(), [field](benchmark::State& state) {
    vdm::BakeOptions o;
    o.threads = 1;
    std::size_t rays = 0;
    for (auto _ : state) {
      const auto table = vdm::bake_table(*field, small_table(), o);
      benchmark::DoNotOptimize(table.distance.data());
      rays += table.dims.samples();
    }
    state.SetItemsProcessed(std::int64_t(rays));
  })->Unit(benchmark::kMillisecond)->UseRealTime();  // the bake runs on its own thread
  benchmark::RegisterBenchmark(("reference-marcher/" + name).c_str(), [field](benchmark::State& state) {
    // The rays of one texel row of the small table (flat and convex slices), half-pixel steps.
    const auto p = small_table();
    const auto theta = vdm::polar_angle_samples(p.polar_angles, p.max_polar_angle_deg * std::numbers::pi / 180);
    const auto c = vdm::curvature_samples(p.curvatures, p.curvature_max);
    const double step = p.march_step / field->width();
    std::size_t rays = 0;
    for (auto _ : state) {
      for (int x = 0; x < p.texels; ++x)
        for (double t : theta)
          for (double k : c) {
            benchmark::DoNotOptimize(vdm::march_reference(*field, p.depth, (x + 0.5) / p.texels, 0.5, t, 0.7, k, step));
            ++rays;
          }
    }
    state.SetItemsProcessed(std::int64_t(rays));
  })->Unit(benchmark::kMillisecond)->UseRealTime();  // the bake runs on its own thread
}

}  // namespace

int run_micro(const std::string& json_path, double min_time) {
  for (const char* name : {"bricks", "pebbles", "weave", "rivets"}) register_material(name);
  const auto field = vdm::load_height_field(paths::asset_dir() / "textures/bricks_height.png", {});
  const auto table = std::make_shared<vdm::ViewDependentTable>(vdm::bake_table(field, small_table()));
  for (int rank : {8, 16}) {
    benchmark::RegisterBenchmark(("svd/rank-" + std::to_string(rank)).c_str(), [table, rank](benchmark::State& state) {
      for (auto _ : state) benchmark::DoNotOptimize(vdm::compress_table(*table, rank).weights.data());
      state.SetItemsProcessed(std::int64_t(state.iterations() * table->dims.samples()));
    })->Unit(benchmark::kMillisecond)->UseRealTime();  // the bake runs on its own thread
  }
  std::vector<std::string> args = {"mesotile-bench", "--benchmark_min_time=" + std::to_string(min_time),
                                   "--benchmark_repetitions=3", "--benchmark_report_aggregates_only=true"};
  if (!json_path.empty()) {
    args.push_back("--benchmark_out=" + json_path);
    args.push_back("--benchmark_out_format=json");
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  int argc = int(argv.size());
  benchmark::Initialize(&argc, argv.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace mesotile::bench
