// The built-in scene: a smooth-shaded procedural sphere resting on a checkered ground plane,
// Blinn-Phong lit by one directional light. It needs no files besides shaders/, so the main job
// and the tests render something real on a fresh clone.
#pragma once

#include <mesotile/render/gpu_mesh.h>
#include <mesotile/render/shader_program.h>
#include <mesotile/render/uniforms.h>
#include <mesotile/scene/camera.h>

#include <memory>

namespace mesotile::render {

struct BuiltinSceneOptions {
  float sphere_radius = 1.0f;
  glm::vec3 sphere_center{0.0f, 1.0f, 0.0f};
  bool ground = true;
  float ground_size = 6.0f;
  glm::vec3 sphere_albedo{0.60f, 0.32f, 0.18f};  // linear
  glm::vec3 ground_albedo{0.55f, 0.55f, 0.52f};
  float ambient = 0.08f;
  float specular = 0.25f;
  float shininess = 48.0f;
  glm::vec3 clear_color{0.020f, 0.024f, 0.030f};  // linear background
};

class BuiltinScene {
 public:
  explicit BuiltinScene(const BuiltinSceneOptions& options = {});
  const geometry::Bounds& bounds() const { return bounds_; }
  const BuiltinSceneOptions& options() const { return options_; }
  ShaderProgram& program() { return program_; }
  // Clears and draws into the bound framebuffer of the given size.
  void draw(const scene::Camera& camera, const scene::DirectionalLight& light, int width, int height) const;

 private:
  BuiltinSceneOptions options_;
  ShaderProgram program_;
  GpuMesh sphere_;
  std::unique_ptr<GpuMesh> ground_;
  UniformBuffer frame_ubo_;
  UniformBuffer object_ubo_;
  geometry::Bounds bounds_;
};

// The camera the capture uses by default for the built-in scene.
scene::Camera builtin_default_camera(const geometry::Bounds& bounds);

}  // namespace mesotile::render
