// C++ mirrors of the uniform blocks in shaders/ (frame.glsl, surface_common.glsl, tile_view.glsl).
// std140: every member is a vec4, a mat4 or an array of vec4, so the C++ layout equals the GLSL
// one; the static_asserts keep them from drifting, and GL tests compare the sizes with
// GL_UNIFORM_BLOCK_DATA_SIZE.
#pragma once

#include <common/bindings.h>
#include <glm/glm.hpp>

#include <cstddef>

namespace mesotile::render {

struct FrameUniforms {  // std140, block "Frame", binding MT_UBO_FRAME
  glm::mat4 view;
  glm::mat4 projection;
  glm::mat4 view_projection;
  glm::vec4 camera_position;
  glm::vec4 light_direction;
  glm::vec4 light_color;
  glm::vec4 viewport;
  glm::mat4 light_view_projection;
  glm::vec4 view_direction;  // xyz, w = 1 for an orthographic projection
  glm::vec4 shadow;          // on, depth bias, 1 / size
};
static_assert(sizeof(FrameUniforms) == 352, "FrameUniforms must match the std140 block Frame");

struct ObjectUniforms {  // std140, block "Object", binding MT_UBO_OBJECT
  glm::mat4 model;
  glm::mat4 normal_matrix;
  glm::vec4 albedo;
  glm::vec4 shading;  // ambient, specular, shininess, checker squares per UV unit
};
static_assert(sizeof(ObjectUniforms) == 160, "ObjectUniforms must match the std140 block Object");

struct SurfaceUniforms {  // std140, block "Surface", binding MT_UBO_SURFACE (shaders/surface/surface_common.glsl)
  glm::vec4 geometry;  // depth (tile units), repeat (tiles per UV unit), tile aspect (height / width), POM steps
  glm::vec4 shading;   // ambient, specular, shininess, model (0 Blinn-Phong, 1 metallic-roughness)
  glm::vec4 pbr;       // metallic, roughness, normal-map scale, self-shadows (0 off, 1 hard, 2 soft)
  glm::vec4 albedo;    // rgb factor
  glm::vec4 debug;     // debug view (DebugView: 0 shaded, 1 raw hit tile coordinates and depth, 6 tile view), shadow bias (tile units), vdm refine steps, pom bisection steps
  // Zero reproduces a material without maps exactly (docs/MATERIALS.md):
  glm::vec4 maps;      // channel + 1 (0: no map) of occlusion, roughness, metallic; occlusion strength
  glm::vec4 model;     // 1 where from the model's own UVs: albedo, normal map (model's, under the tiled one), ORM; 1: normal map green down (DirectX)
};
static_assert(sizeof(SurfaceUniforms) == 112, "SurfaceUniforms must match the std140 block Surface");

// The cones the tile view marks (shaders/surface/tile_view.glsl): an array of vec4 has a stride
// of 16 bytes in std140, so a glm::vec4 array matches it member for member.
struct ConeUniforms {  // std140, block "Cones", binding MT_UBO_CONES
  glm::vec4 count;                    // x: cones in use, at most MT_MAX_CONES
  glm::vec4 positions[MT_MAX_CONES];  // xyz: world position
};
static_assert(sizeof(ConeUniforms) == 16 + 16 * MT_MAX_CONES, "ConeUniforms must match the std140 block Cones");

}  // namespace mesotile::render

namespace mesotile::scene {
struct Camera;
struct DirectionalLight;
}  // namespace mesotile::scene

namespace mesotile::render {

// The frame block for a camera, a light and a viewport of width x height pixels.
FrameUniforms make_frame_uniforms(const scene::Camera& camera, const scene::DirectionalLight& light, int width, int height);

// A uniform buffer holding one T, bound to a fixed binding point.
class UniformBuffer {
 public:
  UniformBuffer(std::size_t size, unsigned binding);
  ~UniformBuffer();
  UniformBuffer(const UniformBuffer&) = delete;
  UniformBuffer& operator=(const UniformBuffer&) = delete;
  void update(const void* data, std::size_t size) const;  // uploads and binds
  template <typename T> void update(const T& value) const { update(&value, sizeof(T)); }

 private:
  unsigned buffer_ = 0;
  unsigned binding_ = 0;
  std::size_t size_ = 0;
};

}  // namespace mesotile::render
