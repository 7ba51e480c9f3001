#version 450 core
// Shows the game's linear offscreen frame on the window: the sRGB transfer function of
// IEC 61966-2-1, the same one render::png_values applies to screenshots and captures, so what
// the window shows is what F12 writes.
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;
layout(binding = 0) uniform sampler2D u_frame;

vec3 linear_to_srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

void main() {
  out_color = vec4(linear_to_srgb(texture(u_frame, v_uv).rgb), 1.0);
}
