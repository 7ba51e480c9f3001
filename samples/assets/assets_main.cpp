// mesotile-assets: writes the project's procedural closed meshes (geometry::procedural_assets)
// as binary glTF into assets/meshes/ (or --out), atomically, and prints what it wrote.
// Each mesh says which tile coordinates it measures best with, in extras.mesotile_tiling
// (geometry::ProceduralAsset::uv_for_tiling): "uv" keeps its UVs (the rounded box, whose six
// charts are whole tiles), "auto" has the engine make them, as for any other model
// (scene/scene_file.h), since the UVs of the rest are stretched at their poles and rings.
#include <mesotile/core/error.h>
#include <mesotile/core/paths.h>
#include <mesotile/geometry/procedural.h>
#include <mesotile/geometry/topology.h>
#include <mesotile/scene/gltf.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

int main(int argc, char** argv) {
  using namespace mesotile;
  CLI::App app{"mesotile-assets: write the procedural closed meshes (glTF) into assets/meshes/"};
  std::string out = (paths::asset_dir() / "meshes").string();
  app.add_option("--out", out, "output folder")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    for (const auto& asset : geometry::procedural_assets()) {
      const std::filesystem::path path = std::filesystem::path(out) / asset.file_name;
      scene::GlbWriteOptions options;
      options.generator = "mesotile-assets";
      options.tiling_hint = asset.uv_for_tiling ? tiling::TilingMode::Uv : tiling::TilingMode::Auto;
      scene::write_glb(path, asset.mesh, options);
      const geometry::Topology t = geometry::weld(asset.mesh);
      std::cout << path.string() << ": " << asset.mesh.vertex_count() << " vertices, " << asset.mesh.triangle_count()
                << " triangles, " << t.summary() << " (expected genus " << asset.genus << "), tiling hint "
                << tiling::tiling_mode_name(*options.tiling_hint) << "\n";
      if (!t.closed() || t.genus != asset.genus) {
        std::cerr << "mesotile-assets: " << asset.file_name << " is not the expected closed genus-" << asset.genus << " surface\n";
        return 1;
      }
    }
  } catch (const Error& e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
  return 0;
}
