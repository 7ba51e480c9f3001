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
  vec4 u_surface_debug;     // x: debug view (render::DebugView: 0 shaded, 1 raw hit tile coordinates and depth, 6 the tile view), y: shadow bias (tile units)
};

layout(binding = MT_TEX_ALBEDO) uniform sampler2D u_albedo_map;  // sRGB texture: sampled linear
layout(binding = MT_TEX_NORMAL) uniform sampler2D u_normal_map;  // glTF: +X right, +Y up (OpenGL)
layout(binding = MT_TEX_HEIGHT) uniform sampler2D u_height_map;  // r: H in [0, 1], 1 = top

in SurfaceVarying {
  vec3 world_position;
  vec3 normal;
  vec4 tangent;
  vec2 uv;
  vec3 curvature;
  float tile_scale;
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
struct TangentFrame {
  vec3 n, t, b;
};

TangentFrame surface_frame() {
  TangentFrame f;
  f.n = normalize(v_in.normal);
  f.t = normalize(v_in.tangent.xyz - f.n * dot(f.n, v_in.tangent.xyz));
  f.b = cross(f.n, f.t) * (v_in.tangent.w < 0.0 ? -1.0 : 1.0);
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

// Shading of albedo with unit normal n seen along -v, lit by the frame's light times `lit`.
vec3 shade(vec3 albedo, vec3 n, vec3 v, float lit) {
  vec3 l = u_light_direction.xyz;
  vec3 light = u_light_color.rgb * lit;
  if (u_surface_shading.w > 0.5)
    return metallic_roughness(albedo, u_surface_pbr.x, u_surface_pbr.y, n, l, v, light, u_surface_shading.x);
  return blinn_phong(albedo, n, l, v, light, u_surface_shading.x, u_surface_shading.y, u_surface_shading.z);
}

vec3 albedo_at(vec2 tile, vec2 dx, vec2 dy) {
  return textureGrad(u_albedo_map, tile_to_texture(tile), tile_to_texture(dx), tile_to_texture(dy)).rgb * u_surface_albedo.rgb;
}

// Shades the point at tile position `tile` (with derivatives dx, dy) seen along -v with the
// material's albedo and normal maps; `lit` is the shadow factor (1: lit).
vec3 shade_surface(TangentFrame f, vec2 tile, vec2 dx, vec2 dy, vec3 v, float lit) {
  vec3 nt = textureGrad(u_normal_map, tile_to_texture(tile), tile_to_texture(dx), tile_to_texture(dy)).xyz * 2.0 - 1.0;
  nt.xy *= u_surface_pbr.z;
  vec3 n = normalize(f.t * nt.x + f.b * nt.y + f.n * nt.z);
  return shade(albedo_at(tile, dx, dy), n, v, lit);
}
