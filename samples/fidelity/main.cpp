// mesotile-fidelity: runs the fidelity cases (render/fidelity.h) and reports how close vdm, pom
// and normal mapping come to the true-displacement reference: markdown tables (colour error over
// the whole union of masks, its interior and its rim; mask IoU; silhouette distance; with
// --convergence how much the finer reference differs; the reference's cost) and one contact
// sheet per case (reference | vdm | pom | normal | vdm error x4). Diagnostics (--mode exact,
// --no-shadows, --constant-albedo, --no-normal-map, --sample-shading; render/fidelity.h
// FidelityDiagnostics) take the colour error apart: one more table, a row per case and mode.
#include <mesotile/core/error.h>
#include <mesotile/core/file.h>
#include <mesotile/core/paths.h>
#include <mesotile/render/context.h>
#include <mesotile/render/fidelity.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <sstream>

using namespace mesotile;

namespace {

std::string levels(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", fraction * 255.0);
  return text;
}

std::string fixed(double value, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mesotile-fidelity: vdm, pom and normal mapping against real displaced geometry"};
  std::string out_dir = "out/fidelity", markdown, only;
  int width = 640, height = 480, msaa = 4;
  bool convergence = false, no_shared = false;
  render::ReferenceParams reference;
  render::FidelityDiagnostics diagnostics;
  bool no_shadows = false, no_own_shadows = false, no_normal_map = false, dump = false;
  app.add_option("--out", out_dir, "folder for the contact sheets")->capture_default_str();
  app.add_option("--markdown", markdown, "also write the tables to this file");
  app.add_option("--case", only, "run only the cases whose name contains this");
  app.add_option("--width", width, "panel width")->capture_default_str()->check(CLI::Range(16, 8192));
  app.add_option("--height", height, "panel height")->capture_default_str()->check(CLI::Range(16, 8192));
  app.add_option("--msaa", msaa, "samples per pixel")->capture_default_str()->check(CLI::Range(1, 16));
  app.add_option("--edge-pixels", reference.edge_pixels, "reference: target edge on screen, pixels")
      ->capture_default_str()
      ->check(CLI::Range(0.05, 64.0));
  app.add_option("--edge-texels", reference.edge_texels, "reference: target edge, height-map texels")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 64.0));
  std::string reference_base = "limit";
  app.add_option("--reference-base", reference_base,
                 "reference: the surface displaced: limit (the Loop limit surface of the mesh) or drawn (the mesh as the other "
                 "modes draw it, refined at midpoints)")
      ->capture_default_str()
      ->check(CLI::IsMember({"limit", "drawn"}));
  app.add_flag("--convergence", convergence,
               "also measure how much the finer reference (one more base level, half the target edges) changes the image");
  app.add_flag("--no-shared", no_shared, "skip the cases on ../shared/assets (models and real-texture materials)");
  app.add_option("--mode", diagnostics.modes,
                 "diagnostics: also measure these modes (comma-separated render modes, or exact: POM with 512 layers and a "
                 "bisection finish, the exact first hit of the flat ray)")
      ->delimiter(',');
  app.add_flag("--no-shadows", no_shadows, "diagnostics: no shadow map and no self-shadow tests, in every mode");
  app.add_flag("--no-own-shadows", no_own_shadows, "diagnostics: vdm's and pom's own light-ray tests off (the shadow map stays)");
  app.add_flag("--constant-albedo", diagnostics.constant_albedo, "diagnostics: the material's base colour instead of its albedo map");
  app.add_flag("--no-normal-map", no_normal_map, "diagnostics: normal-map scale 0 in every mode");
  app.add_flag("--sample-shading", diagnostics.sample_shading, "diagnostics: shade every MSAA sample (every mode)");
  app.add_option("--depth-scale", diagnostics.depth_scale, "diagnostics: times the material's depth, every mode (0: the base surfaces)")
      ->check(CLI::Range(0.0, 4.0));
  app.add_flag("--dump", dump, "also write each mode's image and the reference (CASE-MODE.png; with --convergence the finer reference too, CASE-reference-finer.png) next to the sheets");
  CLI11_PARSE(app, argc, argv);
  reference.base = reference_base == "drawn" ? render::ReferenceParams::Base::Drawn : render::ReferenceParams::Base::Limit;
  diagnostics.shadows = !no_shadows;
  diagnostics.own_shadow_tests = !no_own_shadows;
  diagnostics.normal_map = !no_normal_map;
  const bool diagnosing = !diagnostics.modes.empty() || no_shadows || no_own_shadows || no_normal_map ||
                          diagnostics.constant_albedo || diagnostics.sample_shading ||
                          diagnostics.depth_scale != 1.0f;
  try {
    auto context = render::GLContext::create({.kind = render::ContextKind::Headless});
    std::ostringstream table, cost, modes;
    modes << "| case | mode | IoU | colour | interior | rim | silhouette p99 |\n|---|---|---|---|---|---|---|\n";
    table << "| case | IoU vdm | pom-32 | normal | colour vdm | pom-32 | normal | interior vdm | pom-32 | normal | rim vdm | pom-32 "
             "| normal | silhouette p99 vdm | pom-32 | normal |"
          << (convergence ? " reference change: colour | interior | rim | 1 - IoU |" : "") << "\n";
    table << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|" << (convergence ? "---|---|---|---|" : "") << "\n";
    cost << "| case | base triangles (level) | tessellated triangles (shadow + colour) | build s | frame s |\n|---|---|---|---|---|\n";
    auto all_cases = render::default_fidelity_cases();
    if (!no_shared) {
      for (auto& c : render::shared_material_fidelity_cases()) all_cases.push_back(c);
      for (auto& c : render::shared_fidelity_cases()) all_cases.push_back(c);
    }
    if (!paths::shared_asset_dir())
      std::fprintf(stderr, "mesotile-fidelity: ../shared/assets is absent: skipping the shared models and materials\n");
    for (auto c : all_cases) {
      if (!only.empty() && c.name.find(only) == std::string::npos) continue;
      c.width = width;
      c.height = height;
      c.samples = msaa;
      c.diagnostics = diagnostics;
      const auto r = render::run_fidelity_case(c, paths::atlas_dir(), convergence, reference);
      const fs::path sheet = fs::path(out_dir) / (c.name + ".png");
      write_png8(sheet, r.sheet);
      auto mode_row = [&](const std::string& mode, const FidelityMetrics& m) {
        modes << "| " << c.name << " | " << mode << " | " << fixed(m.mask_iou, 4) << " | " << levels(m.mean_color_error) << " | "
              << levels(m.interior_color_error) << " | " << levels(m.rim_color_error) << " | "
              << fixed(m.silhouette_distance_p99, 1) << " |\n";
      };
      mode_row("vdm", r.vdm);
      mode_row("pom-32", r.pom);
      mode_row("normal", r.normal);
      for (const auto& extra : r.extra) mode_row(extra.mode, extra.metrics);
      if (dump) {
        write_png8(fs::path(out_dir) / (c.name + "-reference.png"), r.reference_color);
        write_png8(fs::path(out_dir) / (c.name + "-reference-mask.png"), r.reference_mask);
        if (r.convergence) write_png8(fs::path(out_dir) / (c.name + "-reference-finer.png"), r.finer_reference_color);
        for (const auto& extra : r.extra) {
          write_png8(fs::path(out_dir) / (c.name + "-" + extra.mode + ".png"), extra.color);
          write_png8(fs::path(out_dir) / (c.name + "-" + extra.mode + "-mask.png"), extra.mask);
        }
      }
      table << "| " << c.name << " | " << fixed(r.vdm.mask_iou, 4) << " | " << fixed(r.pom.mask_iou, 4) << " | "
            << fixed(r.normal.mask_iou, 4) << " | " << levels(r.vdm.mean_color_error) << " | " << levels(r.pom.mean_color_error)
            << " | " << levels(r.normal.mean_color_error) << " | " << levels(r.vdm.interior_color_error) << " | "
            << levels(r.pom.interior_color_error) << " | " << levels(r.normal.interior_color_error) << " | "
            << levels(r.vdm.rim_color_error) << " | " << levels(r.pom.rim_color_error) << " | "
            << levels(r.normal.rim_color_error) << " | " << fixed(r.vdm.silhouette_distance_p99, 1) << " | "
            << fixed(r.pom.silhouette_distance_p99, 1) << " | " << fixed(r.normal.silhouette_distance_p99, 1) << " |";
      if (r.convergence)
        table << " " << levels(r.convergence->mean_color_error) << " | " << levels(r.convergence->interior_color_error) << " | "
              << levels(r.convergence->rim_color_error) << " | " << fixed(1.0 - r.convergence->mask_iou, 5) << " |";
      table << "\n";
      cost << "| " << c.name << " | " << r.reference_base_triangles << " (" << r.reference_level << ") | " << r.reference_tessellated_triangles << " | "
           << fixed(r.reference_build_seconds, 2) << " | " << fixed(r.reference_frame_seconds, 2) << " |\n";
      std::fprintf(stderr, "%s: %s\n", c.name.c_str(), sheet.c_str());
    }
    const std::string text = table.str() + "\n" + cost.str() + (diagnosing ? "\n" + modes.str() : std::string());
    std::printf("colour errors in 8-bit sRGB levels (mean absolute; union of masks, interior farther than %g px inside both, "
                "rim the rest); silhouette distances in pixels\n\n%s",
                kDefaultRimPixels, text.c_str());
    if (!markdown.empty()) write_file_atomic(markdown, text);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mesotile-fidelity: %s\n", e.what());
    return 1;
  }
}
