// A shadow map for the directional light: an orthographic depth image of the scene seen from the
// light, fitted to the scene's bounds. Displaced surfaces (vdm, pom) cast with their displaced
// depth (their programs run in a depth-only variant) and receive at their displaced hit points,
// so shadows fall between objects as they would between real displaced geometry.
#pragma once

#include <mesotile/geometry/mesh.h>
#include <mesotile/render/uniforms.h>
#include <mesotile/scene/camera.h>

namespace mesotile::render {

class ShadowMap {
 public:
  explicit ShadowMap(int size = 2048);
  ~ShadowMap();
  ShadowMap(const ShadowMap&) = delete;
  ShadowMap& operator=(const ShadowMap&) = delete;

  // Binds the depth target, clears it, and returns the frame block of the light's view to draw
  // casters with (view_direction.w = 1: orthographic).
  FrameUniforms begin(const geometry::Bounds& scene_bounds, const scene::DirectionalLight& light);
  // Restores the framebuffer and viewport that were bound before begin().
  void end();
  // Sets the receiver fields of a camera's frame block and binds the map to MT_TEX_SHADOW.
  void apply(FrameUniforms& frame) const;

  int size() const { return size_; }
  const glm::mat4& light_view_projection() const { return light_view_projection_; }

 private:
  int size_;
  unsigned texture_ = 0, framebuffer_ = 0;
  glm::mat4 light_view_projection_{1.0f};
  float bias_ = 0.0f;
  int saved_framebuffer_ = 0;
  int saved_viewport_[4] = {0, 0, 0, 0};
};

}  // namespace mesotile::render
