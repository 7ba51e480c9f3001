#version 450 core
// Mode `reference`, tessellation evaluation: each generated vertex is the refined base's point
// (linear on the limit-surface triangle) moved along the interpolated normal by -delta(uv) s,
// delta = depth (1 - H) in tile units from the full-resolution height map, s metres per tile.
// The map is read prefiltered to the pixel's footprint (displacement(), `filter pixels`): the
// surface a pixel can resolve, which the tessellation then samples, so finer tessellation
// converges to it rather than aliasing texels smaller than a pixel.
// Where a seam splits the tile coordinates (both ends of an edge, or a corner, are seam
// vertices), the displacement is the welded one interpolated linearly: the two sides agree.
#include "reference_tessellation.glsl"

layout(triangles, equal_spacing, ccw) in;

in ReferenceVertex { REFERENCE_VERTEX_MEMBERS } v_in[];

out SurfaceVarying {
  vec3 world_position;
  vec3 normal;
  vec4 tangent;
  vec2 uv;
  vec3 curvature;  // the reference's: the base point (world) this point was displaced from (reference.frag's footprint)
  float tile_scale;
  vec2 model_uv;  // the reference refines the tile UVs only: the model's own UVs are those
  vec4 curvature_rate;  // unused by the reference
} v_out;

// Interpolation written so that both triangles of a shared edge compute bit-identical values
// there: one weight is exactly 0, and the sum of the other two products commutes.
#define INTERPOLATE(member) (b.x * v_in[0].member + b.y * v_in[1].member + b.z * v_in[2].member)

bool seam(int i) { return v_in[i].welded.z > 0.5; }

void main() {
  precise vec3 b = gl_TessCoord;
  precise vec3 base = INTERPOLATE(position);
  precise vec3 direction = normalize(INTERPOLATE(direction));
  precise float s = INTERPOLATE(welded.x);
  precise vec2 uv = INTERPOLATE(uv);
  bool on_seam = (b.x == 0.0 && seam(1) && seam(2)) || (b.y == 0.0 && seam(2) && seam(0)) ||
                 (b.z == 0.0 && seam(0) && seam(1)) || (b.x == 1.0 && seam(0)) || (b.y == 1.0 && seam(1)) ||
                 (b.z == 1.0 && seam(2));
  precise float offset;
  if (on_seam) {
    offset = INTERPOLATE(welded.y);
  } else {
    offset = displacement(uv, s, base);
  }
  vec4 world = u_model * vec4(base - direction * offset, 1.0);
  v_out.world_position = world.xyz;
  v_out.normal = mat3(u_normal_matrix) * INTERPOLATE(normal);
  v_out.tangent = vec4(mat3(u_model) * INTERPOLATE(tangent.xyz), v_in[0].tangent.w);
  v_out.uv = uv;
  v_out.curvature = (u_model * vec4(base, 1.0)).xyz;
  v_out.tile_scale = INTERPOLATE(tile_scale);
  v_out.model_uv = uv;
  v_out.curvature_rate = vec4(0.0);
  gl_Position = u_view_projection * world;
}
