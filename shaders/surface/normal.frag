#version 450 core
// Mode `normal`: normal mapping only, the baseline every engine has.
#include "surface_common.glsl"
#include "tile_view.glsl"

void main() {
  TangentFrame f = surface_frame();
  vec2 tile = v_in.uv * REPEAT;
  vec2 dx = dFdx(tile), dy = dFdy(tile);
  vec3 v = -view_ray(v_in.world_position);
  if (MT_DEBUG_TILE_VIEW) {
    o_color = vec4(tile_view(tile, dx, dy, v_in.world_position, v_in.tile_scale / REPEAT, f.n), 1.0);
    return;
  }
  if (u_surface_debug.x > 0.5) {
    o_color = vec4(tile, 0.0, 1.0);
    return;
  }
  o_color = vec4(shade_surface(f, tile, dx, dy, v, shadow_visibility(v_in.world_position)), 1.0);
}
