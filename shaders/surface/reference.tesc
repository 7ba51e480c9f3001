#version 450 core
// Mode `reference`, tessellation control: how finely each refined triangle is split. An edge is
// cut into pieces of at most `edge pixels` (its world length seen at its midpoint's distance, so
// an edge seen end-on at a silhouette is split as finely as one seen across) or of `edge texels`
// height-map texels, whichever pieces are longer, and at most `most pieces`. Every quantity is
// symmetric in the edge's two ends, so both triangles sharing an edge split it alike (no cracks).
// In the colour pass, patches off screen or facing away are dropped; the shadow pass keeps all
// and splits them for the same camera, so it casts with exactly the triangles the camera sees.
#include "reference_tessellation.glsl"

layout(vertices = 3) out;

in ReferenceVertex { REFERENCE_VERTEX_MEMBERS } v_in[];
out ReferenceVertex { REFERENCE_VERTEX_MEMBERS } v_out[];

vec3 world_of(vec3 p) { return (u_model * vec4(p, 1.0)).xyz; }

// The edge's displaced length: the polyline through 5 displaced points (its ends and quarters).
// Steep mesostructure (a brick's bevel) makes a displaced edge much longer than the base edge,
// and its pieces must be short on the displaced surface. Written symmetric in a and b: the
// points are products summed (commutative), the segments summed in mirrored pairs.
float displaced_length(int a, int b) {
  bool linear = v_in[a].welded.z > 0.5 && v_in[b].welded.z > 0.5;  // a seam edge: the welded offsets
  vec3 p[5];
  for (int i = 0; i < 5; ++i) {
    float wb = float(i) * 0.25, wa = 1.0 - wb;
    vec3 base = v_in[a].position * wa + v_in[b].position * wb;
    vec3 direction = normalize(v_in[a].direction * wa + v_in[b].direction * wb);
    float s = v_in[a].welded.x * wa + v_in[b].welded.x * wb;
    float offset = linear ? v_in[a].welded.y * wa + v_in[b].welded.y * wb
                          : displacement(v_in[a].uv * wa + v_in[b].uv * wb, s, base);
    p[i] = world_of(base - direction * offset);
  }
  return (distance(p[0], p[1]) + distance(p[3], p[4])) + (distance(p[1], p[2]) + distance(p[2], p[3]));
}

float edge_pieces(int a, int b) {
  vec3 pa = world_of(v_in[a].position), pb = world_of(v_in[b].position);
  float len = distance(pa, pb);
  float pixels = displaced_length(a, b) * pixels_per_metre((pa + pb) * 0.5);
  float metres_per_tile = (v_in[a].welded.x + v_in[b].welded.x) * 0.5 * model_scale();
  float texels = len / max(metres_per_tile, 1e-12) * u_ref_tessellation.w;
  float pieces = min(pixels / u_ref_tessellation.x, texels / u_ref_tessellation.y);
  return clamp(pieces, 1.0, u_ref_tessellation.z);
}

// True when the patch cannot show: its corners and their deepest displaced points all outside
// one clip plane, or every corner facing away by more than 30 degrees (a displaced point can be
// seen through the grooves of the surface in front of it only near the outline).
bool culled() {
  vec4 clip[6];
  float facing = -1.0;
  for (int i = 0; i < 3; ++i) {
    vec3 p = world_of(v_in[i].position);
    vec3 n = normalize(mat3(u_normal_matrix) * v_in[i].direction);
    vec3 deepest = world_of(v_in[i].position - v_in[i].direction * u_ref_surface.x * v_in[i].welded.x);
    clip[i] = u_ref_camera_view_projection * vec4(p, 1.0);
    clip[i + 3] = u_ref_camera_view_projection * vec4(deepest, 1.0);
    vec3 to_eye = u_ref_camera_eye.w > 0.5 ? -u_ref_camera_view.xyz : normalize(u_ref_camera_eye.xyz - p);
    facing = max(facing, dot(n, to_eye));
  }
  if (facing < -0.5) return true;
  const float margin = 1.05;  // the interpolated normal bends the displaced patch a little beyond its corners' hull
  for (int axis = 0; axis < 3; ++axis) {
    bool below = true, above = true;
    for (int i = 0; i < 6; ++i) {
      below = below && clip[i][axis] < -margin * clip[i].w;
      above = above && clip[i][axis] > margin * clip[i].w;
    }
    if (below || above) return true;
  }
  return false;
}

void main() {
  v_out[gl_InvocationID].position = v_in[gl_InvocationID].position;
  v_out[gl_InvocationID].normal = v_in[gl_InvocationID].normal;
  v_out[gl_InvocationID].tangent = v_in[gl_InvocationID].tangent;
  v_out[gl_InvocationID].uv = v_in[gl_InvocationID].uv;
  v_out[gl_InvocationID].direction = v_in[gl_InvocationID].direction;
  v_out[gl_InvocationID].tile_scale = v_in[gl_InvocationID].tile_scale;
  v_out[gl_InvocationID].welded = v_in[gl_InvocationID].welded;
  if (gl_InvocationID != 0) return;
  if (u_ref_flags.x > 0.5 && culled()) {
    gl_TessLevelOuter[0] = gl_TessLevelOuter[1] = gl_TessLevelOuter[2] = 0.0;
    gl_TessLevelInner[0] = 0.0;
    return;
  }
  // GL: outer level i is the edge opposite corner i.
  float e0 = edge_pieces(1, 2), e1 = edge_pieces(2, 0), e2 = edge_pieces(0, 1);
  gl_TessLevelOuter[0] = e0;
  gl_TessLevelOuter[1] = e1;
  gl_TessLevelOuter[2] = e2;
  gl_TessLevelInner[0] = max(e0, max(e1, e2));
}
