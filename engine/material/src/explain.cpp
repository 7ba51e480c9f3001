// mesotile-bake --explain: the material with every default filled in, as a valid material file.
#include <mesotile/material/material.h>

#include <iomanip>
#include <sstream>

namespace mesotile::material {
namespace {
std::string quoted(const std::string& s) {
  std::ostringstream out;
  out << std::quoted(s);
  return out.str();
}
std::string number(double v) {
  std::ostringstream out;
  out << std::setprecision(10) << v;
  std::string s = out.str();
  if (s.find_first_of(".e") == std::string::npos && s.find("inf") == std::string::npos) s += ".0";
  return s;
}
const char* boolean(bool b) { return b ? "true" : "false"; }
std::string cat_scalar(const std::string& input) { return "the scalar " + input + " alone"; }
}  // namespace

std::string explain_material(const Material& m) {
  const auto& ms = m.mesostructure;
  const auto& tx = m.textures;
  const auto& b = m.bake.parameters;
  const auto& f = m.features;
  std::ostringstream o;
  o << "# " << m.file.string() << " with every default filled in (docs/MATERIALS.md).\n"
    << "name = " << quoted(m.name) << "\n\n"
    << "[mesostructure]\n"
    << "height_map = " << quoted(ms.height_map_as_written) << "  # " << ms.height_map.string() << "\n"
    << "channel = " << quoted(channel_name(ms.height.channel)) << "  # luminance | r | g | b | a\n"
    << "invert = " << boolean(ms.height.invert) << "\n"
    << "depth = " << number(ms.depth) << "  # tile units, (0, 0.5]\n\n"
    << "[textures]\n";
  constexpr const char* kModel = "  # the glTF model's own, through its own UVs (TEXCOORD_0)\n";
  if (tx.albedo_from_model) o << "albedo = \"model\"" << kModel;
  else if (tx.albedo) o << "albedo = " << quoted(tx.albedo_as_written) << "  # " << tx.albedo->string() << "\n";
  else o << "# albedo: none, base_color only\n";
  if (tx.normal_from_model)
    o << "normal_map = \"model\"  # the glTF model's own, bent further by the normal map derived from the height\n";
  else if (tx.normal_map) o << "normal_map = " << quoted(tx.normal_map_as_written) << "  # " << tx.normal_map->string() << "\n";
  else o << "# normal_map: none, derived from the height map by the bake (<name>.normal.png)\n";
  if (tx.normal_map)
    o << "normal_convention = " << quoted(normal_convention_name(tx.normal_convention))
      << "  # opengl (glTF, green up) | directx (green down) of normal_map\n";
  else o << "# normal_convention: opengl (the derived and the model's normal maps are glTF's)\n";
  if (tx.orm_from_model)
    o << "orm_map = \"model\"  # the glTF model's occlusionTexture (r) and metallicRoughnessTexture (g, b), its UVs\n";
  else if (tx.orm_map)
    o << "orm_map = " << quoted(tx.orm_map_as_written) << "  # " << tx.orm_map->string() << "\n"
      << "orm_channels = " << quoted(tx.orm_channels) << "  # channels of occlusion, roughness, metallic (r g b a, - none)\n";
  else o << "# orm_map: none (packed occlusion, roughness, metallic)\n";
  const char* const inputs[3] = {"occlusion", "roughness", "metallic"};
  const PbrMap* const maps[3] = {&tx.occlusion_map, &tx.roughness_map, &tx.metallic_map};
  for (int i = 0; i < 3; ++i) {
    if (maps[i]->present())
      o << inputs[i] << "_map = " << quoted(maps[i]->as_written) << "  # " << maps[i]->file->string() << "\n"
        << inputs[i] << "_channel = \"" << "rgba"[maps[i]->channel] << "\"  # r | g | b | a\n";
    else if (tx.orm_from_model || (tx.orm_map && tx.orm_channels[std::size_t(i)] != '-'))
      o << "# " << inputs[i] << "_map: from orm_map\n";
    else o << "# " << inputs[i] << "_map: none, " << (i == 0 ? "no occlusion" : cat_scalar(inputs[i])) << "\n";
  }
  o << "base_color = [" << number(tx.base_color[0]) << ", " << number(tx.base_color[1]) << ", " << number(tx.base_color[2])
    << "]  # linear, [0, 1], multiplies the albedo\n"
    << "roughness = " << number(tx.roughness) << "  # [0, 1], multiplies its map where there is one\n"
    << "metallic = " << number(tx.metallic) << "  # [0, 1], multiplies its map where there is one\n"
    << "occlusion_strength = " << number(tx.occlusion_strength) << "  # [0, 1]: ambient *= 1 + strength (occlusion - 1)\n\n"
    << "[tiling]\n";
  const auto& tl = m.tiling;
  // An unset mode stays unset (a comment), so that the explained file parses to the same material.
  if (tl.mode)
    o << "mode = " << quoted(tiling::tiling_mode_name(*tl.mode))
      << "  # auto | uv: engine-made tile coordinates, or the mesh's UVs times repeat; a scene object's tiling overrides it\n";
  else
    o << "# mode: unset, the loader decides: a scene object's tiling, else the glTF model's extras.mesotile_tiling, else auto\n";
  o << "repeat = " << number(tl.repeat) << "  # tiles per UV unit (uv mode), > 0\n"
    << "tile_size = " << number(tl.options.tile_size) << "  # metres, the world width of one tile (auto mode), [0.001, 100]\n"
    << "symmetry = " << tl.options.symmetry << "  # 1 | 2 | 4: the tile looks the same turned by 360/symmetry degrees\n"
    << "align = " << quoted(tiling::alignment_name(tl.options.align))
    << "  # smooth | curvature | up: the smoothest field, principal curvature directions, or tile y along world +Y (level courses)\n"
    << "cone_smoothing = " << number(tl.options.cone_smoothing)
    << "  # tiles, [0, 8]: curvature spread before the field is solved; more: fewer cones, more stretch (docs/TILING.md)\n"
    << "cone_merge = " << number(tl.options.cone_merge)
    << "  # tiles, [0, 2]: where the coordinates fold, cones within up to this distance are merged until nothing folds; 0: never\n"
    << "hard_edges = " << quoted(tiling::hard_edges_name(tl.options.hard_edges))
    << "  # auto | cut | continue: at the model's hard edges (split normals, >= 30 degrees) the pattern starts again (cut) "
       "or runs on with cones at the corners (continue); auto: cut for symmetry 1 and 2\n"
    << "refine = " << (tl.options.refine == tiling::kRefineAuto ? std::string("\"auto\"") : std::to_string(tl.options.refine))
    << "  # \"auto\" | 0 to 3: levels of midpoint subdivision of the model before its tile coordinates are made (4x the triangles "
       "each), for coarse models whose triangles are about a tile wide; auto: refined while the tiling misses its bounds and a "
       "level measurably helps, up to 2 levels and 50k triangles\n\n"
    << "[bake]\n"
    << "texels = " << b.texels << "  # table texels along x, [4, 2048]\n"
    << "polar_angles = " << b.polar_angles << "  # [2, 64]\n"
    << "azimuths = " << b.azimuths << "  # [4, 256]\n"
    << "curvatures = " << b.curvatures << "  # [1, 65], c = 0 always included\n"
    << "curvature_max = " << number(b.curvature_max) << "  # tile units, [0, 1/depth)\n"
    << "max_polar_angle = " << number(b.max_polar_angle_deg) << "  # degrees, [45, 89.5]\n"
    << "march_step = " << number(b.march_step) << "  # height-map pixels, [0.05, 2]\n"
    << "rank = " << b.compression_rank << "  # SVD components, [0, polar_angles * curvatures], 0 = raw only\n"
    << "memory_budget_mb = " << m.bake.memory_budget_mb << "  # [16, 1048576]\n\n"
    << "[shading]\n"
    << "model = " << quoted(shading_model_name(m.shading.model)) << "  # blinn-phong | metallic-roughness\n"
    << "ambient = " << number(m.shading.ambient) << "  # [0, 1]\n"
    << "specular = " << number(m.shading.specular) << "  # [0, 1]\n"
    << "shininess = " << number(m.shading.shininess) << "  # [1, 4096]\n\n"
    << "[features]\n"
    << "silhouettes = " << boolean(f.silhouettes) << "\n"
    << "soft_silhouettes = " << boolean(f.soft_silhouettes) << "\n"
    << "shadows = " << boolean(f.shadows) << "\n"
    << "soft_shadows = " << boolean(f.soft_shadows) << "\n"
    << "interpolation = " << boolean(f.interpolation) << "\n"
    << "lod_fade_distance = " << number(f.lod_fade_distance) << "  # metres, 0 = never fade\n"
    << "shadow_bias = " << number(f.shadow_bias) << "  # tile units, [0, 0.5]\n"
    << "refine_steps = " << f.refine_steps << "  # [0, 16], 0 = the table alone\n";
  return o.str();
}

}  // namespace mesotile::material
