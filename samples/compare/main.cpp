// mesotile-compare: fidelity metrics of one render against another (usually the `reference`
// mode): silhouette-mask IoU, mean colour error inside the union of masks (and apart in its
// interior, farther than --rim pixels inside both masks, and on the rim, the rest), and the 99th
// percentile of the silhouette distance in pixels.
#include <mesotile/core/error.h>
#include <mesotile/image/fidelity.h>

#include <CLI/CLI.hpp>

#include <cstdio>

using namespace mesotile;

int main(int argc, char** argv) {
  CLI::App app{"mesotile-compare: how close render A is to render B (e.g. vdm against reference)"};
  std::string a_path, b_path, mask_a_path, mask_b_path;
  bool json = false;
  double rim = kDefaultRimPixels;
  app.add_option("A", a_path, "first image (PNG, EXR, ...)")->required();
  app.add_option("B", b_path, "second image, same size")->required();
  app.add_option("--mask-a", mask_a_path, "coverage mask of A (mesotile-capture --mask)");
  app.add_option("--mask-b", mask_b_path, "coverage mask of B");
  app.add_option("--rim", rim, "rim width in pixels: the interior is farther than this inside both masks")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  app.add_flag("--json", json, "print the metrics as JSON");
  CLI11_PARSE(app, argc, argv);
  try {
    if (mask_a_path.empty() != mask_b_path.empty())
      throw Error(ErrorId::CommandLine, "", "one mask given without the other", "both --mask-a and --mask-b, or neither");
    const Image a = read_image(a_path), b = read_image(b_path);
    const Image mask_a = mask_a_path.empty() ? Image() : read_image(mask_a_path);
    const Image mask_b = mask_b_path.empty() ? Image() : read_image(mask_b_path);
    const FidelityMetrics m = measure_fidelity(a, b, mask_a, mask_b, rim);
    if (json) {
      std::printf("%s\n", m.to_json().c_str());
    } else {
      std::printf("mask IoU                   %.4f\n", m.mask_iou);
      std::printf("mean colour error (union)  %.4f (%.2f/255)\n", m.mean_color_error, m.mean_color_error * 255.0);
      std::printf("  interior (%g px inside)   %.4f (%.2f/255), %zu pixels\n", rim, m.interior_color_error,
                  m.interior_color_error * 255.0, m.pixels_interior);
      std::printf("  rim                      %.4f (%.2f/255), %zu pixels\n", m.rim_color_error, m.rim_color_error * 255.0,
                  m.pixels_rim);
      std::printf("silhouette distance p99    %.2f px (max %.2f px)\n", m.silhouette_distance_p99, m.silhouette_distance_max);
      std::printf("pixels A / B / union       %zu / %zu / %zu\n", m.pixels_a, m.pixels_b, m.pixels_union);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mesotile-compare: %s\n", e.what());
    return 1;
  }
}
