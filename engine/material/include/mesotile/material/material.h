// A mesotile material: what a material file (materials/*.toml, docs/MATERIALS.md) says, with
// every default filled in. Plain data: the parser (toml++) stays in src/.
#pragma once

#include <mesotile/core/file.h>
#include <mesotile/tiling/tiling.h>
#include <mesotile/vdm/height_field.h>
#include <mesotile/vdm/sampling.h>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace mesotile::material {

enum class ShadingModel { BlinnPhong, MetallicRoughness };

struct Material {
  fs::path file;          // the material file; relative paths in it are relative to its folder
  std::string name;       // default: the file name without extension

  struct Mesostructure {
    fs::path height_map;  // resolved
    std::string height_map_as_written;
    vdm::HeightMapOptions height;  // channel, invert
    double depth = 0.05;  // tile units (fraction of a tile's width)
  } mesostructure;

  struct Textures {
    std::optional<fs::path> albedo;      // resolved; none: base_color only
    std::optional<fs::path> normal_map;  // resolved; none: derived from the height map by the bake
    std::string albedo_as_written, normal_map_as_written;
    std::array<double, 3> base_color{0.8, 0.8, 0.8};  // linear, multiplies the albedo
    double roughness = 0.6;
    double metallic = 0.0;
  } textures;

  // How a surface gets its tile coordinates (DESIGN 6, docs/MATERIALS.md). None of these keys
  // changes the bake (the VDM table is per tile, whatever the coordinates), so none of them is in
  // the atlas cache key: retiling a material never rebakes it.
  struct Tiling {
    // "uv": the mesh's TEXCOORD_0 times `repeat`; "auto": engine-made coordinates (tiling.h).
    // Unset: the loader decides, by the precedence in scene/scene_file.h (scene object `tiling`,
    // then this, then the glTF model's extras.mesotile_tiling, then auto).
    std::optional<tiling::TilingMode> mode;
    double repeat = 4.0;  // tiles per UV unit (uv mode)
    // Auto mode: tile_size (metres, the world width of one tile), symmetry (1, 2, 4) and align.
    // `options.up` is not a material key: it stays the world's +Y (DESIGN 2).
    tiling::TilingOptions options;
  } tiling;

  struct Bake {
    vdm::BakeParameters parameters;       // texels, polar_angles, azimuths, curvatures, ...
    std::uint64_t memory_budget_mb = 2048;
  } bake;

  struct Shading {
    ShadingModel model = ShadingModel::BlinnPhong;
    double ambient = 0.15;
    double specular = 0.5;
    double shininess = 64.0;
  } shading;

  struct Features {
    bool silhouettes = true;
    bool soft_silhouettes = true;
    bool shadows = true;
    bool soft_shadows = true;
    bool interpolation = true;
    double lod_fade_distance = 30.0;  // metres; 0 = never fade to normal mapping
    double shadow_bias = 0.002;       // tile units
  } features;

  // Line of each key in the file ("bake.texels" -> 12), for errors found after parsing.
  std::map<std::string, int> lines;
  int line_of(const std::string& key) const {
    const auto it = lines.find(key);
    return it == lines.end() ? 0 : it->second;
  }
};

// Parses a material file. Throws Error naming the file, line and key: ParseError (TOML syntax),
// ConfigUnknownKey, ConfigType, ConfigRange (with the allowed range), ConfigMissingKey, and
// FileNotFound for a referenced image that does not exist.
Material load_material(const fs::path& path);
// The same from text; `path` names the file in errors and anchors relative paths.
Material parse_material(std::string_view text, const fs::path& path);

// The material as a complete TOML file, every key present, defaults filled in, with comments
// giving each key's meaning and allowed range (mesotile-bake --explain).
std::string explain_material(const Material& material);

const char* shading_model_name(ShadingModel model);
const char* channel_name(vdm::HeightChannel channel);

}  // namespace mesotile::material
