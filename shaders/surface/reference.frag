#version 450 core
// Mode `reference`: real displaced geometry (render/reference_mesh.h: the refined base;
// reference.tesc and .tese: screen-adaptive tessellation and the displacement). The geometry
// decides what each pixel sees; the point seen is shaded exactly as the other modes shade their
// hit points: albedo and normal map at its tile position in the base surface's tangent frame
// (the normal map holds the mesostructure's normals, so the geometry's own would count them
// twice), the same shading model and light, and self-shadows from the shadow map, which the
// displaced geometry casts (surface/depth.frag after the same tessellation).
//
// The pixel's value is meant to be the mean over its area of what the displaced surface shows
// there (docs/FIDELITY.md, "reference"), estimated by its MSAA samples:
// - shaded once per sample, at the sample (gl_SampleID makes the stage run per sample): each
//   sample is a point of that area, whatever triangle covers it. Shaded once per triangle and
//   pixel, at the centroid of the samples it covers, a sub-pixel triangle on a steep flank would
//   lend its value to samples up to half a pixel away, and which ones depends on where the
//   tessellation's triangles fall;
// - the maps' prefilter footprint is the pixel's on the base surface, as vdm, pom and normal
//   mapping read them: the tile coordinates' screen derivatives taken through the base point
//   each displaced point came from (v_in.curvature, from reference.tese). The displaced facets'
//   own derivatives are finite differences over single sub-pixel triangles, which on a flank
//   differ from facet to facet by orders of magnitude, so the mip level (and the blur of the
//   normal map's bevels) would follow the tessellation. One prefilter for every mode also keeps
//   the comparison about geometry (hit points, occlusion, outlines, shadows), not filtering.
#include "surface_common.glsl"
#include "tile_view.glsl"

// Screen derivatives (dx, dy) of the tile coordinates along the base surface: the displaced
// point's derivatives of `tile` mapped through those of its base point's pixel position. Both are
// affine over a tessellated triangle, so the map is exact there: d tile / d base pixel =
// (d tile / d pixel) (d base pixel / d pixel)^-1. Where the displaced triangle is seen edge-on
// (the inverse degenerates) the displaced derivatives stay.
void base_footprint(vec2 tile, vec3 base_world, out vec2 dx, out vec2 dy) {
  dx = dFdx(tile);
  dy = dFdy(tile);
  vec4 clip = u_view_projection * vec4(base_world, 1.0);
  vec2 pixel = (clip.xy / clip.w * 0.5 + 0.5) * u_viewport.xy;
  mat2 to_base = mat2(dFdx(pixel), dFdy(pixel));
  if (abs(determinant(to_base)) > 1e-4) {
    mat2 m = mat2(dx, dy) * inverse(to_base);
    dx = m[0];
    dy = m[1];
  }
}

void main() {
  vec3 world_position = interpolateAtSample(v_in.world_position, gl_SampleID);
  TangentFrame f;
  f.n = normalize(interpolateAtSample(v_in.normal, gl_SampleID));
  vec3 t = interpolateAtSample(v_in.tangent, gl_SampleID).xyz;
  f.t = normalize(t - f.n * dot(f.n, t));
  f.b = cross(f.n, f.t) * (v_in.tangent.w < 0.0 ? -1.0 : 1.0);
  vec2 tile = interpolateAtSample(v_in.uv, gl_SampleID) * REPEAT;
  vec2 dx, dy;
  base_footprint(tile, interpolateAtSample(v_in.curvature, gl_SampleID), dx, dy);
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
