// The shipped material scenes (assets/scenes/MATERIAL-MESH.toml) show each generated mesh with the
// tile coordinates that measure better for that material: engine-made ones unless the mesh's own
// UVs have the lower anisotropy p95 (issue 12's measure, docs/TILING.md "Using it"). The mode is
// the one the scene loader takes (scene::effective_tiling_mode: the object's `tiling`, the
// material's, the mesh's hint), the coordinates those of the mesh as the scene places it (its
// scale sets the tile count of engine-made coordinates), measured by tiling::measure on both. The
// scale is the one each scene states: the material's tile_size over the tile its UVs give
// (median metres per UV unit over `repeat`), to the two digits written (5%).
#include <mesotile/core/paths.h>
#include <mesotile/material/material.h>
#include <mesotile/scene/gltf.h>
#include <mesotile/scene/scene_file.h>
#include <mesotile/tiling/tiling.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

using namespace mesotile;

TEST(MaterialScenes, EachShowsItsMeshWithTheTileCoordinatesThatMeasureBetter) {
  int scenes = 0, uv_scenes = 0;
  for (const char* material_name : {"bricks", "weave", "rivets", "pebbles"})
    for (const char* mesh_name : {"uv_sphere", "torus", "torus_knot", "genus2"}) {
      const std::string name = std::string(material_name) + "-" + mesh_name;
      SCOPED_TRACE(name);
      const scene::SceneFile file = scene::load_scene_file(paths::asset_dir() / "scenes" / (name + ".toml"));
      ASSERT_EQ(file.objects.size(), 1u);
      const scene::SceneObjectDesc& object = file.objects[0];
      ASSERT_TRUE(object.material.has_value());
      scene::GltfOptions options;
      options.load_images = false;
      options.surface.warn = false;
      scene::Scene gltf = scene::load_gltf(object.gltf, options);
      ASSERT_EQ(gltf.meshes.size(), 1u);
      geometry::TriangleMesh mesh = gltf.meshes[0].mesh;
      mesh.transform(object.transform);  // world metres, as the scene loader tiles it
      const material::Material material = material::load_material(*object.material);
      const double scale = glm::length(glm::vec3(object.transform[0]));
      const double uv_tile = double(gltf.meshes[0].surface.tile_scale.median) / material.tiling.repeat;
      EXPECT_NEAR(scale, material.tiling.options.tile_size / uv_tile, 0.05 * scale) << "the scene's scale";
      const tiling::TilingMode mode = scene::effective_tiling_mode(object.tiling, material.tiling.mode, gltf.meshes[0].tiling_hint);

      const double automatic = tiling::parametrize(mesh, material.tiling.options, name).stats.anisotropy_95;
      ASSERT_EQ(mesh.uvs.size(), mesh.vertex_count());
      std::vector<glm::vec2> corners;
      corners.reserve(mesh.indices.size());
      for (const std::uint32_t i : mesh.indices) corners.push_back(mesh.uvs[i] * float(material.tiling.repeat));
      const double uv = tiling::measure(mesh, corners, material.tiling.options).anisotropy_95;
      std::printf("%-20s %-4s anisotropy p95: auto %.3f, uv %.3f\n", name.c_str(), tiling::tiling_mode_name(mode), automatic, uv);
      if (mode == tiling::TilingMode::Auto)
        EXPECT_LE(automatic, uv) << "engine-made coordinates measure worse here: the scene should say tiling = \"uv\"";
      else
        EXPECT_LT(uv, automatic) << "the UVs measure worse here: the scene should not say tiling = \"uv\"";
      ++scenes;
      uv_scenes += mode == tiling::TilingMode::Uv;
    }
  EXPECT_EQ(scenes, 16);
  EXPECT_EQ(uv_scenes, 4) << "the bricks and the rivets on the torus knot and genus-2 (docs/TILING.md \"Using it\")";
}
