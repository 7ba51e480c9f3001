#version 450 core
// Mode `reference`, vertex stage: hands the refined base's vertices (render::GpuReferenceMesh) to
// the tessellation stages unchanged.
#include "reference_tessellation.glsl"

layout(location = MT_ATTRIB_POSITION) in vec3 a_position;
layout(location = MT_ATTRIB_NORMAL) in vec3 a_normal;
layout(location = MT_ATTRIB_TANGENT) in vec4 a_tangent;
layout(location = MT_ATTRIB_UV) in vec2 a_uv;
layout(location = MT_ATTRIB_CURVATURE) in vec3 a_direction;  // the reference keeps its displacement direction here
layout(location = MT_ATTRIB_TILE_SCALE) in float a_tile_scale;
layout(location = MT_ATTRIB_REFERENCE) in vec3 a_welded;

out ReferenceVertex { REFERENCE_VERTEX_MEMBERS } v_out;

void main() {
  v_out.position = a_position;
  v_out.normal = a_normal;
  v_out.tangent = a_tangent;
  v_out.uv = a_uv;
  v_out.direction = a_direction;
  v_out.tile_scale = a_tile_scale;
  v_out.welded = a_welded;
}
