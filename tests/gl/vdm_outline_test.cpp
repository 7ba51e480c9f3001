// VDM's misses stay at outlines (vdm.frag, vdm_path_curvature; docs/VDM.md "Where the curvature
// ends"). A convex view ray may leave the shell without a hit, and vdm discards the pixel: right
// where the base surface curves away to its outline, wrong where the curvature ends a little
// further on (a bevel running into a flat face, a ridge into a saddle), because there the real
// surface comes back up to meet the ray. Before the ray followed the curvature it meets on its
// way, such places showed slits of background well inside the outline (the rounded box's crease
// at grazing, Spot's head, the generated genus-2 mesh with large tiles).
//
// Measured: pixels that vdm leaves empty although normal mapping (the base mesh as drawn) covers
// them and every pixel within 4 px around them, so no outline is near. 640x480, no MSAA.
#include "gl_test.h"

#include <mesotile/core/paths.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/scene_loader.h>

#include <cstdio>

using namespace mesotile;

namespace {

using VdmOutlineTest = test::GLTest;

constexpr int kWidth = 640, kHeight = 480, kInside = 4;

Image coverage(render::SceneRenderer& renderer, const scene::Camera& camera, const scene::DirectionalLight& light,
               const char* mode) {
  return render::capture_offscreen({kWidth, kHeight, 1}, [&] {
           renderer.render(camera, light, kWidth, kHeight, *render::parse_render_mode(mode));
         }).color;
}

// Pixels vdm leaves empty at least kInside pixels inside normal mapping's coverage.
int holes_inside(render::SceneRenderer& renderer, const scene::Camera& camera) {
  scene::DirectionalLight light;
  light.direction = scene::direction_from_angles(45.0f, 45.0f);
  const Image vdm = coverage(renderer, camera, light, "vdm"), base = coverage(renderer, camera, light, "normal");
  auto covered = [](const Image& image, int x, int y) { return image.at(x, y, 3) > 0.5f; };
  int holes = 0;
  for (int y = kInside; y < kHeight - kInside; ++y)
    for (int x = kInside; x < kWidth - kInside; ++x) {
      if (covered(vdm, x, y)) continue;
      bool inside = true;
      for (int dy = -kInside; dy <= kInside && inside; ++dy)
        for (int dx = -kInside; dx <= kInside && inside; ++dx) inside = covered(base, x + dx, y + dy);
      holes += inside;
    }
  return holes;
}

}  // namespace

// The generated genus-2 mesh with pebbles at 0.5 m tiles (engine-made coordinates: a tile about
// the size of its arms' radius, so the curved rays leave the shell at many places): 50 holes
// before, 18 after (2026-12-21, llvmpipe), at the inner rims where the arms meet; 22 on the
// generated meshes' engine-made coordinates, 19 with the rate of c from the tensor's screen
// derivatives with the direction held, 14 with the mesh's per-vertex derivative of the tensor
// (2026-12-25, continuous across triangles).
TEST_F(VdmOutlineTest, CurvedRaysDoNotMissWhereTheSurfaceFlattensAhead) {
  auto loaded = render::load_scene(paths::asset_dir() / "meshes" / "genus2.glb", paths::material_dir() / "pebbles.toml", {},
                                   tiling::TilingMode::Auto, 0.5);
  const scene::Camera camera = scene::orbit_camera(loaded.renderer->bounds(), 30.0f, 20.0f, 4.0f);
  const int holes = holes_inside(*loaded.renderer, camera);
  std::printf("genus2, pebbles at 0.5 m: %d vdm holes %d px inside the base outline\n", holes, kInside);
  EXPECT_LE(holes, 17);
}

// The rounded box with rivets (its own UVs) at the grazing view of docs/FIDELITY.md
// (rivets-rounded_box-grazing): a 2-3 px slit along the bevel next to the side face, where the
// bevel's curvature (about one per tile) ends in the flat face: 385 holes before, 18 after
// (two specks on the vertical crease), 0 since the rate of c is the mesh's per-vertex
// derivative of the tensor (2026-12-25: the screen derivatives of c, linear per triangle, did
// not see the flat face coming from the bevel's last triangle).
TEST_F(VdmOutlineTest, CurvedRaysDoNotMissAlongABevelIntoAFlatFace) {
  auto loaded = render::load_scene(paths::asset_dir() / "meshes" / "rounded_box.glb", paths::material_dir() / "rivets.toml");
  const scene::Camera camera =
      scene::orbit_camera(loaded.renderer->bounds(), 75.0f, 3.0f, 2.6f * loaded.renderer->bounds().radius());
  const int holes = holes_inside(*loaded.renderer, camera);
  std::printf("rounded box, rivets, grazing: %d vdm holes %d px inside the base outline\n", holes, kInside);
  EXPECT_LE(holes, 8);
}
