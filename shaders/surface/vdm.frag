#version 450 core
// Mode `vdm`: view-dependent displacement mapping (Wang et al. 2003), DESIGN section 5, one
// fixed-cost lookup per pixel plus one for the self-shadow, each refined by features.refine_steps
// fixed steps on the full-resolution height map (issue 13, docs/VDM.md "Refinement").
#include "surface_common.glsl"
#include "vdm_lookup.glsl"
#include "tile_view.glsl"

layout(depth_greater) out float gl_FragDepth;

#ifndef MT_SHADOW_RELATIVE_BIAS
#define MT_SHADOW_RELATIVE_BIAS 0.1  // measured on the fidelity cases: 0 -> 0.1 takes pebbles-genus2 from 14.9 to 13.2 levels
#endif
// Refinement (docs/VDM.md "Refinement"): the bracket around a table distance d is
// d +- (MT_REFINE_WINDOW d + MT_REFINE_WINDOW_DEPTH depth / cos(theta)) along the ray: the
// relative part covers the polar-angle interpolation (21% worst case at 8 angles, docs/VDM.md
// "Sampling"), the depth part the texel interpolation across the mesostructure's edges.
// Silhouette refinement: samples of the curved view ray through the shell where a miss is possible.
#ifndef MT_SILHOUETTE_STEPS
#define MT_SILHOUETTE_STEPS 8
#endif
#ifndef MT_REFINE_WINDOW
#define MT_REFINE_WINDOW 0.25
#endif
#ifndef MT_REFINE_WINDOW_DEPTH
#define MT_REFINE_WINDOW_DEPTH 0.15
#endif

// Mip level of the height map for the fragment's screen derivatives dx, dy (tile units): one
// level for every sample of the refinement, so each is a textureLod (llvmpipe computes a
// textureGrad's level per fetch); the same isotropic level as mesostructure_depth's textureGrad.
float vdm_height_lod(vec2 dx, vec2 dy) {
  return vdm_mip_level(tile_to_texture(dx), tile_to_texture(dy), vec2(textureSize(u_height_map, 0)));
}

// Gap of a ray at distance t from its entry point `tile` (tile units; polar angle theta given as
// sc = (sin, cos), computed once per ray: the refinement loops call this with the same theta, and
// llvmpipe hoists nothing out of a loop; unit azimuth vector `azimuth`, curvature c, the circle of
// DESIGN 3): the mesostructure's depth under the ray (full-resolution height map, bilinear, at mip
// level lod) minus the ray's depth. > 0: above the surface.
float vdm_gap(vec2 tile, vec2 azimuth, vec2 sc, float c, float t, float lod) {
  vec2 p = vdm_ray_point_sc(t, sc, c);
  return DEPTH * (1.0 - textureLod(u_height_map, tile_to_texture(tile + p.x * azimuth), lod).r) - p.y;
}

// The bracket [lo, hi] along the ray around the table's distance d.
vec2 vdm_refine_window(float d, vec2 sc) {
  float w = MT_REFINE_WINDOW * d + MT_REFINE_WINDOW_DEPTH * DEPTH / max(sc.y, 0.05);
  return vec2(max(d - w, 0.0), d + w);
}

// The view ray's first crossing of the height field inside the bracket around the table's hit d:
// steps + 1 samples, the first at or below the surface intersected linearly with the last above
// (the secant step, as POM's last step: Tatarchuk 2006). Below the surface at the bracket's start
// (the true hit is nearer): its start. Above it throughout, the hit lies beyond the bracket (the
// table was too near: next to a channel narrower than its texels, the facade's grout): its far end,
// the deepest point the ray is known to reach (docs/VDM.md "The bracket's far end"; the table's d
// there left shadow-map casters above the grout, which darkened its receivers).
float vdm_refine_hit(vec2 tile, vec2 azimuth, vec2 sc, float c, float d, int steps, float lod) {
  vec2 w = vdm_refine_window(d, sc);
  float h = (w.y - w.x) / float(steps);
  float t_prev = w.x, g_prev = vdm_gap(tile, azimuth, sc, c, w.x, lod);
  bool found = g_prev <= 0.0;
  float t_hit = found ? w.x : w.y;
  for (int i = 1; i <= steps && !found; ++i) {
    float t = w.x + h * float(i);
    float g = vdm_gap(tile, azimuth, sc, c, t, lod);
    if (g <= 0.0) {
      t_hit = mix(t_prev, t, g_prev / (g_prev - g));
      found = true;
    }
    t_prev = t;
    g_prev = g;
  }
  return t_hit;
}

// Silhouette refinement (docs/VDM.md "Refinement"): whether a convex ray (c > 0) hits the height
// field before it leaves the shell at t = 2 cos(theta) / c (DESIGN 3's circle), from `steps`
// samples of the gap at even spacing along it with the true c; the table clamps c to its
// curvature_max and interpolates coverage across 8 polar angles, which put the capsule's and the
// torus knot's outlines 2-3 px outside the reference's. x: 1 hit, 0 miss; y: the first crossing
// (secant between the samples around it). A loop with a per-pixel trip count (0 where no miss is
// possible): llvmpipe runs a loop only while one of its lanes needs it, so the cost is paid near
// outlines only.
vec2 vdm_refine_silhouette(vec2 tile, vec2 azimuth, vec2 sc, float c, int steps, float lod) {
  float t_exit = 2.0 * sc.y / max(c, 1e-4);
  float t_prev = 0.0, g_prev = 1.0;
  vec2 result = vec2(0.0);
  for (int i = 1; i <= steps && result.x == 0.0; ++i) {
    float t = t_exit * float(i) / float(steps + 1);
    float g = vdm_gap(tile, azimuth, sc, c, t, lod);
    if (g <= 0.0) result = vec2(1.0, mix(t_prev, t, g_prev / max(g_prev - g, 1e-9)));
    t_prev = t;
    g_prev = g;
  }
  return result;
}

// The light ray's self-shadow on the height map: from its entry point, `steps` samples (midpoints)
// of the bracket around the table's d_l, clipped to the path up to the relative bias before the
// hit (the point lit itself must not shadow itself): the most the ray runs below the surface
// there, less the material's absolute bias. > 0: blocked.
float vdm_refine_shadow(vec2 entry, vec2 azimuth, vec2 sc, float c, float d_l, float path, int steps, float lod) {
  float end = path * (1.0 - MT_SHADOW_RELATIVE_BIAS);
  vec2 w = min(vdm_refine_window(min(d_l, end), sc), vec2(end));
  float h = (w.y - w.x) / float(steps);
  float worst = -1e9;
  for (int i = 0; i < steps; ++i)
    worst = max(worst, -vdm_gap(entry, azimuth, sc, c, w.x + h * (float(i) + 0.5), lod));
  return worst - u_surface_debug.y;
}

// The curvature a convex ray meets on its way out of the shell (docs/VDM.md "Where the curvature
// ends"). DESIGN 3's circle holds the fragment's normal curvature c along the whole path, so where
// the surface flattens ahead (a bevel running into a flat face, a ridge into a saddle) a grazing ray
// left the shell under it while the real surface came back up to meet it: slits of background
// inside the outline (the rounded box's creases, Spot's head). With the curvature changing
// linearly along the path, c(t) = c + g t (g per tile), the surface falls c t^2 / 2 + g t^3 / 6
// below the tangent plane, and the ray, t cos(theta) deep, comes back out where
// g t^2 / 6 + c t / 2 = cos(theta): t = 2 cos(theta) / (c / 2 + sqrt(c^2 / 4 + 2 g cos(theta) / 3)).
// Returned: the curvature of the circle that leaves the shell at that t, 2 cos(theta) / t, or 0
// where the ray never comes out (the surface turns back first). Only a flattening surface (g < 0)
// counts: extrapolating a steepening one added misses (Spot's ear) and gained nothing measurable.
float vdm_path_curvature(float c, float g, float cos_theta) {
  float disc = 0.25 * c * c + (2.0 / 3.0) * min(g, 0.0) * cos_theta;
  return disc > 0.0 ? 0.5 * c + sqrt(disc) : 0.0;
}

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
  float cos_theta = clamp(-r.z, -1.0, 1.0);
  float theta = acos(cos_theta);
  vec2 sc = vec2(sqrt(1.0 - cos_theta * cos_theta), cos_theta);  // (sin, cos) of theta
  float phi = atan(r.y, r.x);
  // (cos, sin) of phi without the trigonometry (phi = 0 straight down, as atan(0, 0) gives).
  float r_xy = length(r.xy);
  vec2 azimuth = r_xy > 1e-7 ? r.xy / r_xy : vec2(1.0, 0.0);
  float c = u_vdm_options.y > 0.5 ? normal_curvature_along(v_in.curvature, azimuth) * tile_length : 0.0;

  // Minification (DESIGN 5.8): where a tile covers few pixels along either screen axis its
  // mesostructure is sub-pixel and the lookups alias, so VDM fades to (mipmapped) normal mapping:
  // from MT_VDM_FADE_PIXELS (8) pixels per tile (a narrower band drew a visible line across walls
  // whose tile size changes slowly, VDM's self-shadowed mortar against normal mapping's) to fully
  // at MT_VDM_FADED_PIXELS (3; common/bindings.h); beyond the material's LOD fade distance
  // (metres, 0: none) too. Faded pixels still test the silhouette where a miss is possible at all: only
  // convex rays (c > 0) steeper than asin(1 - depth c) can leave the shell (DESIGN 3).
  float pixels_per_tile = 1.0 / max(max(length(dx), length(dy)), 1e-6);
  float fade = clamp((float(MT_VDM_FADE_PIXELS) - pixels_per_tile) / float(MT_VDM_FADE_PIXELS - MT_VDM_FADED_PIXELS), 0.0, 1.0);
  if (u_vdm_options.z > 0.0)
    fade = max(fade, clamp((distance_to_eye - u_vdm_options.z) / max(u_vdm_options.w, 1e-3), 0.0, 1.0));
  bool may_miss = u_vdm_options.x > 0.5 && c > 0.0 && theta > asin(clamp(1.0 - DEPTH * c, 0.0, 1.0)) - 0.05;
  // A ray that may leave the shell follows the curvature it meets on the way (vdm_path_curvature);
  // the others keep the fragment's (their hit is near, and the interiors measured no better).
  if (may_miss) {
    // g: the change of c per tile along the path, from the mesh's per-vertex derivative of the
    // tensor (continuous across triangles; docs/VDM.md "Where the curvature ends").
    float g = normal_curvature_rate_along(v_in.curvature_rate, azimuth) * tile_length * tile_length;
    c = vdm_path_curvature(c, g, cos_theta);
    may_miss = c > 0.0 && theta > asin(clamp(1.0 - DEPTH * c, 0.0, 1.0)) - 0.05;
  }
  // Fully faded pixels that cannot miss stay on the reference surface (d = 0, covered). One code
  // path rather than an early return: llvmpipe runs both sides of every branch (masked SIMD lanes,
  // measured in docs/perf/shader-cost.md), so a second shading path cost 11 more fetches per pixel.
  bool flat_lod = fade >= 1.0 && !may_miss;

  // 2. Lookup; 3. silhouette. The shadow map's casters read the nearest curvature slice alone (4
  // fetches, not 8): their depth is refined on the height map next, and the images did not change
  // measurably (docs/VDM.md "Fade band, cast shadows and frame cost"). Not only with refinement:
  // llvmpipe runs both sides of a branch on a uniform, so choosing by refine_steps cost what the
  // nearest slice saves (vdm/pom-16 1.32-1.53 instead of 0.83-0.92, interleaved, 2026-12-21).
  // The camera's pass chooses at compile time instead (a second program, MT_VDM_TABLE_ONLY for
  // refine_steps 0): refined, its hit too starts from the nearest slice (docs/VDM.md "The view
  // ray's nearest slice"); the table alone, the paper's method, interpolates the slices.
  int refine_steps = int(u_surface_debug.z);
#if defined(MT_SHADOW_PASS) || !defined(MT_VDM_TABLE_ONLY)
  VdmSample hit = vdm_lookup_nearest_c(tile0, theta, phi, c, dx, dy);
#else
  VdmSample hit = vdm_lookup(tile0, theta, phi, c, dx, dy);
#endif
  if (flat_lod) hit = VdmSample(0.0, 1.0);
  float height_lod = vdm_height_lod(dx, dy);
  // 3a. Where a miss is possible, the silhouette from the curved ray on the height map (with
  // refinement on): coverage 1 or 0, and a hit the table called a miss starts from its crossing.
  int silhouette_steps = refine_steps > 0 && may_miss && !flat_lod ? MT_SILHOUETTE_STEPS : 0;
#ifdef MT_SHADOW_PASS
  // The casters keep the table's coverage: the march decides outlines as the camera sees them,
  // and in the shadow pass it cost 10% of vdm's frame (vdm / pom-16 1.20 -> 1.08, docs/VDM.md).
  silhouette_steps = 0;
#endif
  vec2 outline = vdm_refine_silhouette(tile0, azimuth, sc, c, silhouette_steps, height_lod);
  if (silhouette_steps > 0) {
    if (outline.x > 0.5 && hit.coverage < 0.5) hit.d = outline.y;
    hit.coverage = outline.x;
  }
  float alpha = 1.0;
  if (u_vdm_options.x > 0.5) {
    if (hit.coverage < 0.5) discard;
    if (u_vdm_options.x > 1.5) alpha = clamp(hit.coverage * 2.0 - 0.5, 0.0, 1.0);
  }
  // 3b. Refinement on the full-resolution height map from the table's hit (0 steps: the table
  // alone, the paper's method).
  if (refine_steps > 0 && !flat_lod) hit.d = vdm_refine_hit(tile0, azimuth, sc, c, hit.d, refine_steps, height_lod);

  // 7. Depth of the hit: P + r d s (d is the straight distance along the ray, flat or curved).
  vec3 world_hit = v_in.world_position + eye_to_fragment * hit.d * tile_length;
  vec4 clip = u_view_projection * vec4(world_hit, 1.0);
  gl_FragDepth = clamp(0.5 * clip.z / clip.w + 0.5, gl_FragCoord.z, 1.0);
#ifdef MT_SHADOW_PASS
  return;  // casting into the shadow map: the displaced depth is all that counts (no shading, no self-shadow)
#endif

  // 4. The hit point: arc position and depth along the circle of curvature c.
  vec2 along = vdm_ray_point_sc(hit.d, sc, c);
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
    vec2 sc_l = vec2(sqrt(max(1.0 - l.z * l.z, 0.0)), l.z);  // (sin, cos) of theta_l
    float phi_l = atan(-l.y, -l.x);  // direction of travel of the light ray
    float l_xy = length(l.xy);
    vec2 azimuth_l = l_xy > 1e-7 ? -l.xy / l_xy : vec2(1.0, 0.0);
    float c_l = u_vdm_options.y > 0.5 ? normal_curvature_along(v_in.curvature, azimuth_l) * tile_length : 0.0;
    vec2 entry = tile_hit - depth_hit * sc_l.x / sc_l.y * azimuth_l;
    float path = depth_hit / max(sc_l.y, 1e-3);
    // The nearest curvature slice (4 fetches): the refinement below brackets d_l on the height
    // map. With refine_steps 0 this and the casters are where vdm departs from the paper, which
    // interpolates the slices (a branch on refine_steps costs as much as it saves, above).
    float d_l = vdm_lookup_nearest_c(entry, theta_l, phi_l, c_l, dx, dy).d;
    // The light ray grazes the surface it lights, so d_l ~ path wherever the point is lit, and the
    // table's interpolation error (relative, largest toward grazing) would flip the test at
    // random: the bias is relative to the path, plus the material's absolute bias.
    float bias = u_surface_debug.y + MT_SHADOW_RELATIVE_BIAS * path;
    float blocked = path - d_l - bias;
    float soft = bias + 0.02 * DEPTH;
    if (refine_steps > 0) {  // refined: how far the light ray runs below the height map (a depth)
      blocked = vdm_refine_shadow(entry, azimuth_l, sc_l, c_l, d_l, path, refine_steps, height_lod);
      soft = u_surface_debug.y + 0.02 * DEPTH;
    }
    lit = u_surface_pbr.w > 1.5 ? 1.0 - smoothstep(0.0, soft, blocked) : (blocked > 0.0 ? 0.0 : 1.0);
  }

  // The tile view at the point the shading below uses (the hit, slid toward the reference point
  // in the fade band), faded pixels included: it must read at every distance.
  if (MT_DEBUG_TILE_VIEW) {
    o_color = vec4(tile_view(mix(tile_hit, tile0, fade), dx, dy, world_hit, tile_length, f.n), alpha);
    return;
  }

  // The shadow map at the hit. Its casters (MT_SHADOW_PASS) refined their depth on the height map
  // at the light's footprint, this hit at the camera's: prefiltered differently, the two surfaces
  // part by up to the relief's depth within a shadow texel, and a receiver on the camera's blurred
  // field below the caster's sharper tops darkened isolated pixels when minified (speckles,
  // docs/VDM.md "Refinement"). So the receiver is lifted to the caster's surface where that is
  // shallower (one fetch at the light's level); the self-shadow test above handles the relief's
  // own occlusion. In the fade band the receiver slides to the reference point with the shading
  // (below), so that at fade 1 every pixel, faded or still looked up, takes the shadow map where
  // normal mapping does.
  vec3 world_receiver = world_hit;
  if (refine_steps > 0 && !flat_lod && u_shadow.x > 0.5 && l.z > 0.0)
    world_receiver += f.n * max(depth_hit - shadow_caster_depth(tile_hit, l.z, tile_length), 0.0) * tile_length;
  float visibility = shadow_visibility(mix(world_receiver, v_in.world_position, fade));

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
  // self-shadow faded out (the parallax and self-shadow fade as POM's depth scale does), rather
  // than shading twice and cross-fading: 2 fetches and one shading less per pixel. The shadow
  // map's shadow is not faded: it is other objects' too. Fading it as well (light ->
  // mix(lit * visibility, 1, fade)) lit the pixels that still run the lookup at fade 1 (convex
  // rays near outlines, may_miss) inside cast shadows: a bright streak where one strand of the
  // shared torus knot passes in front of another (tests/gl/vdm_fade_shadow_test.cpp). With the
  // receiver kept at the hit instead, the band's grazing pixels speckled (the frame goldens'
  // rounded box, docs/VDM.md "Fade band, cast shadows and frame cost").
  float light = mix(lit, 1.0, fade) * visibility;
  // Shaded in the base surface's frame under the hit (base_frame_at: the normal turned by the
  // curvature tensor over the offset), as the reference shades its displaced point (docs/FIDELITY.md
  // "The error floor").
  vec2 tile_shade = mix(tile_hit, tile0, fade);
  vec3 color = shade_surface(base_frame_at(f, tile_shade - tile0, tile_length), tile_shade, dx, dy, v, light);
  o_color = vec4(color, alpha);
}
