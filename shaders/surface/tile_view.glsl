// The `tile` debug view (render::DebugView::Tile), one function for every surface mode, so that
// the lattice of tile cells reads the same in vdm, pom, normal and reference: a checkerboard of
// cells with thin borders, a brightness ramp along tile +x and an arrow glyph per cell pointing
// along +x (with a short tick toward +y, so a mirrored chart shows too), lit by n.l, and the
// tiling's cones marked as red discs with a dark ring. docs/RENDERING.md shows a picture.
#pragma once
#include "surface_common.glsl"

// The cones of the object being drawn (singular points of its tile parametrization), world
// space. Mirrored in C++ by mesotile::render::ConeUniforms (uniforms.h).
layout(std140, binding = MT_UBO_CONES) uniform Cones {
  vec4 u_cone_count;              // x: cones in use (at most MT_MAX_CONES)
  vec4 u_cones[MT_MAX_CONES];     // xyz: world position
};

// Soft colours (linear) that stay apart under n.l and after sRGB: sand for even cells
// (floor(x) + floor(y) even), blue for odd ones; near-black lines and glyphs.
const vec3 MT_TILE_EVEN = vec3(0.80, 0.58, 0.32);
const vec3 MT_TILE_ODD = vec3(0.25, 0.42, 0.72);
const vec3 MT_TILE_BORDER = vec3(0.015);
const vec3 MT_TILE_GLYPH = vec3(0.03, 0.035, 0.06);
const vec3 MT_CONE_DISC = vec3(0.90, 0.03, 0.02);
const vec3 MT_CONE_RING = vec3(0.01);

// Signed distance (tile units, negative inside) to the orientation glyph, with q in tile units
// from the cell's centre: an arrow from just behind the centre to 0.38 along +x (shaft, then a
// head 0.21 long and 0.24 wide) and a short tick along +y at its tail. The glyph sits on the +x
// side of the centre, so its position alone tells +x from -x even where the head is a blur.
float tile_glyph_distance(vec2 q) {
  float shaft = max(abs(q.x - 0.04) - 0.15, abs(q.y) - 0.028);  // x in [-0.11, 0.19]
  float tick = max(abs(q.x + 0.08) - 0.028, abs(q.y - 0.08) - 0.08);  // x in [-0.11, -0.05], y in [0, 0.16]
  vec2 p = vec2(q.x, abs(q.y));
  // The head: the base x >= 0.17 and the edge from (0.17, 0.12) to the tip (0.38, 0); the max of
  // half-plane distances is exact inside and a lower bound outside, enough for anti-aliasing.
  float head = max(0.17 - q.x, dot(p - vec2(0.38, 0.0), normalize(vec2(0.12, 0.21))));
  return min(min(shaft, tick), head);
}

// The colour of the tile view at tile position `tile` (unwrapped tile units, x along tile +x,
// y in [0, aspect) per tile), with dx, dy its screen derivatives, taken of the continuous
// coordinates (never of wrapped ones, whose jumps would draw spikes). `world_point` is where the
// pixel's surface is in world space (the displaced hit where the mode displaces), `tile_length`
// the tile's width in metres there, `n` the unit normal to light by.
vec3 tile_view(vec2 tile, vec2 dx, vec2 dy, vec3 world_point, float tile_length, vec3 n) {
  // Cell coordinates: one unit per cell along both axes (a tile is 1 x aspect in tile units).
  vec2 to_cell = vec2(1.0, 1.0 / TILE_ASPECT);
  vec2 cell = tile * to_cell, cdx = dx * to_cell, cdy = dy * to_cell;
  // |grad| of each cell coordinate in cells per pixel; 1 / it is the pixel spacing of its lines.
  vec2 grad = max(sqrt(cdx * cdx + cdy * cdy), vec2(1e-6));
  vec2 spacing = 1.0 / grad;
  float cell_pixels = min(spacing.x, spacing.y);

  // Checkerboard, box-filtered over the pixel footprint (the exact integral of the separable
  // square wave, as in Quilez's filtered checkerboard): 0 / 1 parity where cells cover many
  // pixels, fading to an even 0.5 where they shrink below one, so distant cells never alias.
  vec2 w = max(abs(cdx), abs(cdy)) + 1e-4;
  vec2 square = 2.0 * (abs(fract((cell - 0.5 * w) * 0.5) - 0.5) - abs(fract((cell + 0.5 * w) * 0.5) - 0.5)) / w;
  float odd = 0.5 - 0.5 * square.x * square.y;
  vec3 color = mix(MT_TILE_EVEN, MT_TILE_ODD, odd);

  // Detail fades out where cells get small: borders between 4 and 8 pixels of line spacing (per
  // axis), the ramp with them, the glyph between 8 and 14 pixels per cell (below that it is a
  // blot). Faded, a cell is its plain colour at the ramp's mean brightness, so distant surfaces
  // keep their tone.
  vec2 line_detail = smoothstep(4.0, 8.0, spacing);
  float glyph_detail = smoothstep(8.0, 14.0, cell_pixels);

  // Orientation, 1: a ramp from 0.55 at the cell's -x border to 1 at its +x border (mean 0.775;
  // a shallower one did not read on a torus at 640 pixels).
  float ramp = mix(0.55, 1.0, fract(cell.x));
  color *= mix(0.775, ramp, line_detail.x);

  // Orientation, 2: the glyph. Its local coordinates wrap per cell, so its screen footprint is
  // taken by finite differences along dx and dy of the unwrapped q (no derivative of a wrapped
  // value), which is also what keeps it anti-aliased at any scale.
  vec2 q = (fract(cell) - 0.5) / to_cell;
  float sd = tile_glyph_distance(q);
  float footprint = max(length(vec2(tile_glyph_distance(q + dx) - sd, tile_glyph_distance(q + dy) - sd)), 1e-6);
  float glyph = clamp(0.5 - sd / footprint, 0.0, 1.0) * glyph_detail;
  color = mix(color, MT_TILE_GLYPH, glyph);

  // Borders at integer cell coordinates: distance to the nearest line in pixels (the wrapped
  // distance divided by the continuous gradient), full within 0.35 px, gone at 1.05 px: about
  // 1.4 px wide, anti-aliased.
  vec2 to_line = abs(fract(cell + 0.5) - 0.5) / grad;
  vec2 line = (1.0 - smoothstep(0.35, 1.05, to_line)) * line_detail;
  color = mix(color, MT_TILE_BORDER, max(line.x, line.y));

  // Light shading so the shape stays readable; the ambient floor keeps the side away from the
  // light legible.
  color *= 0.4 + 0.6 * max(dot(n, u_light_direction.xyz), 0.0);

  // Cones, unlit so they read on any side: a red disc of 0.25 tile widths (at least 3 pixels,
  // so a cone stays visible from afar) inside a dark ring, by world distance to the nearest cone.
  int cones = min(int(u_cone_count.x), MT_MAX_CONES);
  if (cones > 0) {
    float nearest = 1e30;
    for (int i = 0; i < cones; ++i) nearest = min(nearest, distance(world_point, u_cones[i].xyz));
    float pixel = tile_length * sqrt(length(dx) * length(dy));  // metres per pixel, about
    float radius = max(0.25 * tile_length, 3.0 * pixel);
    float ring = max(0.07 * tile_length, 1.5 * pixel);
    float aa = max(pixel, 1e-6);
    color = mix(color, MT_CONE_RING, 1.0 - smoothstep(radius + ring - aa, radius + ring, nearest));
    color = mix(color, MT_CONE_DISC, 1.0 - smoothstep(radius - aa, radius, nearest));
  }
  return color;
}
