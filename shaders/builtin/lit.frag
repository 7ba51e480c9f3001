#version 450 core
// Blinn-Phong with an optional checkerboard albedo (the ground of the built-in scene).
#include "../common/frame.glsl"
#include "../common/lighting.glsl"

in vec3 v_world_position;
in vec3 v_normal;
in vec2 v_uv;

layout(location = 0) out vec4 o_color;  // linear; the capture encodes sRGB

void main() {
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_camera_position.xyz - v_world_position);
  vec3 albedo = u_albedo.rgb;
  if (u_shading.w > 0.0) {
    vec2 cell = floor(v_uv * u_shading.w);
    albedo *= mod(cell.x + cell.y, 2.0) < 0.5 ? 1.0 : 0.6;
  }
  o_color = vec4(blinn_phong(albedo, n, u_light_direction.xyz, v, u_light_color.rgb, u_shading.x, u_shading.y,
                             u_shading.z), 1.0);
}
