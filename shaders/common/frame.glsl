// Per-frame uniforms. std140; mirrored by mesotile::render::FrameUniforms (frame_uniforms.h),
// whose size is checked with static_assert there and against GL_UNIFORM_BLOCK_DATA_SIZE in tests.
#pragma once
#include "bindings.h"

layout(std140, binding = MT_UBO_FRAME) uniform Frame {
  mat4 u_view;
  mat4 u_projection;
  mat4 u_view_projection;
  vec4 u_camera_position;  // xyz: world-space eye
  vec4 u_light_direction;  // xyz: unit, from the surface toward the light
  vec4 u_light_color;      // rgb: colour times intensity
  vec4 u_viewport;         // width, height, 1/width, 1/height
  mat4 u_light_view_projection;  // world -> the shadow map's clip space
  vec4 u_view_direction;   // xyz: the view direction of an orthographic projection; w: 1 if orthographic
  vec4 u_shadow;           // x: shadow map on, y: depth bias (light clip units), z: 1 / shadow map size
};

// Unit direction of the ray from the eye through world point p.
vec3 view_ray(vec3 p) {
  return u_view_direction.w > 0.5 ? u_view_direction.xyz : normalize(p - u_camera_position.xyz);
}

layout(std140, binding = MT_UBO_OBJECT) uniform Object {
  mat4 u_model;
  mat4 u_normal_matrix;    // inverse transpose of the model matrix's 3x3 part, in a mat4
  vec4 u_albedo;           // linear rgb, a unused
  vec4 u_shading;          // x: ambient, y: specular, z: shininess, w: checker squares per UV unit (0: none)
};
