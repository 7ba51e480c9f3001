#version 450 core
// Vertex stage shared by every surface mode (normal, pom, vdm): world position, the tangent
// frame, UV (and the model's own UV), and for VDM the curvature tensor and tile scale (DESIGN 5).
#include "../common/frame.glsl"

layout(location = MT_ATTRIB_POSITION) in vec3 a_position;
layout(location = MT_ATTRIB_NORMAL) in vec3 a_normal;
layout(location = MT_ATTRIB_TANGENT) in vec4 a_tangent;
layout(location = MT_ATTRIB_UV) in vec2 a_uv;
layout(location = MT_ATTRIB_CURVATURE) in vec3 a_curvature;
layout(location = MT_ATTRIB_TILE_SCALE) in float a_tile_scale;
layout(location = MT_ATTRIB_MODEL_UV) in vec2 a_model_uv;  // the model's own TEXCOORD_0 (= a_uv unless the engine made the tile coordinates)
layout(location = MT_ATTRIB_CURVATURE_RATE) in vec4 a_curvature_rate;

out SurfaceVarying {
  vec3 world_position;
  vec3 normal;
  vec4 tangent;
  vec2 uv;
  vec3 curvature;
  float tile_scale;
  vec2 model_uv;
  vec4 curvature_rate;
} v_out;

void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_out.world_position = world.xyz;
  v_out.normal = mat3(u_normal_matrix) * a_normal;
  v_out.tangent = vec4(mat3(u_model) * a_tangent.xyz, a_tangent.w);
  v_out.uv = a_uv;
  v_out.curvature = a_curvature;
  v_out.tile_scale = a_tile_scale;
  v_out.model_uv = a_model_uv;
  v_out.curvature_rate = a_curvature_rate;
  gl_Position = u_view_projection * world;
}
