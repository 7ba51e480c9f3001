#version 450 core
// Mode `reference`: real displaced geometry (render/reference_mesh.h: the refined base;
// reference.tesc and .tese: screen-adaptive tessellation and the displacement). The geometry
// decides what each pixel sees; the point seen is shaded exactly as the other modes shade their
// hit points: albedo and normal map at its tile position in the base surface's tangent frame
// (the normal map holds the mesostructure's normals, so the geometry's own would count them
// twice), the same shading model and light, and self-shadows from the shadow map, which the
// displaced geometry casts (surface/depth.frag after the same tessellation).
#include "surface_common.glsl"
#include "tile_view.glsl"

void main() {
  // At the centroid of the covered samples: the tessellation's triangles are smaller than a
  // pixel, so the pixel centre usually lies outside the one being shaded, and values
  // extrapolated there (on a steep flank, far along the tile) would change with the tessellation.
  vec3 world_position = interpolateAtCentroid(v_in.world_position);
  TangentFrame f;
  f.n = normalize(interpolateAtCentroid(v_in.normal));
  vec3 t = interpolateAtCentroid(v_in.tangent.xyz);
  f.t = normalize(t - f.n * dot(f.n, t));
  f.b = cross(f.n, f.t) * (v_in.tangent.w < 0.0 ? -1.0 : 1.0);
  vec2 tile = interpolateAtCentroid(v_in.uv) * REPEAT;
  vec2 dx = dFdx(tile), dy = dFdy(tile);
  vec3 v = -view_ray(world_position);
  if (MT_DEBUG_TILE_VIEW) {
    // Lit by the displaced geometry's own facet normal: the cells of the true displaced surface.
    vec3 n = normalize(cross(dFdx(world_position), dFdy(world_position)));
    n = dot(n, v) < 0.0 ? -n : n;
    o_color = vec4(tile_view(tile, dx, dy, world_position, v_in.tile_scale / REPEAT, n), 1.0);
    return;
  }
  if (u_surface_debug.x > 0.5) {
    o_color = vec4(tile, 0.0, 1.0);
    return;
  }
  o_color = vec4(shade_surface(f, tile, dx, dy, v, shadow_visibility(world_position)), 1.0);
}
