#include <mesotile/core/error.h>
#include <mesotile/scene/camera.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>

namespace mesotile::scene {

glm::vec3 direction_from_angles(float azimuth_degrees, float elevation_degrees) {
  const float az = glm::radians(azimuth_degrees), el = glm::radians(elevation_degrees);
  return {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
}

glm::mat4 Camera::view() const { return glm::lookAt(eye, target, up); }

glm::mat4 Camera::projection(float aspect) const {
  return glm::perspective(glm::radians(fov_y_degrees), aspect, near_plane, far_plane);
}

Camera orbit_camera(const geometry::Bounds& bounds, float azimuth_degrees, float elevation_degrees, float distance) {
  MESOTILE_ASSERT(!bounds.empty(), "orbit camera around empty bounds");
  Camera camera;
  camera.target = bounds.center();
  camera.eye = camera.target + distance * direction_from_angles(azimuth_degrees, elevation_degrees);
  // Straight up or down: pick another up vector so that lookAt stays defined.
  if (std::abs(elevation_degrees) > 89.9f) camera.up = {0, 0, elevation_degrees > 0 ? -1.0f : 1.0f};
  const float radius = std::max(bounds.radius(), 1e-3f);
  camera.far_plane = distance + radius * 1.05f;
  camera.near_plane = std::max(distance - radius * 1.05f, camera.far_plane * 1e-4f);
  return camera;
}

}  // namespace mesotile::scene
