// Blinn-Phong shading (Blinn 1977), the model of the original VDM write-up.
#pragma once

// n, l, v: unit normal, direction to the light, direction to the eye.
vec3 blinn_phong(vec3 albedo, vec3 n, vec3 l, vec3 v, vec3 light_color, float ambient, float specular,
                 float shininess) {
  float n_dot_l = max(dot(n, l), 0.0);
  vec3 h = normalize(l + v);
  float spec = n_dot_l > 0.0 ? pow(max(dot(n, h), 0.0), shininess) : 0.0;
  return albedo * ambient + (albedo * n_dot_l + vec3(specular * spec)) * light_color;
}
