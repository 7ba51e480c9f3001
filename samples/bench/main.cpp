// mesotile-bench [bake|memory|render|reference|tiling|micro|all] [--json FILE] [--quick] [--shadows on|off|both]:
// the measurements of DESIGN 9 and issues 8, 12 and 14. Prints tables and writes JSON (nlohmann-json). Timings on a
// shared 2-core machine with llvmpipe: compare within one run, and for the render modes within one round of an
// interleaved run (ratios with their spread over rounds), never across runs.
#include <mesotile/core/error.h>
#include <mesotile/core/file.h>
#include <mesotile/core/log.h>
#include <mesotile/core/paths.h>
#include <mesotile/material/material.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/context.h>
#include <mesotile/render/gpu_material.h>
#include <mesotile/render/reference_mesh.h>
#include <mesotile/render/scene_loader.h>
#include <mesotile/vdm/bake.h>
#include <mesotile/vdm/compression.h>
#include <mesotile/vdm/height_field.h>

#include "micro.h"
#include "stats.h"
#include "tiling.h"

#include <CLI/CLI.hpp>
#include <epoxy/gl.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

using namespace mesotile;
using json = nlohmann::ordered_json;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

vdm::BakeParameters default_table() { return {}; }
vdm::BakeParameters paper_table() { return bench::table_sampling(128, 32, 8, 16); }  // DESIGN 3: the paper's size

struct BakeRun {
  std::string name;
  int threads = 0;
  double seconds = 0;
  std::uint64_t rays = 0;
};

BakeRun run_bake(const std::string& name, const vdm::HeightField& field, const vdm::BakeParameters& p, int threads) {
  vdm::BakeOptions o;
  o.threads = threads;
  const auto t0 = Clock::now();
  const auto table = vdm::bake_table(field, p, o);
  return {name, threads, seconds_since(t0), std::uint64_t(table.dims.samples())};
}

// The reference marcher (fixed step of half a height-map pixel) on every `stride`-th texel of a
// table, extrapolated to the whole table: seconds for the full table on `threads` (ideal split).
double reference_seconds(const vdm::HeightField& field, const vdm::BakeParameters& p, int stride, int threads) {
  const auto dims = vdm::table_dimensions(p, field.width(), field.height());
  const auto theta = vdm::polar_angle_samples(dims.n_theta, p.max_polar_angle_deg * 3.14159265358979 / 180);
  const auto phi = vdm::azimuth_samples(dims.n_phi);
  const auto c = vdm::curvature_samples(dims.n_c, p.curvature_max);
  const double step = p.march_step / field.width();
  std::uint64_t rays = 0;
  const auto t0 = Clock::now();
  for (int ci = 0; ci < dims.n_c; ++ci)
    for (int pi = 0; pi < dims.n_phi; ++pi)
      for (int ti = 0; ti < dims.n_theta; ++ti)
        for (int y = 0; y < dims.ny; y += stride)
          for (int x = 0; x < dims.nx; x += stride) {
            vdm::march_reference(field, p.depth, (x + 0.5) / dims.nx, (y + 0.5) / dims.ny, theta[ti], phi[pi], c[ci], step);
            ++rays;
          }
  return seconds_since(t0) * double(dims.samples()) / double(rays) / threads;
}

vdm::HeightField bricks_field() { return vdm::load_height_field(paths::asset_dir() / "textures/bricks_height.png", {}); }

void bench_bake(json& out, bool quick) {
  const auto field = bricks_field();
  std::vector<BakeRun> runs;
  for (int threads : {1, 2}) runs.push_back(run_bake("default", field, default_table(), threads));
  if (!quick)
    for (int threads : {2, 1}) runs.push_back(run_bake("paper", field, paper_table(), threads));
  // The same default table for each shipped height map: the cost follows the field (how far grazing
  // rays travel above it before they hit).
  for (const char* material : {"pebbles", "weave", "rivets"}) {
    const auto other = vdm::load_height_field(paths::asset_dir() / "textures" / (std::string(material) + "_height.png"), {});
    runs.push_back(run_bake(std::string("default/") + material, other, default_table(), 2));
  }
  const double ref_default = reference_seconds(field, default_table(), 4, 2);
  const double ref_paper = quick ? 0 : reference_seconds(field, paper_table(), 16, 2);
  // Growth: texels, azimuths, polar angles, curvatures doubled from the default, 2 threads.
  std::vector<std::pair<std::string, vdm::BakeParameters>> growth;
  for (int t : {16, 32, 64, 128}) { auto p = default_table(); p.texels = t; growth.push_back({"texels=" + std::to_string(t), p}); }
  for (int a : {8, 16, 32}) { auto p = default_table(); p.azimuths = a; growth.push_back({"azimuths=" + std::to_string(a), p}); }
  for (int a : {4, 8, 16}) { auto p = default_table(); p.polar_angles = a; growth.push_back({"polar_angles=" + std::to_string(a), p}); }
  for (int c : {1, 5, 9, 17}) { auto p = default_table(); p.curvatures = c; growth.push_back({"curvatures=" + std::to_string(c), p}); }
  std::printf("\nbake (bricks 256x256 unless named, 2-core machine)\n%-16s %7s %10s %12s %10s\n", "table", "threads", "seconds", "rays", "Mrays/s");
  json& bake = out["bake"] = json::array();
  for (const auto& r : runs) {
    std::printf("%-16s %7d %10.3f %12llu %10.2f\n", r.name.c_str(), r.threads, r.seconds, (unsigned long long)r.rays, r.rays / r.seconds / 1e6);
    bake.push_back({{"table", r.name}, {"threads", r.threads}, {"seconds", r.seconds}, {"rays", r.rays}});
  }
  std::printf("reference marcher (extrapolated from a subset, 2 threads): default %.2f s, paper %.2f s\n", ref_default, ref_paper);
  auto seconds_of = [&](const std::string& name, int threads) {
    for (const auto& r : runs)
      if (r.name == name && r.threads == threads) return r.seconds;
    return 0.0;
  };
  const double speedup_default = ref_default / seconds_of("default", 2);
  const double speedup_paper = quick ? 0 : ref_paper / seconds_of("paper", 2);
  std::printf("speed-up over the reference marcher (2 threads each): default %.1fx, paper %.1fx\n", speedup_default, speedup_paper);
  out["reference_marcher_seconds"] = {
      {"default", ref_default}, {"paper", ref_paper}, {"speedup_default", speedup_default}, {"speedup_paper", speedup_paper}};
  std::printf("%-18s %10s %12s\n", "growth", "seconds", "rays");
  json& rows = out["bake_growth"] = json::array();
  for (std::size_t i = 0; i < growth.size(); ++i) {
    if (quick && i % 2) continue;
    const BakeRun r = run_bake(growth[i].first, field, growth[i].second, 2);
    std::printf("%-18s %10.3f %12llu\n", r.name.c_str(), r.seconds, (unsigned long long)r.rays);
    rows.push_back({{"case", r.name}, {"seconds", r.seconds}, {"rays", r.rays}});
  }
}

// Everything the GPU holds for the table of a material, counted by the vdm API
// (CompressionReport::gpu_raw_bytes / gpu_compressed_bytes = vdm::gpu_table_bytes: the raw atlas
// RG16F = d and coverage; the compressed form's W layers, RGBA16F or RGBA8, with theta_max of the
// convex slices in their channels, and E RGBA32F; every allocated mip level), beside the older count
// (CompressionReport: raw d + coverage, W + E, theta_max apart). The maps (albedo, normal, height)
// are counted in the render section, from the loaded material.
void bench_memory(json& out, bool quick) {
  const auto field = bricks_field();
  std::printf("\nmemory and compression (bricks; GPU = vdm::gpu_table_bytes, everything the GPU holds; vdm = the older count)\n"
              "%-8s %4s %4s %4s %9s %12s %12s %8s %12s %12s %10s %8s\n",
              "table", "rank", "wt", "bits", "d rms %", "GPU raw", "GPU compr.", "GPU x", "vdm W+E", "vdm theta", "vdm x", "W+E x");
  json& rows = out["memory"] = json::array();
  for (const auto& [name, params] : {std::pair{"default", default_table()}, std::pair{"paper", paper_table()}}) {
    if (quick && std::string(name) == "paper") continue;
    const auto table = vdm::bake_table(field, params);
    for (int rank : {4, 6, 8, 12, 16, 24, 32})
      for (auto weighting : {vdm::ColumnWeighting::None, vdm::ColumnWeighting::CosTheta})
        for (int bits : {16, 8}) {
          vdm::CompressionOptions o;
          o.rank = rank;
          o.weighting = weighting;
          o.weight_bits = bits;
          const auto rep = vdm::measure_compression(table, vdm::compress_table(table, o));
          const std::uint64_t vdm_whole = rep.compressed_bytes + rep.theta_max_bytes;
          const char* w = weighting == vdm::ColumnWeighting::None ? "none" : "cos";
          const double gpu_ratio = double(rep.gpu_raw_bytes) / double(rep.gpu_compressed_bytes);
          std::printf("%-8s %4d %4s %4d %9.2f %12llu %12llu %8.2f %12llu %12llu %10.2f %8.2f\n", name, rank, w, bits, 100 * rep.rms_fraction,
                      (unsigned long long)rep.gpu_raw_bytes, (unsigned long long)rep.gpu_compressed_bytes, gpu_ratio,
                      (unsigned long long)rep.compressed_bytes, (unsigned long long)rep.theta_max_bytes,
                      double(rep.raw_bytes) / double(vdm_whole), double(rep.raw_bytes) / double(rep.compressed_bytes));
          rows.push_back({{"table", name},
                          {"rank", rank},
                          {"weighting", w},
                          {"weight_bits", bits},
                          {"gpu_raw_bytes", rep.gpu_raw_bytes},
                          {"gpu_compressed_bytes", rep.gpu_compressed_bytes},
                          {"gpu_ratio", gpu_ratio},
                          {"raw_bytes", rep.raw_bytes},
                          {"compressed_bytes", rep.compressed_bytes},
                          {"theta_max_bytes", rep.theta_max_bytes},
                          {"ratio_whole", double(rep.raw_bytes) / double(vdm_whole)},
                          {"ratio_w_e_only", double(rep.raw_bytes) / double(rep.compressed_bytes)},
                          {"rms_fraction", rep.rms_fraction},
                          {"max_fraction", rep.max_fraction}});
        }
  }
  std::printf("GPU x: everything raw / everything compressed; vdm x: raw / (W + E + theta_max); W+E x: the old ratio without theta_max\n");
}

// The modes of the render section, in the order each round runs them.
const std::vector<std::string> kModes = {"vdm", "vdm-compressed", "pom-16", "pom-32", "pom-64", "normal", "reference"};

// Per-round ratios of one size and shadow state: numerator / denominator of that round's times.
struct RatioDef {
  const char* name;
  const char* numerator;
  const char* denominator;
};
constexpr RatioDef kRatios[] = {{"vdm/pom-32", "vdm", "pom-32"},
                                {"vdm/pom-16", "vdm", "pom-16"},
                                {"vdm/normal", "vdm", "normal"},
                                {"vdm-compressed/vdm", "vdm-compressed", "vdm"}};

// One frame of `mode`, finished: wall milliseconds. On llvmpipe the frame is rasterised by its
// threads at the flush, so the time up to glFinish is the frame's cost.
double frame_ms(render::LoadedScene& scene, const scene::Camera& camera, const scene::DirectionalLight& light, int w, int h,
                const render::RenderMode& mode) {
  const auto t0 = Clock::now();
  scene.renderer->render(camera, light, w, h, mode);
  glFinish();
  return seconds_since(t0) * 1e3;
}

json ratio_json(const bench::Spread& s) { return {{"median", s.median}, {"min", s.min}, {"max", s.max}, {"rounds", s.count}}; }

// GL_TIME_ELAPSED is not reported: on llvmpipe its value is not the frame's (docs/PERFORMANCE.md,
// "GPU timer"); wall time to glFinish is.
void bench_render(json& out, render::LoadedScene& scene, bool quick, const std::vector<bool>& shadow_states, const std::string& renderer) {
  const auto camera = scene.camera();
  const auto light = scene.description.light;
  std::vector<std::pair<int, int>> sizes = {{1280, 720}};
  if (!quick) sizes.insert(sizes.begin(), {{320, 180}, {640, 360}});
  const int rounds = quick ? 3 : 7, frames = quick ? 1 : 3;
  std::vector<render::RenderMode> modes;
  for (const auto& name : kModes) modes.push_back(*render::parse_render_mode(name));
  out["renderer"] = renderer;
  out["render_rounds"] = {{"rounds", rounds}, {"frames_per_mode_per_round", frames}, {"reference_frames_per_round", 1}, {"order", kModes}};
  json& rows = out["render"] = json::array();
  json& ratio_rows = out["render_ratios"] = json::array();
  std::vector<std::string> ratio_lines;
  for (bool shadows : shadow_states) {
    // The shadow map pass draws every object with its mode's displaced caster at the shadow map's
    // fixed resolution: on llvmpipe it dominates small frames (docs/PERFORMANCE.md).
    scene.renderer->set_shadows(shadows);
    std::printf("\nrender (torus.glb + bricks, shadow pass %s, %s; %d interleaved rounds of %d frame%s per mode)\n%-16s %10s %10s %10s %10s\n",
                shadows ? "on" : "off", renderer.c_str(), rounds, frames, frames == 1 ? "" : "s", "mode", "size", "median ms", "min", "max");
    for (auto [w, h] : sizes) {
      // round_ms[m][r]: the median of mode m's frames in round r.
      std::vector<std::vector<double>> round_ms(modes.size());
      render::capture_offscreen({w, h, 1, false}, [&] {
        for (const auto& mode : modes) frame_ms(scene, camera, light, w, h, mode);  // warm-up (reference mesh, shaders)
        // Within a round the modes alternate frame by frame (vdm, vdm-compressed, ..., vdm, ...),
        // so that load from other processes falls on every mode of the round alike.
        for (int r = 0; r < rounds; ++r) {
          std::vector<std::vector<double>> f(modes.size());
          for (int i = 0; i < frames; ++i)
            for (std::size_t m = 0; m < modes.size(); ++m)
              // The reference (tessellated on the fly) is 5-10x slower than the others: one frame
              // a round, long enough to need no averaging, keeps the section within minutes.
              if (i == 0 || kModes[m] != "reference") f[m].push_back(frame_ms(scene, camera, light, w, h, modes[m]));
          for (std::size_t m = 0; m < modes.size(); ++m) round_ms[m].push_back(bench::spread(f[m]).median);
        }
      });
      std::map<std::string, const std::vector<double>*> by_name;
      for (std::size_t m = 0; m < modes.size(); ++m) {
        const auto s = bench::spread(round_ms[m]);
        by_name[kModes[m]] = &round_ms[m];
        std::printf("%-16s %5dx%-4d %10.2f %10.2f %10.2f\n", kModes[m].c_str(), w, h, s.median, s.min, s.max);
        rows.push_back({{"mode", kModes[m]},
                        {"width", w},
                        {"height", h},
                        {"shadows", shadows},
                        {"wall_ms", s.median},
                        {"wall_ms_min", s.min},
                        {"wall_ms_max", s.max},
                        {"wall_ms_rounds", round_ms[m]}});
      }
      json ratios = json::object();
      std::string line = std::to_string(w) + "x" + std::to_string(h) + (shadows ? " shadows on " : " shadows off");
      for (const auto& def : kRatios) {
        const auto& num = *by_name[def.numerator];
        const auto& den = *by_name[def.denominator];
        std::vector<double> per_round;
        for (std::size_t r = 0; r < num.size(); ++r) per_round.push_back(num[r] / den[r]);
        const auto s = bench::spread(per_round);
        ratios[def.name] = ratio_json(s);
        char part[96];
        std::snprintf(part, sizeof part, "  %s %.2f [%.2f-%.2f]", def.name, s.median, s.min, s.max);
        line += part;
      }
      ratio_rows.push_back({{"width", w}, {"height", h}, {"shadows", shadows}, {"ratios", ratios}});
      ratio_lines.push_back(line);
    }
  }
  std::printf("\nratios of wall time within each round: median [min-max] over %d rounds\n", rounds);
  for (const auto& l : ratio_lines) std::printf("%s\n", l.c_str());

  // The whole material on the GPU: its maps (albedo, normal, height, with their mips) beside
  // either table.
  const auto& material = *scene.materials.begin()->second;
  const std::size_t raw_table = material.table().gpu_bytes(), compressed_table = material.compressed_gpu_bytes();
  const std::size_t maps = material.gpu_bytes() - raw_table;
  out["gpu_bytes"] = {{"maps", maps},
                      {"raw_table", raw_table},
                      {"compressed_table", compressed_table},
                      {"raw_material", maps + raw_table},
                      {"compressed_material", maps + compressed_table},
                      {"material_ratio", double(maps + raw_table) / double(maps + compressed_table)},
                      {"fetches_raw", material.table().fetches_per_lookup()},
                      {"fetches_compressed", material.compressed_table().fetches_per_lookup()}};
  std::printf("GPU bytes of the default bricks material: maps %zu; raw table %zu, compressed table %zu; whole material raw %zu, compressed %zu "
              "(%.2fx); fetches per lookup raw %d, compressed %d\n",
              maps, raw_table, compressed_table, maps + raw_table, maps + compressed_table,
              double(maps + raw_table) / double(maps + compressed_table), material.table().fetches_per_lookup(),
              material.compressed_table().fetches_per_lookup());
}

// True once the material has features.refine_steps (the VDM hit refinement of issue 13); until
// then the refinement section says it has nothing to measure.
template <class Features>
constexpr bool kHasRefineSteps = requires(Features f) { f.refine_steps = 1; };

// vdm at 1280x720 with features.refine_steps 0, 1, 2 and 4, the steps interleaved over rounds, as
// the material file would set them (the parsed material changed, then surface_params_of).
template <class Material>
void bench_refine(json& out, render::LoadedScene& scene, bool quick, const std::vector<bool>& shadow_states) {
  if constexpr (!kHasRefineSteps<decltype(Material::features)>) {
    std::printf("\nrefinement steps: this build's materials have no features.refine_steps; nothing measured\n");
    out["refine_steps"] = nullptr;
  } else {
    const Material base = scene.material_files.begin()->second;
    render::GpuMaterial& gpu = *scene.materials.begin()->second;
    const render::SurfaceParams saved = gpu.params();
    const auto camera = scene.camera();
    const auto light = scene.description.light;
    const auto mode = *render::parse_render_mode("vdm");
    const std::vector<int> steps = {0, 1, 2, 4};
    const int rounds = quick ? 3 : 7, frames = quick ? 1 : 3, w = 1280, h = 720;
    json rows = json::array();
    for (bool shadows : shadow_states) {
      scene.renderer->set_shadows(shadows);
      std::vector<std::vector<double>> round_ms(steps.size());
      render::capture_offscreen({w, h, 1, false}, [&] {
        std::vector<render::SurfaceParams> params;
        for (int n : steps) {
          Material m = base;
          m.features.refine_steps = n;
          params.push_back(render::surface_params_of(m, saved.tile_aspect));
        }
        for (int r = -1; r < rounds; ++r) {  // round -1: warm-up
          std::vector<std::vector<double>> f(steps.size());
          for (int k = 0; k < (r < 0 ? 1 : frames); ++k)
            for (std::size_t i = 0; i < steps.size(); ++i) {  // the steps alternate frame by frame
              gpu.params() = params[i];
              f[i].push_back(frame_ms(scene, camera, light, w, h, mode));
            }
          if (r >= 0)
            for (std::size_t i = 0; i < steps.size(); ++i) round_ms[i].push_back(bench::spread(f[i]).median);
        }
      });
      gpu.params() = saved;
      std::printf("\nvdm refinement steps (1280x720, shadow pass %s, %d interleaved rounds)\n%6s %10s %10s %10s %22s\n", shadows ? "on" : "off",
                  rounds, "steps", "median ms", "min", "max", "/ steps 0: med [range]");
      for (std::size_t i = 0; i < steps.size(); ++i) {
        const auto s = bench::spread(round_ms[i]);
        std::vector<double> ratio;
        for (std::size_t r = 0; r < round_ms[i].size(); ++r) ratio.push_back(round_ms[i][r] / round_ms[0][r]);
        const auto q = bench::spread(ratio);
        std::printf("%6d %10.2f %10.2f %10.2f %10.2f [%.2f-%.2f]\n", steps[i], s.median, s.min, s.max, q.median, q.min, q.max);
        rows.push_back({{"refine_steps", steps[i]},
                        {"shadows", shadows},
                        {"wall_ms", s.median},
                        {"wall_ms_min", s.min},
                        {"wall_ms_max", s.max},
                        {"ratio_to_0", ratio_json(q)}});
      }
    }
    out["refine_steps"] = rows;
  }
}

// The reference's CPU cost (render::build_reference, DESIGN 7: the refined, welded base that the
// GPU tessellates and displaces each frame) for the render section's object at each Loop level up
// to the automatic one, the levels interleaved over rounds. Its per-frame GPU cost is the render
// section's "reference" mode.
void bench_reference(json& out, render::LoadedScene& scene, bool quick) {
  const auto& object = scene.renderer->object(0);
  const auto& material = *object.material;
  render::ReferenceParams params;
  params.depth = material.params().depth;
  params.repeat = material.params().repeat;
  const int auto_level = render::reference_level(object.mesh, material.height_field(), params);
  const int rounds = quick ? 1 : 3;
  std::vector<std::vector<double>> seconds(std::size_t(auto_level) + 1);
  std::vector<std::size_t> triangles(seconds.size());
  for (int r = 0; r < rounds; ++r)
    for (int level = 0; level <= auto_level; ++level) {
      params.level = level;
      const auto t0 = Clock::now();
      const auto reference = render::build_reference(object.mesh, material.height_field(), params);
      seconds[std::size_t(level)].push_back(seconds_since(t0));
      triangles[std::size_t(level)] = reference.mesh.triangle_count();
    }
  std::printf("\nreference build (render::build_reference of %s, %zu triangles; automatic level %d; %d round%s)\n%5s %10s %10s %10s %10s\n",
              object.name.c_str(), object.mesh.triangle_count(), auto_level, rounds, rounds == 1 ? "" : "s", "level", "triangles",
              "median s", "min s", "max s");
  json rows = json::array();
  for (std::size_t level = 0; level < seconds.size(); ++level) {
    const auto s = bench::spread(seconds[level]);
    std::printf("%5zu %10zu %10.3f %10.3f %10.3f\n", level, triangles[level], s.median, s.min, s.max);
    rows.push_back({{"level", level}, {"triangles", triangles[level]}, {"seconds_median", s.median}, {"seconds_min", s.min}, {"seconds_max", s.max}});
  }
  out["reference_build"] = {{"object", object.name}, {"base_triangles", object.mesh.triangle_count()}, {"auto_level", auto_level}, {"levels", rows}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mesotile-bench: bake, memory, render, reference, tiling and micro measurements (DESIGN 9, docs/PERFORMANCE.md)"};
  std::string what = "all", json_path, shadows = "both";
  bool quick = false, no_shadows = false;
  app.add_option("what", what,
                 "what to measure (reference: the true-displacement mesh per Loop level; tiling: engine tile coordinates on 10k to "
                 "400k triangles; micro: Google Benchmark runs of the walk, the reference marcher and the SVD)")
      ->check(CLI::IsMember({"bake", "memory", "render", "reference", "tiling", "micro", "all"}));
  app.add_option("--json", json_path, "also write the measurements as JSON to this file");
  app.add_flag("--quick", quick,
               "smaller run: no paper-size table, one screen size, 3 rounds of 1 frame per mode, one reference round, tiling up to 100k "
               "triangles once each");
  app.add_option("--shadows", shadows, "render with the shadow pass on, off or both")->check(CLI::IsMember({"on", "off", "both"}));
  app.add_flag("--no-shadows", no_shadows, "the same as --shadows off");
  CLI11_PARSE(app, argc, argv);
  if (no_shadows) shadows = "off";
  std::vector<bool> shadow_states;
  if (shadows != "off") shadow_states.push_back(true);
  if (shadows != "on") shadow_states.push_back(false);
  auto wants = [&](const char* section) { return what == section || what == "all"; };
  try {
    json out = json::object();
    const auto t0 = Clock::now();
    if (wants("bake")) bench_bake(out, quick);
    std::unique_ptr<render::GLContext> context;
    if (wants("render") || wants("reference")) {
      context = render::GLContext::create({.kind = render::ContextKind::Headless, .debug = false});
      context->make_current();
    }
    if (wants("memory")) bench_memory(out, quick);
    if (wants("render") || wants("reference")) {
      auto scene = render::load_scene(paths::asset_dir() / "meshes/torus.glb", paths::material_dir() / "bricks.toml");
      if (wants("render")) bench_render(out, scene, quick, shadow_states, context->renderer());
      if (wants("render")) bench_refine<material::Material>(out, scene, quick, shadow_states);
      if (wants("reference")) bench_reference(out, scene, quick);
    }
    if (wants("tiling")) out["tiling"] = bench::run_tiling(quick);
    if (wants("micro")) {
      const std::string micro_json = json_path.empty() ? "" : json_path.substr(0, json_path.rfind('.')) + "-micro.json";
      bench::run_micro(micro_json, quick ? 0.05 : 0.3);
      if (!micro_json.empty()) out["micro_json"] = micro_json;
    }
    out["total_seconds"] = seconds_since(t0);
    std::printf("\ntotal %.1f s\n", seconds_since(t0));
    if (!json_path.empty()) write_file_atomic(json_path, out.dump(2) + "\n");
  } catch (const Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
