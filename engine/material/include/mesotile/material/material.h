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
// Green channel of a tangent-space normal map: OpenGL / glTF (+Y up) or DirectX (+Y down).
enum class NormalConvention { OpenGL, DirectX };

// One scalar input read from one channel of an image (textures.roughness_map and the like).
struct PbrMap {
  std::optional<fs::path> file;  // resolved; none: the input's scalar alone
  std::string as_written;
  int channel = 0;               // 0 r, 1 g, 2 b, 3 a (grey images: their one channel)
  bool present() const { return file.has_value(); }
};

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
    // `albedo = "model"`, `normal_map = "model"`, `orm_map = "model"`: taken from the glTF model's
    // own material through the model's own UVs (TEXCOORD_0), while the relief, silhouettes and
    // self-shadows still come from the tiled height field (docs/MATERIALS.md "The model's own look").
    // The model's normal map is the base the tiled normal detail (derived from the height) bends.
    bool albedo_from_model = false, normal_from_model = false, orm_from_model = false;
    NormalConvention normal_convention = NormalConvention::OpenGL;  // of normal_map (a file)
    // Per-input maps (glTF metallic-roughness inputs): one channel of an image each.
    PbrMap occlusion_map, roughness_map, metallic_map;
    // A packed map, glTF order by default: orm_channels names the channel of occlusion, roughness
    // and metallic in turn ("rgb"), "-" for an input the map does not hold ("-gb": glTF's
    // metallicRoughnessTexture). An input given both here and by its own map is an error.
    std::optional<fs::path> orm_map;
    std::string orm_map_as_written;
    std::string orm_channels = "rgb";
    std::array<double, 3> base_color{0.8, 0.8, 0.8};  // linear, multiplies the albedo ([1, 1, 1] for "model")
    // Multiply their maps as glTF's factors do; without a map they are the value itself. Default
    // 0.6 and 0.0 without a map, 1.0 with one (the map alone).
    double roughness = 0.6;
    double metallic = 0.0;
    double occlusion_strength = 1.0;  // glTF occlusionTexture.strength: ambient *= 1 + strength (ao - 1)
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
    // Steps refining the table's hit on the full-resolution height map (view and light ray; 0: the
    // table alone, the paper's method; docs/VDM.md "Refinement").
    int refine_steps = 2;  // the knee of error against cost (docs/VDM.md)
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
const char* normal_convention_name(NormalConvention convention);

// Which image and channel feed occlusion, roughness and metallic: the input's own map, else the
// packed orm_map's channel for it; none: the scalar alone (or the model's, orm_from_model).
enum class PbrInput { Occlusion = 0, Roughness = 1, Metallic = 2 };
PbrMap pbr_map(const Material& material, PbrInput input);

}  // namespace mesotile::material
