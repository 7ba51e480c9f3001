// Fidelity cases (issue 5, DESIGN 8): one mesh with one material seen from one view, rendered in
// `reference`, `vdm`, `pom` (32 steps) and `normal`, each measured against the reference with the
// metrics of image/fidelity.h, plus a contact sheet (reference | vdm | pom | normal | vdm error).
#pragma once

#include <mesotile/image/fidelity.h>
#include <mesotile/render/scene_renderer.h>
#include <mesotile/tiling/tiling.h>

#include <optional>

#include <string>
#include <vector>

namespace mesotile::render {

struct FidelityCase {
  std::string name;
  fs::path gltf;        // the mesh (every primitive gets the material)
  fs::path material;    // a material file
  float azimuth = 30.0f, elevation = 20.0f;
  float distance = 2.6f;  // in bounding-sphere radii
  float light_azimuth = 45.0f, light_elevation = 45.0f;
  int width = 320, height = 240;
  int samples = 4;      // MSAA: silhouettes are compared anti-aliased
  // Tile coordinates: unset, as the scene loader decides (the generated meshes keep their UVs,
  // other models get engine-made coordinates); `tile_size` overrides the material's (metres).
  std::optional<tiling::TilingMode> tiling;
  std::optional<double> tile_size;
};

struct FidelityResult {
  FidelityCase fidelity_case;
  FidelityMetrics vdm, pom, normal;  // each against the reference
  Image sheet;                       // PNG values (sRGB), 5 panels side by side
  double reference_convergence = 0;  // mean colour change from one more refinement level (0 if not measured)
};

// The shipped cases: each material on a generated closed mesh, at a front view and at a grazing
// view where silhouettes matter (the project's own assets only, so a fresh clone runs them).
std::vector<FidelityCase> default_fidelity_cases();

// Cases on third-party models with engine-made tile coordinates (Spot, the torus knot of
// ../shared/assets/models); empty when the shared assets are absent.
std::vector<FidelityCase> shared_fidelity_cases();

// Renders and measures one case (needs a current GL context). `atlas_dir` is the bake cache.
FidelityResult run_fidelity_case(const FidelityCase& fidelity_case, const fs::path& atlas_dir,
                                 bool measure_convergence = false);

}  // namespace mesotile::render
