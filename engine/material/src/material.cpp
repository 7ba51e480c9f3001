#include <mesotile/core/config.h>
#include <mesotile/core/error.h>
#include <mesotile/material/material.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace mesotile::material {
namespace {

template <typename... Args>
std::string cat(const Args&... args) {
  std::ostringstream out;  // not string operator+: g++ 12 reports a false -Wrestrict on chains of it
  (out << ... << args);
  return out.str();
}

// A path key and the text it was written as (mesotile-bake --explain shows both).
std::optional<fs::path> path_as_written(ConfigReader& r, const std::string& key, std::string& as_written) {
  auto resolved = r.path(key);
  if (resolved) as_written = *r.string(key);
  return resolved;
}

// `key = "model"`: the glTF model's own texture (the key is then no path).
bool from_model(ConfigReader& r, const std::string& key) {
  const toml::node* n = r.node(key);
  return n && n->is_string() && *n->value<std::string>() == "model";
}

}  // namespace

const char* normal_convention_name(NormalConvention c) { return c == NormalConvention::DirectX ? "directx" : "opengl"; }

PbrMap pbr_map(const Material& m, PbrInput input) {
  const auto& tx = m.textures;
  const int i = int(input);
  const PbrMap& own = i == 0 ? tx.occlusion_map : i == 1 ? tx.roughness_map : tx.metallic_map;
  if (own.present() || !tx.orm_map) return own;
  const char c = tx.orm_channels[std::size_t(i)];
  if (c == '-') return {};
  return {tx.orm_map, tx.orm_map_as_written, int(std::string_view("rgba").find(c))};
}

const char* shading_model_name(ShadingModel model) {
  return model == ShadingModel::BlinnPhong ? "blinn-phong" : "metallic-roughness";
}

const char* channel_name(vdm::HeightChannel c) {
  switch (c) {
    case vdm::HeightChannel::Luminance: return "luminance";
    case vdm::HeightChannel::R: return "r";
    case vdm::HeightChannel::G: return "g";
    case vdm::HeightChannel::B: return "b";
    case vdm::HeightChannel::A: return "a";
  }
  return "luminance";
}

Material parse_material(std::string_view text, const fs::path& path) {
  const toml::table root = parse_config(text, path);
  Material m;
  m.file = path;
  ConfigReader r(root, path);
  m.name = r.string("name").value_or(path.stem().string());
  if (m.name.empty() || m.name.find_first_of("/\\ \n") != std::string::npos)
    r.fail(ErrorId::ConfigRange, "name", cat("name = \"", m.name, "\" is out of range"), "a non-empty name without spaces or slashes");

  // [mesostructure]
  auto& ms = m.mesostructure;
  const auto height = path_as_written(r, "mesostructure.height_map", ms.height_map_as_written);
  if (!height) r.missing("mesostructure.height_map", "the height field image to bake");
  ms.height_map = *height;
  const std::string channel = r.choice("mesostructure.channel", "luminance", {"luminance", "r", "g", "b", "a"});
  ms.height.channel = channel == "r"   ? vdm::HeightChannel::R
                      : channel == "g" ? vdm::HeightChannel::G
                      : channel == "b" ? vdm::HeightChannel::B
                      : channel == "a" ? vdm::HeightChannel::A
                                       : vdm::HeightChannel::Luminance;
  ms.height.invert = r.boolean("mesostructure.invert", false);
  ms.depth = r.number("mesostructure.depth", 0.05, 0.0, 0.5, true);

  // [textures]
  auto& tx = m.textures;
  tx.albedo_from_model = from_model(r, "textures.albedo");
  if (!tx.albedo_from_model) tx.albedo = path_as_written(r, "textures.albedo", tx.albedo_as_written);
  tx.normal_from_model = from_model(r, "textures.normal_map");
  if (!tx.normal_from_model) tx.normal_map = path_as_written(r, "textures.normal_map", tx.normal_map_as_written);
  tx.normal_convention = r.choice("textures.normal_convention", "opengl", {"opengl", "directx"}) == "directx"
                             ? NormalConvention::DirectX
                             : NormalConvention::OpenGL;
  if (tx.normal_convention == NormalConvention::DirectX && !tx.normal_map)
    r.fail(ErrorId::ConfigRange, "textures.normal_convention", "textures.normal_convention = \"directx\" without a normal_map file",
           "a textures.normal_map image to flip (the derived and the model's normal maps are OpenGL / glTF)");
  tx.orm_from_model = from_model(r, "textures.orm_map");
  if (!tx.orm_from_model) tx.orm_map = path_as_written(r, "textures.orm_map", tx.orm_map_as_written);
  if (const auto channels = r.string("textures.orm_channels")) {
    const bool letters = channels->size() == 3 && channels->find_first_not_of("rgba-") == std::string::npos;
    if (!letters || *channels == "---")
      r.fail(ErrorId::ConfigRange, "textures.orm_channels", cat("textures.orm_channels = \"", *channels, "\" is not allowed"),
             "3 letters of r g b a, or - for an input the map lacks, naming the channel of occlusion, roughness and metallic "
             "in turn (glTF: \"rgb\", glTF metallicRoughnessTexture: \"-gb\")");
    if (!tx.orm_map)
      r.fail(ErrorId::ConfigRange, "textures.orm_channels", "textures.orm_channels without an orm_map file", "a textures.orm_map image");
    tx.orm_channels = *channels;
  }
  const char* const inputs[3] = {"occlusion", "roughness", "metallic"};
  PbrMap* const maps[3] = {&tx.occlusion_map, &tx.roughness_map, &tx.metallic_map};
  for (int i = 0; i < 3; ++i) {
    const std::string key = cat("textures.", inputs[i], "_map"), channel_key = cat("textures.", inputs[i], "_channel");
    maps[i]->file = path_as_written(r, key, maps[i]->as_written);
    const std::string channel = r.choice(channel_key, "r", {"r", "g", "b", "a"});
    maps[i]->channel = int(std::string_view("rgba").find(channel[0]));
    if (r.line(channel_key) && !maps[i]->file)
      r.fail(ErrorId::ConfigRange, channel_key, cat(channel_key, " without ", key), cat("a ", key, " image"));
    if (maps[i]->file && (tx.orm_from_model || (tx.orm_map && tx.orm_channels[std::size_t(i)] != '-')))
      r.fail(ErrorId::ConfigRange, key, cat(key, " and textures.orm_map both give ", inputs[i]),
             cat("one of them (or orm_channels with - for ", inputs[i], ")"));
  }
  const bool model = tx.albedo_from_model;
  if (const auto color = r.numbers("textures.base_color", 3, 0.0, 1.0))
    for (std::size_t i = 0; i < 3; ++i) tx.base_color[i] = (*color)[i];
  else if (model)
    tx.base_color = {1.0, 1.0, 1.0};  // the model's colour as painted (its own baseColorFactor applies)
  // With a map (or the model's) the scalar is glTF's factor on it, 1 by default: the map alone.
  const bool orm = tx.orm_from_model || tx.orm_map;
  tx.roughness = r.number("textures.roughness", orm || tx.roughness_map.present() ? 1.0 : 0.6, 0.0, 1.0);
  tx.metallic = r.number("textures.metallic", orm || tx.metallic_map.present() ? 1.0 : 0.0, 0.0, 1.0);
  tx.occlusion_strength = r.number("textures.occlusion_strength", 1.0, 0.0, 1.0);

  // [tiling]: the defaults are TilingOptions' own, so the material and the tiling module agree.
  auto& tl = m.tiling;
  const std::string mode = r.choice("tiling.mode", "", {tiling::tiling_mode_name(tiling::TilingMode::Auto),
                                                        tiling::tiling_mode_name(tiling::TilingMode::Uv)});
  if (!mode.empty()) tl.mode = tiling::parse_tiling_mode(mode);  // absent: the loader decides
  tl.repeat = r.number("tiling.repeat", 4.0, 0.0, 10000.0, true);
  const tiling::TilingOptions defaults;
  // 1 mm to 100 m: a tile below a millimetre is finer than any texel a renderer can show, one
  // above 100 m a whole scene; both are typos for another unit (centimetres, a UV scale).
  tl.options.tile_size = r.number("tiling.tile_size", defaults.tile_size, 0.001, 100.0);
  // The lattice transitions rotate by 360/N degrees, so only N dividing the square's 4-fold
  // symmetry is a tiling: 3 is an integer in range but no lattice symmetry.
  if (const toml::node* n = r.node("tiling.symmetry"); n && n->is_integer()) {
    const std::int64_t v = *n->value<std::int64_t>();
    if (v != 1 && v != 2 && v != 4)
      r.fail(ErrorId::ConfigRange, "tiling.symmetry", cat("tiling.symmetry = ", v, " is not allowed"),
             "1, 2 or 4: the tile looks the same turned by 360, 180 or 90 degrees");
  }
  tl.options.symmetry = r.integer("tiling.symmetry", defaults.symmetry, 1, 4);  // the type check
  std::vector<std::string> aligns;
  for (tiling::Alignment a : {tiling::Alignment::Smooth, tiling::Alignment::Curvature, tiling::Alignment::Up})
    aligns.push_back(tiling::alignment_name(a));
  tl.options.align = *tiling::parse_alignment(r.choice("tiling.align", tiling::alignment_name(defaults.align), aligns));
  // Tiles over which curvature is spread before the field is solved (fewer cones, more stretch).
  tl.options.cone_smoothing = r.number("tiling.cone_smoothing", defaults.cone_smoothing, 0.0, 8.0);
  // Where the coordinates fold: the largest radius (tiles) within which the field's cones are merged.
  tl.options.cone_merge = r.number("tiling.cone_merge", defaults.cone_merge, 0.0, 2.0);
  // What the pattern does at the model's hard edges (a box's): start again, or run on with cones.
  std::vector<std::string> hard_edges;
  for (tiling::HardEdges h : {tiling::HardEdges::Auto, tiling::HardEdges::Cut, tiling::HardEdges::Continue})
    hard_edges.push_back(tiling::hard_edges_name(h));
  tl.options.hard_edges = *tiling::parse_hard_edges(r.choice("tiling.hard_edges", tiling::hard_edges_name(defaults.hard_edges), hard_edges));
  // Levels of midpoint subdivision before the tiling, for coarse models (each 4x the triangles):
  // "auto" (the default) chooses by measuring the tiling (tiling::parametrize_refined), or 0 to 3.
  if (const toml::node* n = r.node("tiling.refine"); n && n->is_string()) {
    if (*n->value<std::string>() != "auto")
      r.fail(ErrorId::ConfigRange, "tiling.refine", cat("tiling.refine = \"", *n->value<std::string>(), "\" is not allowed"),
             "\"auto\" (the level chosen by measuring the tiling) or 0 to 3 levels");
    tl.options.refine = tiling::kRefineAuto;
  } else {
    tl.options.refine = int(r.integer("tiling.refine", tiling::kRefineAuto, 0, tiling::kRefineMax));
  }

  // [bake]
  vdm::BakeParameters& b = m.bake.parameters;
  b.depth = ms.depth;
  b.texels = r.integer("bake.texels", 64, 4, 2048);
  b.polar_angles = r.integer("bake.polar_angles", 8, 2, 64);
  b.azimuths = r.integer("bake.azimuths", 16, 4, 256);
  b.curvatures = r.integer("bake.curvatures", 5, 1, 65);
  b.curvature_max = r.number("bake.curvature_max", 0.5, 0.0, 100.0);
  if (b.curvature_max * ms.depth >= 1.0)
    r.fail(ErrorId::ConfigRange, r.line("bake.curvature_max") ? "bake.curvature_max" : "mesostructure.depth",
           cat("bake.curvature_max = ", b.curvature_max, " with depth ", ms.depth, " puts the circle centre above the mesostructure"),
           cat("curvature_max * depth < 1, i.e. curvature_max < ", 1.0 / ms.depth));
  b.max_polar_angle_deg = r.number("bake.max_polar_angle", 88.0, 45.0, 89.5);
  b.march_step = r.number("bake.march_step", 0.5, 0.05, 2.0);
  const int columns = b.polar_angles * b.curvatures;
  b.compression_rank = r.integer("bake.rank", std::min(16, columns), 0, 4096);
  if (b.compression_rank > columns)
    r.fail(ErrorId::ConfigRange, "bake.rank", cat("bake.rank = ", b.compression_rank, " is out of range"),
           cat("[0, polar_angles * curvatures] = [0, ", columns, "] (0: no compression)"));
  m.bake.memory_budget_mb = std::uint64_t(r.integer("bake.memory_budget_mb", 2048, 16, 1 << 20));

  // [shading]
  m.shading.model = r.choice("shading.model", "blinn-phong", {"blinn-phong", "metallic-roughness"}) == "blinn-phong"
                        ? ShadingModel::BlinnPhong
                        : ShadingModel::MetallicRoughness;
  m.shading.ambient = r.number("shading.ambient", 0.15, 0.0, 1.0);
  m.shading.specular = r.number("shading.specular", 0.5, 0.0, 1.0);
  m.shading.shininess = r.number("shading.shininess", 64.0, 1.0, 4096.0);

  // [features]
  auto& f = m.features;
  f.silhouettes = r.boolean("features.silhouettes", true);
  f.soft_silhouettes = r.boolean("features.soft_silhouettes", true);
  f.shadows = r.boolean("features.shadows", true);
  f.soft_shadows = r.boolean("features.soft_shadows", true);
  f.interpolation = r.boolean("features.interpolation", true);
  f.lod_fade_distance = r.number("features.lod_fade_distance", 30.0, 0.0, 1e6);
  f.shadow_bias = r.number("features.shadow_bias", 0.002, 0.0, 0.5);
  f.refine_steps = r.integer("features.refine_steps", 2, 0, 16);

  r.reject_unknown();
  // The line of every key, for errors found after parsing (every key was read: unknown ones threw).
  for (auto&& [k, v] : root) {
    m.lines[std::string(k.str())] = int(v.source().begin.line);
    if (const toml::table* section = v.as_table())
      for (auto&& [sk, sv] : *section) m.lines[cat(k.str(), '.', sk.str())] = int(sv.source().begin.line);
  }
  return m;
}

Material load_material(const fs::path& path) {
  return parse_material(read_text_file(path), path);
}

}  // namespace mesotile::material
