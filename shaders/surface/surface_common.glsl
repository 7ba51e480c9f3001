// What every surface mode shares: the material block, its maps, the tangent frame and tile
// space, and shading. Mirrored in C++ by mesotile::render::SurfaceUniforms (uniforms.h).
#pragma once
#include "../common/frame.glsl"
#include "../common/lighting.glsl"

layout(std140, binding = MT_UBO_SURFACE) uniform Surface {
  vec4 u_surface_geometry;  // x: depth (tile units), y: repeat (tiles per UV unit), z: tile aspect (height / width), w: POM steps
  vec4 u_surface_shading;   // x: ambient, y: specular, z: shininess, w: model (0 Blinn-Phong, 1 metallic-roughness)
  vec4 u_surface_pbr;       // x: metallic, y: roughness, z: normal-map scale, w: self-shadows (0 off, 1 hard, 2 soft)
  vec4 u_surface_albedo;    // rgb: factor on the albedo map
  vec4 u_surface_debug;     // x: debug view (render::DebugView: 0 shaded, 1 raw hit tile coordinates and depth, 6 the tile view), y: shadow bias (tile units), z: vdm refine steps, w: pom bisection steps
  vec4 u_surface_maps;      // xyz: channel + 1 (0: none) of the occlusion, roughness, metallic maps; w: occlusion strength
  vec4 u_surface_model;     // 1 where taken from the model through its own UVs: x albedo, y normal map, z ORM; w: 1 = normal map green down (DirectX)
};

layout(binding = MT_TEX_ALBEDO) uniform sampler2D u_albedo_map;  // sRGB texture: sampled linear
layout(binding = MT_TEX_NORMAL) uniform sampler2D u_normal_map;  // glTF: +X right, +Y up (OpenGL)
layout(binding = MT_TEX_HEIGHT) uniform sampler2D u_height_map;  // r: H in [0, 1], 1 = top
layout(binding = MT_TEX_OCCLUSION) uniform sampler2D u_occlusion_map;  // linear; channel u_surface_maps.x - 1
layout(binding = MT_TEX_ROUGHNESS) uniform sampler2D u_roughness_map;  // linear; channel u_surface_maps.y - 1
layout(binding = MT_TEX_METALLIC) uniform sampler2D u_metallic_map;    // linear; channel u_surface_maps.z - 1
layout(binding = MT_TEX_MODEL_NORMAL) uniform sampler2D u_model_normal_map;  // the model's own, glTF convention

in SurfaceVarying {
  vec3 world_position;
  vec3 normal;
  vec4 tangent;
  vec2 uv;
  vec3 curvature;
  float tile_scale;
  vec2 model_uv;
  vec4 curvature_rate;
} v_in;

layout(location = 0) out vec4 o_color;  // linear

layout(binding = MT_TEX_SHADOW) uniform sampler2DShadow u_shadow_map;

// Visibility of world point p from the light through the shadow map: 3x3 percentage-closer
// filtering (Reeves et al. 1987). 1 where there is no shadow map or p is outside it.
float shadow_visibility(vec3 p) {
  if (u_shadow.x < 0.5) return 1.0;
  vec4 clip = u_light_view_projection * vec4(p, 1.0);
  vec3 q = clip.xyz / clip.w * 0.5 + 0.5;
  if (any(lessThan(q, vec3(0.0))) || any(greaterThan(q, vec3(1.0)))) return 1.0;
  float sum = 0.0;
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) sum += texture(u_shadow_map, vec3(q.xy + vec2(i, j) * u_shadow.z, q.z - u_shadow.y));
  return sum / 9.0;
}

#define DEPTH (u_surface_geometry.x)
#define REPEAT (u_surface_geometry.y)
#define TILE_ASPECT (u_surface_geometry.z)
// render::DebugView::Tile: the readable tile view of tile_view.glsl, in every surface mode.
#define MT_DEBUG_TILE_VIEW (u_surface_debug.x > 5.5)

// The tangent frame (glTF: B = cross(N, T) * w) and tile space. Tile coordinates are
// (u, v) * repeat, so tile x runs along T. glTF's v grows toward the bottom of the image while B
// points toward its top (the normal map's +Y), so tile y runs along -B.
//
// With textures from the model (u_surface_model), the frame also carries what the shading needs
// to read the model's maps at a displaced hit: the model's UV at the fragment, the Jacobian
// taking a tile-coordinate offset to a model-UV offset, the model-UV derivatives, and the model's
// own tangent frame for its normal map. All of it comes from screen-space derivatives, which are
// taken here, at the start of every mode's main() (uniform control flow, before any discard).
struct TangentFrame {
  vec3 n, t, b;
  vec2 model_uv, model_dx, model_dy;
  mat2 tile_to_model;    // d(model uv) / d(tile coordinates), exact within a triangle
  vec3 model_t, model_b; // the model UVs' tangent frame (+u, and B toward the image's top)
};

bool uses_model_uvs() { return u_surface_model.x + u_surface_model.y + u_surface_model.z > 0.5; }

TangentFrame surface_frame() {
  TangentFrame f;
  f.n = normalize(v_in.normal);
  f.t = normalize(v_in.tangent.xyz - f.n * dot(f.n, v_in.tangent.xyz));
  f.b = cross(f.n, f.t) * (v_in.tangent.w < 0.0 ? -1.0 : 1.0);
  f.model_uv = v_in.model_uv;
  f.model_dx = vec2(0.0);
  f.model_dy = vec2(0.0);
  f.tile_to_model = mat2(0.0);
  f.model_t = f.t;
  f.model_b = f.b;
  if (uses_model_uvs()) {
    vec2 tile = v_in.uv * u_surface_geometry.y;
    f.model_dx = dFdx(v_in.model_uv);
    f.model_dy = dFdy(v_in.model_uv);
    // Both coordinate sets are linear over a triangle, so model = M tile + const there, and
    // M = [dm/dx dm/dy] [dt/dx dt/dy]^-1 from the two sets' screen derivatives.
    mat2 dm = mat2(f.model_dx, f.model_dy), dt = mat2(dFdx(tile), dFdy(tile));
    float det = determinant(dt);
    f.tile_to_model = abs(det) > 1e-12 ? dm * inverse(dt) : mat2(0.0);
    // The model's tangent frame from derivatives (Schüler 2006, "Normal mapping without
    // precomputed tangents", ShaderX5): T along +u, B along -v (glTF's v grows down the image).
    vec3 dp1 = dFdx(v_in.world_position), dp2 = dFdy(v_in.world_position);
    vec3 dp2perp = cross(dp2, f.n), dp1perp = cross(f.n, dp1);
    vec3 t = dp2perp * f.model_dx.x + dp1perp * f.model_dy.x;
    vec3 b = -(dp2perp * f.model_dx.y + dp1perp * f.model_dy.y);
    float scale = inversesqrt(max(max(dot(t, t), dot(b, b)), 1e-30));
    f.model_t = t * scale;
    f.model_b = b * scale;
  }
  return f;
}

// The base surface's frame under a point `offset` tile units from the fragment (a displaced hit),
// tile_length metres per tile: the normal turned by the curvature tensor (v_in.curvature, DESIGN
// 2: (k11, k12, k22) in (T, B), 1/m, positive convex), dn = K a for the offset a in metres along
// T and B, so that a hit is shaded with the base normal under it, as the reference's displaced
// point is. For the modes that have curvature (vdm); pom, as engines ship it, keeps the
// fragment's frame. Measured (docs/FIDELITY.md "The error floor"): with constant albedo and no
// normal map or shadows, bricks-uv_sphere-front's interior error 2.39 -> 0.42 levels.
TangentFrame base_frame_at(TangentFrame f, vec2 offset, float tile_length) {
  vec2 a = vec2(offset.x, -offset.y) * tile_length;  // tile y runs along -B
  vec3 k = v_in.curvature;
  vec3 n = normalize(f.n + (k.x * a.x + k.y * a.y) * f.t + (k.y * a.x + k.z * a.y) * f.b);
  f.t = normalize(f.t - n * dot(n, f.t));
  f.b = cross(n, f.t) * (v_in.tangent.w < 0.0 ? -1.0 : 1.0);
  f.n = n;
  return f;
}

// A world direction in tile space: (along tile x, along tile y, along N).
vec3 to_tile_space(TangentFrame f, vec3 d) { return vec3(dot(d, f.t), -dot(d, f.b), dot(d, f.n)); }

// Texture coordinates of a tile position: the map covers one tile, [0, 1) x [0, aspect).
vec2 tile_to_texture(vec2 tile) { return vec2(tile.x, tile.y / TILE_ASPECT); }

// delta(x, y) = depth * (1 - H) (DESIGN 2), sampled with the continuous derivatives of the
// unwrapped tile coordinates so that mip selection never sees the wrap.
float mesostructure_depth(vec2 tile, vec2 dx, vec2 dy) {
  return DEPTH * (1.0 - textureGrad(u_height_map, tile_to_texture(tile), tile_to_texture(dx), tile_to_texture(dy)).r);
}

// delta(tile) as the shadow pass's casters see it (vdm and pom cast their displaced hits): at the
// mip level of one shadow-map texel on the surface (u_shadow.z: a texel in [0, 1] light units;
// the light's orthographic scale from u_light_view_projection's first row), stretched by 1 / cos
// of the light's polar angle (cos_l), as the caster's screen derivatives are; tile_length metres
// per tile. vdm.frag and pom.frag lift their shadow-map receivers to it (docs/VDM.md "Refinement").
float shadow_caster_depth(vec2 tile, float cos_l, float tile_length) {
  vec3 row = vec3(u_light_view_projection[0][0], u_light_view_projection[1][0], u_light_view_projection[2][0]);
  float texel = 2.0 * u_shadow.z / length(row) / (max(cos_l, 0.05) * tile_length);  // tile units
  float lod = log2(max(texel * float(textureSize(u_height_map, 0).x), 1e-6));
  return DEPTH * (1.0 - textureLod(u_height_map, tile_to_texture(tile), lod).r);
}

// GGX / Trowbridge-Reitz with Smith-Schlick visibility and Schlick Fresnel: the glTF 2.0
// metallic-roughness model (glTF spec, Appendix B).
vec3 metallic_roughness(vec3 base, float metallic, float roughness, vec3 n, vec3 l, vec3 v, vec3 light_color, float ambient) {
  float a = max(roughness * roughness, 1e-3);
  vec3 h = normalize(l + v);
  float nl = max(dot(n, l), 0.0), nv = max(dot(n, v), 1e-4), nh = max(dot(n, h), 0.0), vh = max(dot(v, h), 0.0);
  float d = a * a / (3.14159265 * pow(nh * nh * (a * a - 1.0) + 1.0, 2.0));
  float k = a / 2.0;
  float vis = 1.0 / ((nl * (1.0 - k) + k) * (nv * (1.0 - k) + k) * 4.0);
  vec3 f0 = mix(vec3(0.04), base, metallic);
  vec3 f = f0 + (1.0 - f0) * pow(1.0 - vh, 5.0);
  vec3 diffuse = (1.0 - f) * (1.0 - metallic) * base / 3.14159265;
  return base * ambient + (diffuse + f * d * vis) * light_color * nl * 3.14159265;
}

// What the shading reads at a point besides its normal: albedo and the metallic-roughness inputs.
struct SurfaceInputs {
  vec3 albedo;
  float occlusion, roughness, metallic;
};

// Where a map is read: its texture coordinates and their derivatives, the tile's for the
// material's own maps, the model's own UVs at the displaced hit for the model's.
struct MapCoordinates {
  vec2 uv, dx, dy;
};

MapCoordinates tile_coordinates(vec2 tile, vec2 dx, vec2 dy) {
  return MapCoordinates(tile_to_texture(tile), tile_to_texture(dx), tile_to_texture(dy));
}

// The model's UV of the hit at tile position `tile`: the fragment's own, moved by the hit's offset
// from the fragment's tile position (so the model's paint follows the relief's parallax).
MapCoordinates model_coordinates(TangentFrame f, vec2 tile) {
  vec2 tile0 = v_in.uv * REPEAT;
  return MapCoordinates(f.model_uv + f.tile_to_model * (tile - tile0), f.model_dx, f.model_dy);
}

float map_channel(sampler2D map, float channel, MapCoordinates c) {
  return textureGrad(map, c.uv, c.dx, c.dy)[int(channel) - 1];
}

// The inputs at tile position `tile` (the displaced hit in vdm and pom): the material's maps
// through the tile coordinates, the model's through its own UVs. Without maps: the scalars.
SurfaceInputs surface_inputs(TangentFrame f, vec2 tile, vec2 dx, vec2 dy) {
  MapCoordinates tc = tile_coordinates(tile, dx, dy);
  MapCoordinates mc = tc;
  if (uses_model_uvs()) mc = model_coordinates(f, tile);
  SurfaceInputs s;
  MapCoordinates ac = u_surface_model.x > 0.5 ? mc : tc;
  s.albedo = textureGrad(u_albedo_map, ac.uv, ac.dx, ac.dy).rgb * u_surface_albedo.rgb;
  MapCoordinates oc = u_surface_model.z > 0.5 ? mc : tc;
  s.occlusion = 1.0;
  s.roughness = u_surface_pbr.y;
  s.metallic = u_surface_pbr.x;
  if (u_surface_maps.x > 0.5) s.occlusion = 1.0 + u_surface_maps.w * (map_channel(u_occlusion_map, u_surface_maps.x, oc) - 1.0);
  if (u_surface_maps.y > 0.5) s.roughness *= map_channel(u_roughness_map, u_surface_maps.y, oc);
  if (u_surface_maps.z > 0.5) s.metallic *= map_channel(u_metallic_map, u_surface_maps.z, oc);
  return s;
}

// Shading of inputs s with unit normal n seen along -v, lit by the frame's light times `lit`.
// Occlusion darkens the ambient term alone, as glTF's occlusionTexture does.
vec3 shade_inputs(SurfaceInputs s, vec3 n, vec3 v, float lit) {
  vec3 l = u_light_direction.xyz;
  vec3 light = u_light_color.rgb * lit;
  float ambient = u_surface_shading.x;
  if (u_surface_maps.x > 0.5) ambient *= s.occlusion;
  if (u_surface_shading.w > 0.5)
    return metallic_roughness(s.albedo, s.metallic, s.roughness, n, l, v, light, ambient);
  return blinn_phong(s.albedo, n, l, v, light, ambient, u_surface_shading.y, u_surface_shading.z);
}

// Shading of albedo with unit normal n seen along -v (the material's scalars, no maps).
vec3 shade(vec3 albedo, vec3 n, vec3 v, float lit) {
  return shade_inputs(SurfaceInputs(albedo, 1.0, u_surface_pbr.y, u_surface_pbr.x), n, v, lit);
}

vec3 albedo_at(vec2 tile, vec2 dx, vec2 dy) {
  return textureGrad(u_albedo_map, tile_to_texture(tile), tile_to_texture(dx), tile_to_texture(dy)).rgb * u_surface_albedo.rgb;
}

// The shading normal at tile position `tile`: the material's normal map (DirectX maps' green
// flipped) in the tile frame; with the model's normal map, that detail bends the model's normal
// (its map in its own UVs' frame) rather than the interpolated one.
vec3 surface_normal(TangentFrame f, vec2 tile, vec2 dx, vec2 dy) {
  vec3 nt = textureGrad(u_normal_map, tile_to_texture(tile), tile_to_texture(dx), tile_to_texture(dy)).xyz * 2.0 - 1.0;
  if (u_surface_model.w > 0.5) nt.y = -nt.y;
  nt.xy *= u_surface_pbr.z;
  vec3 base = f.n, t = f.t, b = f.b;
  if (u_surface_model.y > 0.5) {
    MapCoordinates mc = model_coordinates(f, tile);
    vec3 nm = textureGrad(u_model_normal_map, mc.uv, mc.dx, mc.dy).xyz * 2.0 - 1.0;
    base = normalize(f.model_t * nm.x + f.model_b * nm.y + f.n * nm.z);
    t = normalize(f.t - base * dot(base, f.t));
    b = cross(base, t) * (v_in.tangent.w < 0.0 ? -1.0 : 1.0);
  }
  return normalize(t * nt.x + b * nt.y + base * nt.z);
}

// Shades the point at tile position `tile` (with derivatives dx, dy) seen along -v with the
// material's maps (albedo, normal, occlusion, roughness, metallic, or the model's) read there;
// `lit` is the shadow factor (1: lit). Every mode's shading (reference's too) goes through here,
// so every mode reads every map at the point it shades.
vec3 shade_surface(TangentFrame f, vec2 tile, vec2 dx, vec2 dy, vec3 v, float lit) {
  return shade_inputs(surface_inputs(f, tile, dx, dy), surface_normal(f, tile, dx, dy), v, lit);
}
