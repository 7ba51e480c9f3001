// Lookup of the baked view-dependent distance table (DESIGN 3 to 5) in the raw atlas layout of
// common/atlas_layout.h: a 2D array texture, one layer per curvature slice, each layer n_phi x
// n_theta patches of the texel grid with wrapped gutters; r = d (tile units), g = coverage.
#pragma once
#include "atlas_layout.h"

layout(std140, binding = MT_UBO_VDM) uniform ViewDependentTable {
  vec4 u_vdm_dims;      // nx, ny, n_theta, n_phi
  vec4 u_vdm_sampling;  // n_c, theta_end (radians), c_max (tile units), tile aspect
  vec4 u_vdm_atlas;     // slice width, slice height (texels), max mip level, compressed: components summed (rank [+ 1])
  vec4 u_vdm_options;   // x: silhouettes (0 off, 1 hard, 2 soft), y: curvature on, z: LOD fade distance (m, 0 none), w: fade band (m)
};
layout(binding = MT_TEX_VDM) uniform sampler2DArray u_vdm_table;  // raw: (d, coverage) per c layer; compressed: W layers
#ifdef MT_VDM_COMPRESSED
layout(binding = MT_TEX_VDM_AUX) uniform sampler2DArray u_vdm_components;  // E_k(theta, c), 4 per layer
#endif

// Continuous sample indices (docs/VDM.md gives the spacings; these are their inverses).
float vdm_theta_index(float theta) {
  float n = u_vdm_dims.z;
  float t = clamp(theta / u_vdm_sampling.y, 0.0, 1.0);
  return (n - 1.0) * (1.0 - sqrt(1.0 - t));
}
float vdm_phi_index(float phi) {  // periodic, in [0, n_phi)
  float j = phi / 6.28318530718 * u_vdm_dims.w;
  return j - u_vdm_dims.w * floor(j / u_vdm_dims.w);
}
float vdm_curvature_index(float c) {
  float n = u_vdm_sampling.x;
  if (n < 1.5 || u_vdm_sampling.z <= 0.0) return 0.0;
  float n_neg = floor((n - 1.0) / 2.0), n_pos = n - 1.0 - n_neg;
  float a = clamp(abs(c) / u_vdm_sampling.z, 0.0, 1.0);
  return c >= 0.0 ? n_neg + n_pos * sqrt(a) : n_neg - n_neg * sqrt(a);
}

// Mip level of the atlas for screen derivatives dx, dy of the unwrapped tile coordinates: the
// isotropic level of GL 4.5 section 8.14.1, lambda = log2(rho), rho = the longer of the two
// derivative vectors in texels (texel_scale: texels per tile unit). Every fetch of a lookup shares
// it, so one log2 here and textureLod replace textureGrad's per-fetch level computation (the atlas
// has no anisotropic filtering, so the filtered result is the same).
float vdm_mip_level(vec2 dx, vec2 dy, vec2 texel_scale) {
  vec2 gx = dx * texel_scale, gy = dy * texel_scale;
  return 0.5 * log2(max(dot(gx, gx), dot(gy, gy)));
}

// Azimuth sample pair around continuous index pj in [0, n_phi]: (p0, p1) and the weight of p1.
// Comparisons instead of integer modulo, which has no SIMD instruction on x86 (llvmpipe runs it
// lane by lane).
ivec2 vdm_phi_pair(float pj) {
  int n_phi = int(u_vdm_dims.w);
  int p0 = min(int(pj), n_phi - 1);
  return ivec2(p0, p0 + 1 == n_phi ? 0 : p0 + 1);
}

// One patch, bilinear in (x, y) with the wrapped gutter: (d, coverage).
vec2 vdm_patch(vec2 texel, int theta_i, int phi_i, int c_i, float lod) {
  vec2 origin = vec2(MT_ATLAS_COLUMN(0, phi_i, int(u_vdm_dims.x)), MT_ATLAS_ROW(0, theta_i, int(u_vdm_dims.y)));
  vec2 uv = (origin + texel) / u_vdm_atlas.xy;
  return textureLod(u_vdm_table, vec3(uv, float(c_i)), lod).rg;
}

struct VdmSample {
  float d;         // tile units along the ray
  float coverage;  // 1 hit, 0 miss (interpolated)
};

#ifndef MT_VDM_COMPRESSED
// Where a ray's lookup reads the raw table: the texel in the tile (wrapped), the mip level for the
// screen derivatives dx, dy of the unwrapped tile coordinates, and the polar and azimuth samples
// around (theta, phi) with their weights.
struct VdmCell {
  vec2 texel;
  float lod;
  int t0, t1;  // polar samples, weight ft on t1
  float ft;
  ivec2 p;     // azimuth samples, weight fp on p.y
  float fp;
};

VdmCell vdm_cell(vec2 tile, float theta, float phi, vec2 dx, vec2 dy) {
  VdmCell cell;
  vec2 texel_scale = vec2(u_vdm_dims.x, u_vdm_dims.y / u_vdm_sampling.w);  // texels per tile unit
  vec2 wrapped = tile / vec2(1.0, u_vdm_sampling.w);
  cell.texel = (wrapped - floor(wrapped)) * vec2(u_vdm_dims.x, u_vdm_dims.y);
  cell.lod = vdm_mip_level(dx, dy, texel_scale);
  float ti = vdm_theta_index(theta);
  cell.t0 = int(floor(ti));
  cell.t1 = min(cell.t0 + 1, int(u_vdm_dims.z) - 1);
  cell.ft = ti - float(cell.t0);
  float pj = vdm_phi_index(phi);
  cell.p = vdm_phi_pair(pj);
  cell.fp = pj - floor(pj);
  return cell;
}

// The curvature slice cs of the cell: bilinear in (x, y), linear in theta and phi (4 fetches).
vec2 vdm_slice(VdmCell cell, int cs) {
  return mix(mix(vdm_patch(cell.texel, cell.t0, cell.p.x, cs, cell.lod), vdm_patch(cell.texel, cell.t1, cell.p.x, cs, cell.lod), cell.ft),
             mix(vdm_patch(cell.texel, cell.t0, cell.p.y, cs, cell.lod), vdm_patch(cell.texel, cell.t1, cell.p.y, cs, cell.lod), cell.ft),
             cell.fp);
}

// d and coverage at tile point `tile` for a ray of polar angle theta, azimuth phi and curvature c
// (tile units), interpolating bilinearly in (x, y) and linearly in theta, phi (periodic) and c:
// 8 bilinear fetches. dx, dy: screen derivatives of the unwrapped tile coordinates.
VdmSample vdm_lookup(vec2 tile, float theta, float phi, float c, vec2 dx, vec2 dy) {
  VdmCell cell = vdm_cell(tile, theta, phi, dx, dy);
  float ck = vdm_curvature_index(c);
  int c0 = int(floor(ck));
  int c1 = min(c0 + 1, int(u_vdm_sampling.x) - 1);
  vec2 s = mix(vdm_slice(cell, c0), vdm_slice(cell, c1), ck - float(c0));
  return VdmSample(s.x, s.y);
}

// The same on the nearest curvature slice: 4 bilinear fetches.
VdmSample vdm_lookup_nearest_c(vec2 tile, float theta, float phi, float c, vec2 dx, vec2 dy) {
  VdmCell cell = vdm_cell(tile, theta, phi, dx, dy);
  vec2 s = vdm_slice(cell, min(int(vdm_curvature_index(c) + 0.5), int(u_vdm_sampling.x) - 1));
  return VdmSample(s.x, s.y);
}
#else
// The compressed table (gpu_vdm_table.h): d = sum_k W_k(x, y, phi) E_k(theta, c). Per layer of
// 4 channels: W bilinear at the two azimuths (2 fetches), mixed in phi, and E bilinear in
// (theta, c) (1 fetch): the same interpolation as the raw lookup, since d is linear in W and E.
// The channels after the rank hold theta_max / (pi/2) of the convex slices: coverage is rebuilt
// from them (below) with no extra fetch. Layers: at most MT_VDM_MAX_W_LAYERS.
// 8-bit W (RGBA8): the scales are folded into E and the offsets ride on one constant channel, so
// "rank" (u_vdm_atlas.w) counts the components the lookup sums, that channel included.
VdmSample vdm_lookup(vec2 tile, float theta, float phi, float c, vec2 dx, vec2 dy) {
  vec2 texel_scale = vec2(u_vdm_dims.x, u_vdm_dims.y / u_vdm_sampling.w);
  vec2 wrapped = tile / vec2(1.0, u_vdm_sampling.w);
  vec2 texel = (wrapped - floor(wrapped)) * vec2(u_vdm_dims.x, u_vdm_dims.y);
  float lod = vdm_mip_level(dx, dy, texel_scale);
  float pj = vdm_phi_index(phi);
  ivec2 p = vdm_phi_pair(pj);
  int p0 = p.x, p1 = p.y;
  float fp = pj - floor(pj);
  vec2 uv0 = (vec2(MT_ATLAS_COLUMN(0, p0, int(u_vdm_dims.x)), MT_ATLAS_ROW(0, 0, int(u_vdm_dims.y))) + texel) / u_vdm_atlas.xy;
  vec2 uv1 = (vec2(MT_ATLAS_COLUMN(0, p1, int(u_vdm_dims.x)), MT_ATLAS_ROW(0, 0, int(u_vdm_dims.y))) + texel) / u_vdm_atlas.xy;
  float ck = vdm_curvature_index(c);
  vec2 e_uv = (vec2(vdm_theta_index(theta), ck) + 0.5) / vec2(u_vdm_dims.z, u_vdm_sampling.x);

  int rank = int(u_vdm_atlas.w);
  float n_c = u_vdm_sampling.x;
  int n_neg = int(floor((n_c - 1.0) / 2.0));
  int channels = rank + int(n_c) - 1 - n_neg;
  float d = 0.0;
  float w0[4 * MT_VDM_MAX_W_LAYERS], w1[4 * MT_VDM_MAX_W_LAYERS];  // channels at azimuths p0, p1
  for (int layer = 0; layer * 4 < channels; ++layer) {
    vec4 a = textureLod(u_vdm_table, vec3(uv0, float(layer)), lod);
    vec4 b = textureLod(u_vdm_table, vec3(uv1, float(layer)), lod);
    if (layer * 4 < rank) d += dot(mix(a, b, fp), texture(u_vdm_components, vec3(e_uv, float(layer))));
    w0[layer * 4 + 0] = a.x; w0[layer * 4 + 1] = a.y; w0[layer * 4 + 2] = a.z; w0[layer * 4 + 3] = a.w;
    w1[layer * 4 + 0] = b.x; w1[layer * 4 + 1] = b.y; w1[layer * 4 + 2] = b.z; w1[layer * 4 + 3] = b.w;
  }
  // theta_max of slice j at the two azimuths (x: p0, y: p1): pi/2 unless convex (j > n_neg).
  int c0 = int(floor(ck));
  int c1 = min(c0 + 1, int(n_c) - 1);
  vec2 tm0 = c0 > n_neg ? vec2(w0[rank + c0 - n_neg - 1], w1[rank + c0 - n_neg - 1]) : vec2(1.0);
  vec2 tm1 = c1 > n_neg ? vec2(w0[rank + c1 - n_neg - 1], w1[rank + c1 - n_neg - 1]) : vec2(1.0);
  // Coverage as the raw table holds it: at polar sample theta_i, 1 where theta_i < theta_max (a hit),
  // interpolated linearly in theta, phi and c like the raw lookup's coverage channel (x, y: theta_max
  // is filtered before the test), so compressed silhouettes sit where raw ones do (issue 14).
  float ti = vdm_theta_index(theta);
  float t0 = floor(ti), t1 = min(t0 + 1.0, u_vdm_dims.z - 1.0);
  float u0 = 1.0 - t0 / max(u_vdm_dims.z - 1.0, 1.0), u1 = 1.0 - t1 / max(u_vdm_dims.z - 1.0, 1.0);
  vec2 theta_i = u_vdm_sampling.y * (1.0 - vec2(u0 * u0, u1 * u1)) / 1.5707963;  // of pi/2, as theta_max
  // hit[c][phi] per theta sample (x: t0, y: t1)
  vec2 h00 = vec2(lessThan(theta_i, vec2(tm0.x))), h01 = vec2(lessThan(theta_i, vec2(tm0.y)));
  vec2 h10 = vec2(lessThan(theta_i, vec2(tm1.x))), h11 = vec2(lessThan(theta_i, vec2(tm1.y)));
  vec2 hit = mix(mix(h00, h01, fp), mix(h10, h11, fp), ck - float(c0));
  float coverage = mix(hit.x, hit.y, ti - t0);
  return VdmSample(d, coverage);
}
// The compressed lookup interpolates c inside its E fetch: no cheaper nearest-slice form.
#define vdm_lookup_nearest_c vdm_lookup
#endif

// Normal curvature along tile-space azimuth phi from the tensor (k11, k12, k22) in the (T, B)
// frame (Euler's formula, DESIGN 2). Tile y runs along -B, so the frame angle is -phi.
float normal_curvature_along(vec3 k, vec2 azimuth) {  // azimuth = (cos(phi), sin(phi))
  float c = azimuth.x, s = -azimuth.y;
  return k.x * c * c + 2.0 * k.y * c * s + k.z * s * s;
}

// How that normal curvature changes per unit moved along the same azimuth (the direction held):
// the tensor's derivative, the cubic form (c111, c112, c122, c222) in the (T, B) frame
// (geometry::TriangleMesh::curvature_rates), at (d, d, d).
float normal_curvature_rate_along(vec4 r, vec2 azimuth) {
  float c = azimuth.x, s = -azimuth.y;
  return r.x * c * c * c + 3.0 * r.y * c * c * s + 3.0 * r.z * c * s * s + r.w * s * s * s;
}

// Where a ray is after travelling t (tile units) with polar angle theta over a reference surface
// of curvature c: x = arc position along the azimuth, y = depth below the reference surface
// (DESIGN 3: the circle of radius 1/|c| in the plane of N and the azimuth).
// sin_cos_theta = (sin, cos) of theta, computed once per ray by the caller.
// One expression for both signs (s = sign c, W = R - s w): x = R atan(u, W), and the depth
// s (R - sqrt(u^2 + W^2)) written as (2 R w - s (u^2 + w^2)) / (R + sqrt(u^2 + W^2)), which has no
// cancellation and tends to the flat ray's w as c -> 0 (llvmpipe runs every side of a branch: the
// three cases cost two atan and two sqrt per call).
vec2 vdm_ray_point_sc(float t, vec2 sin_cos_theta, float c) {
  float u = t * sin_cos_theta.x, w = t * sin_cos_theta.y;
  float s = c < 0.0 ? -1.0 : 1.0;
  float R = 1.0 / max(abs(c), 1e-6);
  float W = R - s * w;
  return vec2(R * atan(u, W), (2.0 * R * w - s * (u * u + w * w)) / (R + sqrt(u * u + W * W)));
}
