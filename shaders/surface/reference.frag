#version 450 core
// Mode `reference`: real displaced geometry (render/reference_mesh.h). The displacement is in the
// mesh, so the shading normal is the displaced surface's own (the normal map would count the
// mesostructure twice); albedo, shading model and light are those of the other modes, and
// self-shadows come from the shadow map.
#include "surface_common.glsl"
#include "tile_view.glsl"

void main() {
  vec2 tile = v_in.uv * REPEAT;
  vec2 dx = dFdx(tile), dy = dFdy(tile);
  vec3 v = -view_ray(v_in.world_position);
  vec3 n = normalize(v_in.normal);
  if (MT_DEBUG_TILE_VIEW) {
    // Lit by the displaced surface's own normal (the only one the reference has), at its vertices'
    // own displaced positions: the cells of the true displaced geometry.
    o_color = vec4(tile_view(tile, dx, dy, v_in.world_position, v_in.tile_scale / REPEAT, n), 1.0);
    return;
  }
  if (u_surface_debug.x > 0.5) {
    o_color = vec4(tile, 0.0, 1.0);
    return;
  }
  o_color = vec4(shade(albedo_at(tile, dx, dy), n, v, shadow_visibility(v_in.world_position)), 1.0);
}
