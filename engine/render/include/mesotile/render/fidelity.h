// Fidelity cases (issues 5 and 13, DESIGN 8): one mesh with one material seen from one view,
// rendered in `reference`, `vdm`, `pom` (32 steps) and `normal`, each measured against the
// reference with the metrics of image/fidelity.h (whole union, interior and rim), plus a contact
// sheet (reference | vdm | pom | normal | vdm error).
#pragma once

#include <mesotile/image/fidelity.h>
#include <mesotile/render/reference_mesh.h>
#include <mesotile/render/scene_renderer.h>
#include <mesotile/tiling/tiling.h>

#include <optional>

#include <string>
#include <vector>

namespace mesotile::render {

// Diagnostics (mesotile-fidelity --mode, --no-shadows, ...; docs/FIDELITY.md "The error floor"):
// more modes measured against the reference, and terms of the shading switched off in every mode
// (the reference's included), to take the colour error apart. The defaults change nothing.
struct FidelityDiagnostics {
  // Render mode names (parse_render_mode), or "exact": POM with kExactLayers layers and
  // kExactBisections bisection steps, the first hit of the flat ray on the prefiltered height field.
  std::vector<std::string> modes;
  bool shadows = true;             // false: no shadow map (the reference's self-shadows) and no own light-ray tests
  bool own_shadow_tests = true;    // false: vdm's and pom's light-ray tests off (the shadow map stays)
  bool constant_albedo = false;    // the material's base colour instead of its albedo map
  bool normal_map = true;          // false: normal-map scale 0, the base surface's normal
  bool sample_shading = false;     // every mode shaded once per MSAA sample (glMinSampleShading(1))
  float depth_scale = 1.0f;        // times the material's depth, in every mode (0: the base surfaces alone)
};
inline constexpr int kExactLayers = 512, kExactBisections = 8;

struct FidelityCase {
  std::string name;
  fs::path gltf;        // the mesh (every primitive gets the material)
  fs::path material;    // a material file
  float azimuth = 30.0f, elevation = 20.0f;
  float distance = 2.6f;  // in bounding-sphere radii
  // > 0: a close-up instead: the camera looks, from the (azimuth, elevation) side, at the
  // surface point nearest to the orbit camera that faces it, from where one tile there spans
  // `tile_pixels` pixels (unforeshortened, at the image centre).
  float tile_pixels = 0.0f;
  float light_azimuth = 45.0f, light_elevation = 45.0f;
  int width = 640, height = 480;
  int samples = 4;      // MSAA: silhouettes are compared anti-aliased
  // Tile coordinates: unset, as the scene loader decides (the model's hint, else engine-made
  // coordinates); `tile_size` overrides the material's (metres).
  std::optional<tiling::TilingMode> tiling;
  std::optional<double> tile_size;
  // Over both: the tile the mesh's own UVs give with the material's `repeat` (the first mesh's
  // median metres per UV unit over `repeat`, geometry::SurfaceReport::tile_scale), for engine-made
  // coordinates at the density a UV layout had.
  bool tile_from_uvs = false;
  FidelityDiagnostics diagnostics{};
};

// One mode of FidelityDiagnostics::modes: its metrics, its image (sRGB values) and mask.
struct FidelityModeResult {
  std::string mode;
  FidelityMetrics metrics;
  Image color, mask;
};

struct FidelityResult {
  FidelityCase fidelity_case;
  FidelityMetrics vdm, pom, normal;  // each against the reference
  Image sheet;                       // PNG values (sRGB), 5 panels side by side
  Image reference_color, reference_mask;        // the reference's image and mask
  std::vector<FidelityModeResult> extra;        // FidelityDiagnostics::modes, in order
  // The reference's convergence (when measured): the finer reference (ReferenceParams::finer:
  // one more base level, half the target edges) against the reference.
  std::optional<FidelityMetrics> convergence;
  Image finer_reference_color;  // that finer reference's image (sRGB values); empty unless measured
  // The reference's cost on this machine: CPU build (build_reference and upload), one frame
  // (shadow and colour passes), the refined base's triangles and those the tessellation made.
  double reference_build_seconds = 0.0, reference_frame_seconds = 0.0;
  std::size_t reference_base_triangles = 0, reference_tessellated_triangles = 0;
  int reference_level = 0;  // the base's OpenSubdiv level
};

// The shipped cases: each material on a generated closed mesh, at a front view, at a grazing
// view where silhouettes matter, and in a close-up where one tile spans 128 pixels (the project's
// own assets only, so a fresh clone runs them).
std::vector<FidelityCase> default_fidelity_cases();

// Cases on third-party models with engine-made tile coordinates (Spot, the torus knot of
// ../shared/assets/models); empty when the shared assets are absent.
std::vector<FidelityCase> shared_fidelity_cases();

// One case per shared real-texture material (materials/shared: bricks102, ground054, facade,
// crate) on a generated mesh; empty when ../shared/assets is absent.
std::vector<FidelityCase> shared_material_fidelity_cases();

// Renders and measures one case (needs a current GL context). `atlas_dir` is the bake cache.
// `reference` sets the reference's parameters (depth and repeat come from the material).
FidelityResult run_fidelity_case(const FidelityCase& fidelity_case, const fs::path& atlas_dir,
                                 bool measure_convergence = false, const ReferenceParams& reference = {});

}  // namespace mesotile::render
