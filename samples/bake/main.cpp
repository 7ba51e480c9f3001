// mesotile-bake FILE... [--out DIR] [--json] [--explain] [--threads N] [--force]
// mesotile-bake --import DIR [--name N] [--tile-size M] [--out FILE.toml]: writes a material file
// for a folder of texture maps named as ambientCG, Poly Haven or plainly (material/import.h).
// Bakes each material file into <out>/<name>.vdm (+ .preview.png, + .normal.png when the
// material names no normal map), skipping materials whose atlas is up to date. A progress bar
// with the time left on a terminal, plain lines otherwise; Ctrl-C leaves no partial file.
#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/material/bake_material.h>
#include <mesotile/material/import.h>
#include <mesotile/material/material.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <unistd.h>

using namespace mesotile;

namespace {

std::atomic<bool> g_cancel{false};
extern "C" void on_signal(int) { g_cancel.store(true); }

// One progress line per material: a bar on a terminal, a line per quarter otherwise.
class ProgressPrinter {
 public:
  ProgressPrinter(std::string name, bool tty, bool quiet) : name_(std::move(name)), tty_(tty), quiet_(quiet) {}
  void operator()(const vdm::BakeProgress& p) {
    if (quiet_ || p.rays_total == 0) return;
    const double f = double(p.rays_done) / double(p.rays_total);
    const double left = f > 0.02 ? p.elapsed_seconds * (1 - f) / f : -1;
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = int(f * kWidth);
      std::fprintf(stderr, "\r%-12s [%s%s] %3d%%  %5.1f Mrays/s  ", name_.c_str(), std::string(std::size_t(filled), '#').c_str(),
                   std::string(std::size_t(kWidth - filled), '-').c_str(), int(f * 100),
                   p.elapsed_seconds > 0 ? double(p.rays_done) / p.elapsed_seconds / 1e6 : 0.0);
      if (left >= 0) std::fprintf(stderr, "%6.1f s left ", left);
      else std::fprintf(stderr, "               ");
      if (p.rays_done == p.rays_total) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    } else {
      const int quarter = int(f * 4);
      if (quarter > last_quarter_) {
        last_quarter_ = quarter;
        std::fprintf(stderr, "%s: %d%% of %llu rays, %.1f s", name_.c_str(), quarter * 25,
                     static_cast<unsigned long long>(p.rays_total), p.elapsed_seconds);
        if (left >= 0 && quarter < 4) std::fprintf(stderr, ", %.1f s left", left);
        std::fprintf(stderr, "\n");
      }
    }
  }

 private:
  std::string name_;
  bool tty_, quiet_;
  int last_quarter_ = -1;
};

std::string mib(std::uint64_t bytes) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(2);
  out << double(bytes) / (1024.0 * 1024.0) << " MiB";
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mesotile-bake: bakes materials (TOML) into VDM atlas files, cached"};
  std::vector<std::string> files;
  std::string out_dir = "out/atlas";
  bool json = false, explain = false, force = false, quiet = false;
  int threads = 0;
  std::string import_dir, import_name;
  std::optional<double> tile_size;
  app.add_option("files", files, "material files (materials/*.toml)");
  app.add_option("--out", out_dir,
                 "output folder for <name>.vdm, <name>.preview.png, <name>.normal.png; with --import the material "
                 "file to write (default <name>.toml)")
      ->capture_default_str();
  app.add_option("--import", import_dir, "write a material file for this folder of texture maps (ambientCG, Poly Haven or plain names)");
  app.add_option("--name", import_name, "with --import: the material's name (and which set, when the folder holds several)");
  app.add_option("--tile-size", tile_size, "with --import: the world width of one tile, metres")->check(CLI::Range(0.001, 100.0));
  app.add_flag("--json", json, "print one JSON object per material on stdout");
  app.add_flag("--explain", explain, "print each material with its defaults filled in, bake nothing");
  app.add_flag("--force", force, "rebake even when the atlas is up to date");
  app.add_flag("--quiet", quiet, "no progress output");
  app.add_option("--threads", threads, "bake threads (0: all cores)")->check(CLI::Range(0, 256));
  CLI11_PARSE(app, argc, argv);
  if (!import_dir.empty()) {
    if (!files.empty()) {
      std::fprintf(stderr, "mesotile-bake: --import takes no material files\n");
      return 2;
    }
    try {
      material::ImportOptions options;
      options.name = import_name;
      options.tile_size = tile_size;
      options.out = app.count("--out") ? fs::path(out_dir) : fs::path();
      const material::ImportResult r = material::import_material_file(import_dir, options);
      const fs::path written = options.out.empty() ? fs::path(r.name + ".toml") : options.out;
      std::cerr << "mesotile-bake: " << import_dir << " (" << r.scheme << " names) -> " << written.string() << "\n";
      for (const auto& p : r.placed) std::cerr << "  " << p.role << ": " << p.path.filename().string() << " (" << p.why << ")\n";
      for (const auto& g : r.guesses) std::cerr << "  guessed: " << g << "\n";
      for (const auto& u : r.unplaced) std::cerr << "  not placed: " << u << "\n";
      return 0;
    } catch (const Error& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 1;
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "mesotile-bake: no material files (or --import DIR)\n%s", app.help().c_str());
    return 2;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const bool tty = isatty(fileno(stderr)) != 0;
  int failures = 0;
  if (json) std::cout << "[\n";
  bool first = true;
  for (const std::string& file : files) {
    try {
      const material::Material m = material::load_material(file);
      if (explain) {
        std::cout << material::explain_material(m) << (files.size() > 1 ? "\n" : "");
        continue;
      }
      material::BakeRequest request;
      request.out_dir = out_dir;
      request.threads = threads;
      request.force = force;
      request.cancel = &g_cancel;
      request.progress = ProgressPrinter(m.name, tty, quiet || json);
      const material::BakeOutcome o = material::bake_material(m, request);
      const auto& d = o.dims;
      if (json) {
        nlohmann::ordered_json j = {{"material", file},
                                    {"name", o.name},
                                    {"atlas", o.atlas.string()},
                                    {"preview", o.preview.string()},
                                    {"cache_hit", o.cache_hit},
                                    {"reason", o.reason},
                                    {"texels", {d.nx, d.ny}},
                                    {"polar_angles", d.n_theta},
                                    {"azimuths", d.n_phi},
                                    {"curvatures", d.n_c},
                                    {"rays", o.rays},
                                    {"bake_seconds", o.bake_seconds},
                                    {"total_seconds", o.total_seconds},
                                    {"memory_bytes", o.memory_bytes}};
        if (o.compression) {
          const auto& c = *o.compression;
          j["compression"] = {{"rank", c.rank},
                              {"raw_bytes", c.raw_bytes},
                              {"compressed_bytes", c.compressed_bytes},
                              {"theta_max_bytes", c.theta_max_bytes},
                              {"rms_error", c.rms_error},
                              {"max_error", c.max_error},
                              {"rms_fraction_of_depth", c.rms_fraction},
                              {"max_fraction_of_depth", c.max_fraction},
                              {"energy_kept", c.energy_kept}};
        }
        // One object per material as it is baked (the array is closed on cancel too); replace:
        // a path that is not UTF-8 still gives valid JSON.
        std::cout << (first ? "" : ",\n") << "  " << j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << std::flush;
        first = false;
      } else {
        std::ostringstream line;
        line << o.name << ": " << (o.cache_hit ? "up to date" : "baked") << " " << o.atlas.string() << " (" << d.nx << "x" << d.ny
             << " texels, " << d.n_theta << " polar x " << d.n_phi << " azimuths x " << d.n_c << " curvatures";
        if (!o.cache_hit) line << ", " << o.reason << ", " << o.bake_seconds << " s";
        line << ")";
        if (o.compression) {
          const auto& c = *o.compression;
          line << "\n  raw " << mib(c.raw_bytes) << ", rank " << c.rank << " SVD " << mib(c.compressed_bytes) << " (+ theta_max "
               << mib(c.theta_max_bytes) << "), error rms " << c.rms_error << " max " << c.max_error << " tile units = "
               << c.rms_fraction * 100 << "% / " << c.max_fraction * 100 << "% of depth";
        }
        std::cerr << line.str() << "\n";
      }
    } catch (const Error& e) {
      if (tty) std::fprintf(stderr, "\n");
      if (e.id() == ErrorId::Cancelled) {
        std::fprintf(stderr, "mesotile-bake: cancelled; no partial file was written\n");
        if (json) std::cout << "\n]\n";
        return 130;
      }
      std::fprintf(stderr, "%s\n", e.what());
      ++failures;
    }
  }
  if (json) std::cout << "\n]\n";
  return failures ? 1 : 0;
}
