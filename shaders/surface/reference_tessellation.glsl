// Mode `reference`: what its tessellation stages share (reference.vert, .tesc, .tese): the block
// Reference (mirrored by render::ReferenceUniforms, render/gpu_reference_mesh.h), the vertex
// record they pass along, and the height map.
#pragma once
#include "../common/frame.glsl"

layout(std140, binding = MT_UBO_REFERENCE) uniform Reference {
  mat4 u_ref_camera_view_projection;  // the camera whose pixels set the tessellation (also in the shadow pass)
  vec4 u_ref_camera_eye;    // xyz: eye (world), w: 1 if orthographic
  vec4 u_ref_camera_view;   // xyz: view direction (orthographic), w: pixels per metre (at unit distance if perspective)
  vec4 u_ref_tessellation;  // x: edge pixels, y: edge texels, z: most pieces per edge, w: height-map texels per tile (x)
  vec4 u_ref_flags;         // x: cull patches (colour pass), y: pixels of the displacement's prefilter (0: full resolution)
  vec4 u_ref_surface;       // x: depth (tile units), y: repeat (tiles per UV unit), z: tile aspect (height / width)
};

layout(binding = MT_TEX_HEIGHT) uniform sampler2D u_height_map;  // r: H in [0, 1], 1 = top

// The refined base's vertex (render::GpuReferenceMesh), in the mesh's own space: shading frame
// and UV per corner, displacement direction, welded s (metres per tile), welded offset (metres)
// and seam flag.
#define REFERENCE_VERTEX_MEMBERS \
  vec3 position;                 \
  vec3 normal;                   \
  vec4 tangent;                  \
  vec2 uv;                       \
  vec3 direction;                \
  float tile_scale;              \
  vec3 welded;

// The model matrix's scale (uniform scale assumed): mesh metres to world metres.
float model_scale() { return length(u_model[0].xyz); }

// Pixels per world metre at world point p, seen by the tessellation's camera.
float pixels_per_metre(vec3 p) {
  if (u_ref_camera_eye.w > 0.5) return u_ref_camera_view.w;
  return u_ref_camera_view.w / max(distance(p, u_ref_camera_eye.xyz), 1e-6);
}

// The displacement at tile UV `uv` of a base point `base` (mesh space) with s metres per tile:
// depth (1 - H) s metres, H read at the mip level whose texels are as wide as the prefilter's
// footprint where the point is seen (`filter pixels`; level 0, the full map, wherever that covers
// at most one texel).
float displacement(vec2 uv, float s, vec3 base) {
  float lod = 0.0;
  if (u_ref_flags.y > 0.0) {
    float metres_per_texel = s * model_scale() / u_ref_tessellation.w;
    float filter_metres = u_ref_flags.y / pixels_per_metre((u_model * vec4(base, 1.0)).xyz);
    lod = log2(max(filter_metres / max(metres_per_texel, 1e-12), 1.0));
  }
  vec2 tile = uv * u_ref_surface.y;
  float h = textureLod(u_height_map, vec2(tile.x, tile.y / u_ref_surface.z), lod).r;
  return u_ref_surface.x * (1.0 - h) * s;
}
