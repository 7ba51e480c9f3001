#version 450 core
// Mode `vdm`: view-dependent displacement mapping (Wang et al. 2003), DESIGN section 5, one
// fixed-cost lookup per pixel plus one for the self-shadow.
#include "surface_common.glsl"
#include "vdm_lookup.glsl"
#include "tile_view.glsl"

layout(depth_greater) out float gl_FragDepth;

#ifndef MT_SHADOW_RELATIVE_BIAS
#define MT_SHADOW_RELATIVE_BIAS 0.1  // measured on the fidelity cases: 0 -> 0.1 takes pebbles-genus2 from 14.9 to 13.2 levels
#endif

void main() {
  TangentFrame f = surface_frame();
  vec2 tile0 = v_in.uv * REPEAT;
  vec2 dx = dFdx(tile0), dy = dFdy(tile0);
  vec3 eye_to_fragment = view_ray(v_in.world_position);
  vec3 v = -eye_to_fragment;
  float tile_length = v_in.tile_scale / REPEAT;  // metres per tile (DESIGN 2: s)
  float distance_to_eye = length(v_in.world_position - u_camera_position.xyz);

  // 1. The view ray in tile space.
  vec3 r = to_tile_space(f, eye_to_fragment);
  float theta = acos(clamp(-r.z, -1.0, 1.0));
  float phi = atan(r.y, r.x);
  float c = u_vdm_options.y > 0.5 ? normal_curvature(v_in.curvature, phi) * tile_length : 0.0;

  // Minification (DESIGN 5.8): where a tile covers few pixels along either screen axis its
  // mesostructure is sub-pixel and the lookups alias, so VDM fades to (mipmapped) normal mapping:
  // from 8 pixels per tile (a narrower band drew a visible line across walls whose tile size
  // changes slowly, VDM's self-shadowed mortar against normal mapping's) to fully at 3; beyond the material's LOD fade distance (metres, 0:
  // none) too. Faded pixels still test the silhouette where a miss is possible at all: only
  // convex rays (c > 0) steeper than asin(1 - depth c) can leave the shell (DESIGN 3).
  float pixels_per_tile = 1.0 / max(max(length(dx), length(dy)), 1e-6);
  float fade = clamp((8.0 - pixels_per_tile) / 5.0, 0.0, 1.0);
  if (u_vdm_options.z > 0.0)
    fade = max(fade, clamp((distance_to_eye - u_vdm_options.z) / max(u_vdm_options.w, 1e-3), 0.0, 1.0));
  bool may_miss = u_vdm_options.x > 0.5 && c > 0.0 && theta > asin(clamp(1.0 - DEPTH * c, 0.0, 1.0)) - 0.05;
  // Fully faded pixels that cannot miss stay on the reference surface (d = 0, covered). One code
  // path rather than an early return: llvmpipe runs both sides of every branch (masked SIMD lanes,
  // measured in docs/perf/shader-cost.md), so a second shading path cost 11 more fetches per pixel.
  bool flat_lod = fade >= 1.0 && !may_miss;

  // 2. Lookup; 3. silhouette.
  VdmSample hit = vdm_lookup(tile0, theta, phi, c, dx, dy);
  if (flat_lod) hit = VdmSample(0.0, 1.0);
  float alpha = 1.0;
  if (u_vdm_options.x > 0.5) {
    if (hit.coverage < 0.5) discard;
    if (u_vdm_options.x > 1.5) alpha = clamp(hit.coverage * 2.0 - 0.5, 0.0, 1.0);
  }

  // 7. Depth of the hit: P + r d s (d is the straight distance along the ray, flat or curved).
  vec3 world_hit = v_in.world_position + eye_to_fragment * hit.d * tile_length;
  vec4 clip = u_view_projection * vec4(world_hit, 1.0);
  gl_FragDepth = clamp(0.5 * clip.z / clip.w + 0.5, gl_FragCoord.z, 1.0);
#ifdef MT_SHADOW_PASS
  return;  // casting into the shadow map: the displaced depth is all that counts (no shading, no self-shadow)
#endif

  // 4. The hit point: arc position and depth along the circle of curvature c.
  vec2 along = vdm_ray_point(hit.d, theta, c);
  vec2 azimuth = vec2(cos(phi), sin(phi));
  vec2 tile_hit = tile0 + along.x * azimuth;
  float depth_hit = along.y;

  // 6. Self-shadow: the light ray enters the reference surface upstream of the hit and must
  // travel l = depth_hit / cos(theta_L) to reach it; shadowed when the table says it stops sooner.
  float lit = 1.0;
  vec3 l = to_tile_space(f, u_light_direction.xyz);
  if (l.z <= 0.0) {
    lit = flat_lod ? 1.0 : 0.0;  // faded pixels are normal-mapped: their light term decides alone
  } else if (u_surface_pbr.w > 0.5 && depth_hit > 0.0) {
    float theta_l = acos(clamp(l.z, -1.0, 1.0));
    float phi_l = atan(-l.y, -l.x);  // direction of travel of the light ray
    float c_l = u_vdm_options.y > 0.5 ? normal_curvature(v_in.curvature, phi_l) * tile_length : 0.0;
    vec2 entry = tile_hit - depth_hit * tan(theta_l) * vec2(cos(phi_l), sin(phi_l));
    float path = depth_hit / max(cos(theta_l), 1e-3);
    float d_l = vdm_lookup(entry, theta_l, phi_l, c_l, dx, dy).d;
    // The light ray grazes the surface it lights, so d_l ~ path wherever the point is lit, and the
    // table's interpolation error (relative, largest toward grazing) would flip the test at
    // random: the bias is relative to the path, plus the material's absolute bias.
    float bias = u_surface_debug.y + MT_SHADOW_RELATIVE_BIAS * path;
    float blocked = path - d_l - bias;
    lit = u_surface_pbr.w > 1.5 ? 1.0 - smoothstep(0.0, bias + 0.02 * DEPTH, blocked) : (blocked > 0.0 ? 0.0 : 1.0);
  }

  // The tile view at the point the shading below uses (the hit, slid toward the reference point
  // in the fade band), faded pixels included: it must read at every distance.
  if (MT_DEBUG_TILE_VIEW) {
    o_color = vec4(tile_view(mix(tile_hit, tile0, fade), dx, dy, world_hit, tile_length, f.n), alpha);
    return;
  }

  float visibility = shadow_visibility(world_hit);

  if (u_surface_debug.x > 0.5 && !flat_lod) {
    // Debug views: 1 hit tile coordinates and depth, 2 coverage, 3 d, 4 curvature along the view, 5 theta.
    if (u_surface_debug.x < 1.5) o_color = vec4(tile_hit, depth_hit, 1.0);
    else if (u_surface_debug.x < 2.5) o_color = vec4(vec3(hit.coverage), 1.0);
    else if (u_surface_debug.x < 3.5) o_color = vec4(vec3(hit.d / max(DEPTH * 4.0, 1e-6)), 1.0);
    else if (u_surface_debug.x < 4.5) o_color = vec4(max(c, 0.0), max(-c, 0.0), 0.0, 1.0) * 4.0;
    else o_color = vec4(vec3(theta / 1.5707963), 1.0);
    return;
  }
  // The fade band shades once, at the hit point slid toward the reference point and with the
  // shadows faded out (the parallax and self-shadow fade as POM's depth scale does), rather than
  // shading twice and cross-fading: 2 fetches and one shading less per pixel. As before, the band
  // fades the shadow map's shadow of the displaced hit too (at grazing angles it darkens the
  // silhouette band: the frame goldens' rims); fully faded pixels take it at the reference point.
  float light = flat_lod ? visibility : mix(lit * visibility, 1.0, fade);
  vec3 color = shade_surface(f, mix(tile_hit, tile0, fade), dx, dy, v, light);
  o_color = vec4(color, alpha);
}
