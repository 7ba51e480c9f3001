// The game's cameras: first-person walking on the scene's ground, an orbit around a picked
// object, and the scripted paths of unattended runs. Angles follow DESIGN 10: azimuth turns from
// +Z toward +X about +Y, elevation lifts toward +Y; metres, Y up.
#pragma once

#include <mesotile/render/scene_renderer.h>
#include <mesotile/scene/camera.h>

#include <optional>
#include <vector>

namespace mesotile::game {

// Rays against the scene's triangles, for standing on the ground, bumping into walls and picking.
// Brute force inside each object's bounding box (the gallery is ~150k triangles; a ray costs well
// under a millisecond).
class SceneQuery {
 public:
  explicit SceneQuery(const render::SceneRenderer& renderer);
  struct Hit {
    float distance = 0;
    std::size_t object = 0;
    glm::vec3 point{0};
  };
  std::optional<Hit> cast(const glm::vec3& origin, const glm::vec3& direction, float max_distance = 1e30f) const;
  const geometry::Bounds& object_bounds(std::size_t object) const { return bounds_[object]; }

 private:
  const render::SceneRenderer& renderer_;
  std::vector<geometry::Bounds> bounds_;
};

// First person: feet on the ground, eyes `eye_height` above them, yaw/pitch mouse look.
struct WalkCamera {
  glm::vec3 feet{0, 0, 4};
  float yaw = 180.0f;   // degrees, the azimuth the viewer looks toward (180: toward -Z)
  float pitch = -5.0f;  // degrees
  float eye_height = 1.6f;
  float fov_y_degrees = 60.0f;

  scene::Camera camera(const geometry::Bounds& scene_bounds) const;
  // Mouse look (degrees).
  void look(float yaw_delta, float pitch_delta);
  // Walks `forward` and `right` metres (in the ground plane), climbing at most a step, never off
  // the ground or through a wall.
  void walk(float forward, float right, const SceneQuery& query);
  // Puts the feet on the ground below (or above, within reach) the current position.
  void settle(const SceneQuery& query);
  // Walking from a camera's eye toward its target.
  static WalkCamera looking(const scene::Camera& camera, float eye_height = 1.6f);
};

// Orbit around a target (a picked object's centre).
struct OrbitCamera {
  glm::vec3 target{0};
  float azimuth = 30.0f, elevation = 20.0f, distance = 4.0f;
  float fov_y_degrees = 45.0f;
  scene::Camera camera(const geometry::Bounds& scene_bounds) const;
  static OrbitCamera around(const geometry::Bounds& bounds, float azimuth = 30.0f, float elevation = 20.0f);
};

// Near and far planes that hold the scene seen from `eye`.
void fit_clip_planes(scene::Camera& camera, const geometry::Bounds& scene_bounds);

// Scripted camera paths for unattended runs (--path): deterministic functions of t in [0, 1].
enum class CameraPath { None, Tour, Turntable };
std::optional<CameraPath> parse_camera_path(std::string_view name);
// Tour: from `start`, walk 3 m forward while the gaze sweeps 20 degrees left to right. Turntable:
// a full circle around `start`'s target at its distance and elevation.
scene::Camera camera_on_path(CameraPath path, float t, const scene::Camera& start, const geometry::Bounds& scene_bounds);

}  // namespace mesotile::game
