#version 450 core
// Smooth-shaded geometry of the built-in scene.
#include "../common/frame.glsl"

layout(location = MT_ATTRIB_POSITION) in vec3 a_position;
layout(location = MT_ATTRIB_NORMAL) in vec3 a_normal;
layout(location = MT_ATTRIB_UV) in vec2 a_uv;

out vec3 v_world_position;
out vec3 v_normal;
out vec2 v_uv;

void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world_position = world.xyz;
  v_normal = mat3(u_normal_matrix) * a_normal;
  v_uv = a_uv;
  gl_Position = u_view_projection * world;
}
