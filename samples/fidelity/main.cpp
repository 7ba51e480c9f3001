// mesotile-fidelity: runs the fidelity cases (render/fidelity.h) and reports how close vdm, pom
// and normal mapping come to the true-displacement reference: a markdown table and one contact
// sheet per case (reference | vdm | pom | normal | vdm error x4).
#include <mesotile/core/error.h>
#include <mesotile/core/file.h>
#include <mesotile/core/paths.h>
#include <mesotile/render/context.h>
#include <mesotile/render/fidelity.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <sstream>

using namespace mesotile;

int main(int argc, char** argv) {
  CLI::App app{"mesotile-fidelity: vdm, pom and normal mapping against real displaced geometry"};
  std::string out_dir = "out/fidelity", markdown, only;
  int width = 320, height = 240, msaa = 4;
  bool convergence = false;
  app.add_option("--out", out_dir, "folder for the contact sheets")->capture_default_str();
  app.add_option("--markdown", markdown, "also write the table to this file");
  app.add_option("--case", only, "run only the cases whose name contains this");
  app.add_option("--width", width, "panel width")->capture_default_str();
  app.add_option("--height", height, "panel height")->capture_default_str();
  app.add_option("--msaa", msaa, "samples per pixel")->capture_default_str();
  app.add_flag("--convergence", convergence, "also measure how much one more reference level changes the image");
  CLI11_PARSE(app, argc, argv);
  try {
    auto context = render::GLContext::create({.kind = render::ContextKind::Headless});
    std::ostringstream table;
    table << "| case | IoU vdm | IoU pom-32 | IoU normal | colour error vdm | pom-32 | normal | silhouette p99 vdm | pom-32 | normal |"
          << (convergence ? " reference change |" : "") << "\n";
    table << "|---|---|---|---|---|---|---|---|---|---|" << (convergence ? "---|" : "") << "\n";
    auto all_cases = render::default_fidelity_cases();
    for (auto& c : render::shared_fidelity_cases()) all_cases.push_back(c);
    for (auto c : all_cases) {
      if (!only.empty() && c.name.find(only) == std::string::npos) continue;
      c.width = width;
      c.height = height;
      c.samples = msaa;
      const auto r = render::run_fidelity_case(c, paths::atlas_dir(), convergence);
      const fs::path sheet = fs::path(out_dir) / (c.name + ".png");
      write_png8(sheet, r.sheet);
      char line[512];
      std::snprintf(line, sizeof line, "| %s | %.4f | %.4f | %.4f | %.2f | %.2f | %.2f | %.1f | %.1f | %.1f |", c.name.c_str(),
                    r.vdm.mask_iou, r.pom.mask_iou, r.normal.mask_iou, r.vdm.mean_color_error * 255.0,
                    r.pom.mean_color_error * 255.0, r.normal.mean_color_error * 255.0, r.vdm.silhouette_distance_p99,
                    r.pom.silhouette_distance_p99, r.normal.silhouette_distance_p99);
      table << line;
      if (convergence) {
        std::snprintf(line, sizeof line, " %.2f |", r.reference_convergence * 255.0);
        table << line;
      }
      table << "\n";
      std::fprintf(stderr, "%s: %s\n", c.name.c_str(), sheet.c_str());
    }
    std::printf("colour errors in 8-bit sRGB levels (mean absolute, inside the union of masks); silhouette distances in pixels\n\n%s",
                table.str().c_str());
    if (!markdown.empty()) write_file_atomic(markdown, table.str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mesotile-fidelity: %s\n", e.what());
    return 1;
  }
}
