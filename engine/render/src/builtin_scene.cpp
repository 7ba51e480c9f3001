#include <mesotile/geometry/procedural.h>
#include <mesotile/render/builtin_scene.h>

#include <common/bindings.h>
#include <epoxy/gl.h>

#include <glm/gtc/matrix_transform.hpp>

namespace mesotile::render {
namespace {
geometry::TriangleMesh sphere_mesh(const BuiltinSceneOptions& options) {
  auto mesh = geometry::make_uv_sphere(options.sphere_radius, 96, 48);
  mesh.transform(glm::translate(glm::mat4(1.0f), options.sphere_center));
  return mesh;
}
}  // namespace

BuiltinScene::BuiltinScene(const BuiltinSceneOptions& options)
    : options_(options),
      program_({"builtin/lit", {{ShaderStage::Vertex, "builtin/lit.vert"}, {ShaderStage::Fragment, "builtin/lit.frag"}}, {}}),
      sphere_(sphere_mesh(options)),
      frame_ubo_(sizeof(FrameUniforms), MT_UBO_FRAME),
      object_ubo_(sizeof(ObjectUniforms), MT_UBO_OBJECT) {
  bounds_ = sphere_.bounds();
  if (options.ground) {
    ground_ = std::make_unique<GpuMesh>(geometry::make_ground_plane(options.ground_size));
    bounds_.extend(ground_->bounds());
  }
}

void BuiltinScene::draw(const scene::Camera& camera, const scene::DirectionalLight& light, int width, int height) const {
  const FrameUniforms frame = make_frame_uniforms(camera, light, width, height);
  frame_ubo_.update(frame);

  glClearColor(options_.clear_color.r, options_.clear_color.g, options_.clear_color.b, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  program_.use();

  ObjectUniforms object{};
  object.model = glm::mat4(1.0f);  // meshes are built in world space
  object.normal_matrix = glm::mat4(1.0f);
  object.albedo = glm::vec4(options_.sphere_albedo, 1.0f);
  object.shading = {options_.ambient, options_.specular, options_.shininess, 0.0f};
  object_ubo_.update(object);
  sphere_.draw();
  if (ground_) {
    object.albedo = glm::vec4(options_.ground_albedo, 1.0f);
    object.shading = {options_.ambient, 0.05f, 16.0f, 1.0f};  // one checker square per metre
    object_ubo_.update(object);
    ground_->draw();
  }
}

scene::Camera builtin_default_camera(const geometry::Bounds& bounds) {
  return scene::orbit_camera(bounds, 30.0f, 25.0f, 1.9f * bounds.radius());
}

}  // namespace mesotile::render
