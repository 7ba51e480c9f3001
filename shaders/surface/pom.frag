#version 450 core
// Mode `pom`: parallax occlusion mapping as Godot, Unity and Unreal ship it (Tatarchuk 2006,
// "Dynamic parallax occlusion mapping with approximate soft shadows"): a fixed number of depth
// layers along the tangent-space view ray through the height map, the hit refined by
// intersecting the last two samples linearly, then a shadow march toward the light.
#include "surface_common.glsl"
#include "tile_view.glsl"

layout(depth_greater) out float gl_FragDepth;

void main() {
  TangentFrame f = surface_frame();
  vec2 tile0 = v_in.uv * REPEAT;
  vec2 dx = dFdx(tile0), dy = dFdy(tile0);
  vec3 eye_to_fragment = view_ray(v_in.world_position);
  vec3 r = to_tile_space(f, eye_to_fragment);  // r.z < 0: into the surface
  float steps = max(u_surface_geometry.w, 1.0);
  vec2 slope = r.xy / max(-r.z, 1e-3);          // tile units of travel per unit of depth
  float layer = DEPTH / steps;

  // Layers z = 0, layer, 2 layer, ... depth: the first with z >= delta(p(z)) is below the surface.
  float z = 0.0, prev_z = 0.0, prev_gap = 0.0;
  float gap = mesostructure_depth(tile0, dx, dy);  // delta - z: > 0 while above the surface
  for (int i = 0; i < int(steps) && gap > 0.0; ++i) {
    prev_z = z;
    prev_gap = gap;
    z += layer;
    gap = mesostructure_depth(tile0 + slope * z, dx, dy) - z;
  }
  // Bisection (u_surface_debug.w steps; 0 in the product mode, as engines ship POM) inside the
  // layer that brackets the first crossing: the diagnostic "exact" of mesotile-fidelity (many
  // layers and this finish: the first hit of the flat ray on the prefiltered height field).
  int refine = int(u_surface_debug.w);
  if (refine > 0 && gap <= 0.0 && prev_gap > 0.0) {
    for (int i = 0; i < refine; ++i) {
      float mid = 0.5 * (prev_z + z);
      float g = mesostructure_depth(tile0 + slope * mid, dx, dy) - mid;
      if (g > 0.0) {
        prev_z = mid;
        prev_gap = g;
      } else {
        z = mid;
        gap = g;
      }
    }
  }
  // Linear refinement between the last sample above and the first below the surface.
  float z_hit = gap > 0.0 ? z : (prev_gap > 0.0 ? mix(prev_z, z, prev_gap / (prev_gap - gap)) : z);
  vec2 hit = tile0 + slope * z_hit;

  // Self-shadow: march from the hit toward the light; shadowed where the height field rises
  // above the light ray (less depth than the ray has there).
  float lit = 1.0;
  vec3 l = to_tile_space(f, u_light_direction.xyz);
  if (u_surface_pbr.w > 0.5 && l.z > 0.0 && z_hit > 0.0) {
    float shadow_steps = max(steps * 0.5, 1.0);
    vec2 light_slope = l.xy / max(l.z, 1e-3);
    float dz = z_hit / shadow_steps;
    float worst = 0.0;
    for (float zs = z_hit - dz; zs > 0.0; zs -= dz) {
      float rise = zs - mesostructure_depth(hit + light_slope * (z_hit - zs), dx, dy) - u_surface_debug.y;
      worst = max(worst, rise);
    }
    lit = u_surface_pbr.w > 1.5 ? 1.0 - smoothstep(0.0, 4.0 * layer, worst) : (worst > 0.0 ? 0.0 : 1.0);
  } else if (l.z <= 0.0) {
    lit = 0.0;
  }

  // Depth of the hit point: it lies z_hit / cos(theta) tile units along the ray.
  float tile_length = v_in.tile_scale / REPEAT;  // metres per tile
  vec3 world_hit = v_in.world_position + eye_to_fragment * (z_hit / max(-r.z, 1e-3)) * tile_length;
  vec4 clip = u_view_projection * vec4(world_hit, 1.0);
  gl_FragDepth = clamp(0.5 * clip.z / clip.w + 0.5, gl_FragCoord.z, 1.0);
#ifdef MT_SHADOW_PASS
  return;  // casting into the shadow map: the displaced depth is all that counts
#endif
  // The shadow map at the hit, the receiver lifted to the casters' surface where that is
  // shallower: the casters (this shader in the shadow pass) marched the height map at the shadow
  // map's mip level, the hit at the camera's, and a receiver below the casters' sharper tops was
  // shadowed by its own relief at random (as vdm.frag does, helper HA). docs/FIDELITY.md "The
  // error floor": interior colour error of pom-32 against the reference, as committed -> lifted,
  // bricks-uv_sphere-front 6.44 -> 5.32, pebbles-genus2-grazing 7.56 -> 7.29,
  // bricks-torus_knot-front 7.52 -> 6.34, weave-torus-front 6.28 -> 5.25,
  // bricks-uv_sphere-grazing 5.81 -> 5.52, rivets-rounded_box-front 4.68 -> 3.79 levels.
  vec3 world_receiver = world_hit;
  if (u_shadow.x > 0.5 && l.z > 0.0)
    world_receiver += f.n * max(z_hit - shadow_caster_depth(hit, l.z, tile_length), 0.0) * tile_length;
  lit *= shadow_visibility(world_receiver);

  vec3 v = -eye_to_fragment;
  if (MT_DEBUG_TILE_VIEW) {
    o_color = vec4(tile_view(hit, dx, dy, world_hit, tile_length, f.n), 1.0);
    return;
  }
  if (u_surface_debug.x > 0.5) {
    o_color = vec4(hit, z_hit, 1.0);
    return;
  }
  o_color = vec4(shade_surface(f, hit, dx, dy, v, lit), 1.0);
}
