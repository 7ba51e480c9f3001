// One headless GL context for every test of a GL test binary.
#pragma once

#include <mesotile/core/log.h>
#include <mesotile/geometry/mesh.h>
#include <mesotile/render/context.h>
#include <mesotile/scene/camera.h>

#include <gtest/gtest.h>

namespace mesotile::test {

class GLTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!context()) context() = render::GLContext::create({.kind = render::ContextKind::Headless});
    context()->make_current();
  }
  static std::unique_ptr<render::GLContext>& context() {
    static std::unique_ptr<render::GLContext> instance;
    return instance;
  }
};

// A plane y = 0 of size x size metres, UV (x + h, z + h): one UV unit per metre. In glTF's
// convention B = cross(N, T) = -Z points against dP/dv = +Z (toward the image top), w = +1.
inline geometry::TriangleMesh test_plane(float size) {
  geometry::TriangleMesh mesh;
  const float h = 0.5f * size;
  mesh.positions = {{-h, 0, -h}, {-h, 0, h}, {h, 0, h}, {h, 0, -h}};
  mesh.normals.assign(4, {0, 1, 0});
  mesh.tangents.assign(4, {1, 0, 0, 1});
  mesh.uvs = {{0, 0}, {0, size}, {size, size}, {size, 0}};
  mesh.indices = {0, 1, 2, 0, 2, 3};
  return mesh;
}

// Unit ray from the camera through the centre of pixel (px, py) (top row 0) of a w x h image.
inline glm::vec3 pixel_ray(const scene::Camera& camera, int px, int py, int w, int h) {
  const glm::vec2 ndc{(px + 0.5f) / w * 2.0f - 1.0f, 1.0f - (py + 0.5f) / h * 2.0f};
  const glm::mat4 inverse = glm::inverse(camera.projection(float(w) / h) * camera.view());
  const glm::vec4 far = inverse * glm::vec4(ndc, 1.0f, 1.0f);
  return glm::normalize(glm::vec3(far) / far.w - camera.eye);
}

}  // namespace mesotile::test
