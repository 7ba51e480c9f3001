// Cameras and lights, with the capture conventions of ../shared/docs/DESIGN.md section 10.
#pragma once

#include <mesotile/geometry/mesh.h>

#include <glm/glm.hpp>

namespace mesotile::scene {

// Unit vector for (azimuth, elevation) in degrees: azimuth turns from +Z toward +X about +Y,
// elevation lifts from the XZ plane toward +Y.
glm::vec3 direction_from_angles(float azimuth_degrees, float elevation_degrees);

struct Camera {
  glm::vec3 eye{0, 0, 5};
  glm::vec3 target{0, 0, 0};
  glm::vec3 up{0, 1, 0};
  float fov_y_degrees = 45.0f;
  float near_plane = 0.1f;
  float far_plane = 100.0f;

  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;
};

// The --orbit camera: looks at the centre of `bounds` from `distance` along the (azimuth,
// elevation) direction, 45 degree vertical field of view, near and far fitted to the bounds.
Camera orbit_camera(const geometry::Bounds& bounds, float azimuth_degrees, float elevation_degrees, float distance);

// A directional light arriving from `direction` (unit, pointing from the surface toward the light).
struct DirectionalLight {
  glm::vec3 direction = direction_from_angles(45.0f, 45.0f);
  glm::vec3 color{1.0f};
  float intensity = 1.0f;
};

}  // namespace mesotile::scene
