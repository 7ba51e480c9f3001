// mesotile-bench [bake|render|memory|tiling|micro|all] [--json FILE] [--quick] [--shadows on|off|both]: the measurements of
// DESIGN 9, issue 8 and (tiling) issue 12. Prints tables and writes JSON. Timings on a shared 2-core machine with llvmpipe:
// compare within one run (ratios), never across runs.
#include <mesotile/core/error.h>
#include <mesotile/core/file.h>
#include <mesotile/core/log.h>
#include <mesotile/core/paths.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/context.h>
#include <mesotile/render/scene_loader.h>
#include <mesotile/vdm/bake.h>
#include <mesotile/vdm/compression.h>
#include <mesotile/vdm/height_field.h>

#include "micro.h"
#include "tiling.h"

#include <CLI/CLI.hpp>
#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

using namespace mesotile;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Json {
  std::ostringstream out;
  bool first = true;
  void key(const std::string& k) {
    out << (first ? "" : ",\n") << "  \"" << k << "\": ";
    first = false;
  }
};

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

void bench_bake(Json& json, bool quick) {
  const auto field = vdm::load_height_field(paths::asset_dir() / "textures/bricks_height.png", {});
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
  json.key("bake");
  json.out << "[";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    std::printf("%-16s %7d %10.3f %12llu %10.2f\n", r.name.c_str(), r.threads, r.seconds, (unsigned long long)r.rays, r.rays / r.seconds / 1e6);
    json.out << (i ? "," : "") << "{\"table\":\"" << r.name << "\",\"threads\":" << r.threads << ",\"seconds\":" << r.seconds
             << ",\"rays\":" << r.rays << "}";
  }
  json.out << "]";
  std::printf("reference marcher (extrapolated from a subset, 2 threads): default %.2f s, paper %.2f s\n", ref_default, ref_paper);
  auto seconds_of = [&](const std::string& name, int threads) {
    for (const auto& r : runs)
      if (r.name == name && r.threads == threads) return r.seconds;
    return 0.0;
  };
  const double speedup_default = ref_default / seconds_of("default", 2);
  const double speedup_paper = quick ? 0 : ref_paper / seconds_of("paper", 2);
  std::printf("speed-up over the reference marcher (2 threads each): default %.1fx, paper %.1fx\n", speedup_default, speedup_paper);
  json.key("reference_marcher_seconds");
  json.out << "{\"default\":" << ref_default << ",\"paper\":" << ref_paper << ",\"speedup_default\":" << speedup_default
           << ",\"speedup_paper\":" << speedup_paper << "}";
  std::printf("%-18s %10s %12s\n", "growth", "seconds", "rays");
  json.key("bake_growth");
  json.out << "[";
  for (std::size_t i = 0; i < growth.size(); ++i) {
    if (quick && i % 2) continue;
    const BakeRun r = run_bake(growth[i].first, field, growth[i].second, 2);
    std::printf("%-18s %10.3f %12llu\n", r.name.c_str(), r.seconds, (unsigned long long)r.rays);
    json.out << (json.out.str().back() == '[' ? "" : ",") << "{\"case\":\"" << r.name << "\",\"seconds\":" << r.seconds << ",\"rays\":" << r.rays << "}";
  }
  json.out << "]";
}

void bench_memory(Json& json, bool quick) {
  const auto field = vdm::load_height_field(paths::asset_dir() / "textures/bricks_height.png", {});
  std::printf("\nmemory and compression (bricks)\n%-8s %5s %9s %12s %12s %12s %10s %12s\n", "table", "rank", "weighting", "raw bytes", "compressed", "theta_max",
              "d rms %", "ratio");
  json.key("memory");
  json.out << "[";
  bool first = true;
  for (const auto& [name, params] : {std::pair{"default", default_table()}, std::pair{"paper", paper_table()}}) {
    if (quick && std::string(name) == "paper") continue;
    const auto table = vdm::bake_table(field, params);
    for (int rank : {4, 6, 8, 12, 16, 24, 32})
      for (auto weighting : {vdm::ColumnWeighting::None, vdm::ColumnWeighting::CosTheta}) {
        vdm::CompressionOptions o;
        o.rank = rank;
        o.weighting = weighting;
        const auto rep = vdm::measure_compression(table, vdm::compress_table(table, o));
        const char* w = weighting == vdm::ColumnWeighting::None ? "none" : "cos";
        std::printf("%-8s %5d %9s %12llu %12llu %12llu %10.2f %12.2f\n", name, rank, w, (unsigned long long)rep.raw_bytes,
                    (unsigned long long)rep.compressed_bytes, (unsigned long long)rep.theta_max_bytes, 100 * rep.rms_fraction,
                    double(rep.raw_bytes) / double(rep.compressed_bytes));
        json.out << (first ? "" : ",") << "{\"table\":\"" << name << "\",\"rank\":" << rank << ",\"weighting\":\"" << w
                 << "\",\"raw_bytes\":" << rep.raw_bytes << ",\"compressed_bytes\":" << rep.compressed_bytes
                 << ",\"theta_max_bytes\":" << rep.theta_max_bytes << ",\"rms_fraction\":" << rep.rms_fraction
                 << ",\"max_fraction\":" << rep.max_fraction << "}";
        first = false;
      }
  }
  json.out << "]";
}

void bench_render(Json& json, bool quick, const std::vector<bool>& shadow_states) {
  auto context = render::GLContext::create({.kind = render::ContextKind::Headless, .debug = false});
  context->make_current();
  auto scene = render::load_scene(paths::asset_dir() / "meshes/torus.glb", paths::material_dir() / "bricks.toml");
  const auto camera = scene.camera();
  const auto light = scene.description.light;
  const std::vector<std::string> modes = {"normal", "pom-16", "pom-32", "pom-64", "vdm", "vdm-compressed", "reference"};
  std::vector<std::pair<int, int>> sizes = {{1280, 720}};
  if (!quick) sizes.insert(sizes.begin(), {{320, 180}, {640, 360}});
  const int frames = quick ? 3 : 8;
  GLuint query = 0;
  glGenQueries(1, &query);
  json.key("renderer");
  json.out << "\"" << context->renderer() << "\"";
  json.key("render");
  json.out << "[";
  bool first = true;
  std::vector<std::string> ratio_lines;
  for (bool shadows : shadow_states) {
    // The shadow map pass draws every object with its mode's displaced caster at the shadow map's
    // fixed resolution: on llvmpipe it dominates small frames (docs/PERFORMANCE.md).
    scene.renderer->set_shadows(shadows);
    std::printf("\nrender (torus.glb + bricks, shadow pass %s, %s)\n%-16s %10s %12s %12s\n", shadows ? "on" : "off", context->renderer().c_str(),
                "mode", "size", "gpu ms", "wall ms");
    for (auto [w, h] : sizes) {
      std::vector<double> wall_of(modes.size(), 0.0);
      for (std::size_t m = 0; m < modes.size(); ++m) {
        const std::string& name = modes[m];
        const auto mode = render::parse_render_mode(name);
        if (!mode) continue;
        std::vector<double> gpu, wall;
        render::capture_offscreen({w, h, 1, false}, [&] {
          scene.renderer->render(camera, light, w, h, *mode);  // warm-up (reference mesh, shaders)
          glFinish();
          for (int f = 0; f < frames; ++f) {
            const auto t0 = Clock::now();
            glBeginQuery(GL_TIME_ELAPSED, query);
            scene.renderer->render(camera, light, w, h, *mode);
            // llvmpipe rasterizes lazily, at a flush: without this glFinish the query measures
            // command submission only (3 ms for a 28 ms frame).
            glFinish();
            glEndQuery(GL_TIME_ELAPSED);
            GLuint64 ns = 0;
            glGetQueryObjectui64v(query, GL_QUERY_RESULT, &ns);
            wall.push_back(seconds_since(t0) * 1e3);
            gpu.push_back(double(ns) * 1e-6);
          }
        });
        std::sort(gpu.begin(), gpu.end());
        std::sort(wall.begin(), wall.end());
        const double g = gpu[gpu.size() / 2], wl = wall[wall.size() / 2];
        wall_of[m] = wl;
        std::printf("%-16s %5dx%-4d %12.2f %12.2f\n", name.c_str(), w, h, g, wl);
        json.out << (first ? "" : ",") << "{\"mode\":\"" << name << "\",\"width\":" << w << ",\"height\":" << h
                 << ",\"shadows\":" << (shadows ? "true" : "false") << ",\"gpu_ms\":" << g << ",\"wall_ms\":" << wl << "}";
        first = false;
      }
      // The ratios, from this run's wall times (modes: 0 normal, 2 pom-32, 4 vdm, 5 compressed).
      char line[256];
      std::snprintf(line, sizeof line, "%dx%d shadows %-3s  vdm/normal %.2f  vdm/pom-32 %.2f  vdm-compressed/vdm %.2f", w, h, shadows ? "on" : "off",
                    wall_of[4] / wall_of[0], wall_of[4] / wall_of[2], wall_of[5] / wall_of[4]);
      ratio_lines.push_back(line);
    }
  }
  json.out << "]";
  std::printf("\nratios (wall time, same run)\n");
  for (const auto& l : ratio_lines) std::printf("%s\n", l.c_str());
  const auto& material = *scene.materials.begin()->second;
  json.key("gpu_bytes");
  json.out << "{\"raw_material\":" << material.gpu_bytes() << ",\"compressed_table\":" << material.compressed_gpu_bytes()
           << ",\"raw_table\":" << material.table().gpu_bytes() << ",\"fetches_raw\":" << material.table().fetches_per_lookup()
           << ",\"fetches_compressed\":" << material.compressed_table().fetches_per_lookup() << "}";
  std::printf("GPU bytes: raw table %zu, compressed table %zu; fetches per lookup raw %d, compressed %d\n", material.table().gpu_bytes(),
              material.compressed_gpu_bytes(), material.table().fetches_per_lookup(), material.compressed_table().fetches_per_lookup());
  glDeleteQueries(1, &query);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mesotile-bench: bake, render and memory measurements (DESIGN 9, docs/PERFORMANCE.md)"};
  std::string what = "all", json_path, shadows = "both";
  bool quick = false, no_shadows = false;
  app.add_option("what", what,
                 "what to measure (tiling: engine tile coordinates on 10k to 400k triangles; micro: Google Benchmark runs of the walk, "
                 "the reference marcher and the SVD)")
      ->check(CLI::IsMember({"bake", "render", "memory", "tiling", "micro", "all"}));
  app.add_option("--json", json_path, "also write the measurements as JSON to this file");
  app.add_flag("--quick", quick, "smaller run: no paper-size table, one screen size, 3 frames per mode, tiling up to 100k triangles once each");
  app.add_option("--shadows", shadows, "render with the shadow pass on, off or both")->check(CLI::IsMember({"on", "off", "both"}));
  app.add_flag("--no-shadows", no_shadows, "the same as --shadows off");
  CLI11_PARSE(app, argc, argv);
  if (no_shadows) shadows = "off";
  std::vector<bool> shadow_states;
  if (shadows != "off") shadow_states.push_back(true);
  if (shadows != "on") shadow_states.push_back(false);
  try {
    Json json;
    const auto t0 = Clock::now();
    if (what == "bake" || what == "all") bench_bake(json, quick);
    if (what == "memory" || what == "all") bench_memory(json, quick);
    if (what == "render" || what == "all") bench_render(json, quick, shadow_states);
    if (what == "tiling" || what == "all") {
      json.key("tiling");
      json.out << bench::run_tiling(quick);
    }
    if (what == "micro" || what == "all") {
      const std::string micro_json = json_path.empty() ? "" : json_path.substr(0, json_path.rfind('.')) + "-micro.json";
      bench::run_micro(micro_json, quick ? 0.05 : 0.3);
      if (!micro_json.empty()) {
        json.key("micro_json");
        json.out << "\"" << micro_json << "\"";
      }
    }
    json.key("total_seconds");
    json.out << seconds_since(t0);
    std::printf("\ntotal %.1f s\n", seconds_since(t0));
    if (!json_path.empty()) write_file_atomic(json_path, "{\n" + json.out.str() + "\n}\n");
  } catch (const Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
