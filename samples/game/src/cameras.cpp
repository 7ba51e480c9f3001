#include "cameras.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace mesotile::game {
namespace {

// Möller-Trumbore; the distance along `d`, or a negative number for no hit.
float ray_triangle(const glm::vec3& o, const glm::vec3& d, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const glm::vec3 e1 = b - a, e2 = c - a;
  const glm::vec3 p = glm::cross(d, e2);
  const float det = glm::dot(e1, p);
  if (std::abs(det) < 1e-12f) return -1.0f;
  const float inv = 1.0f / det;
  const glm::vec3 s = o - a;
  const float u = glm::dot(s, p) * inv;
  if (u < 0.0f || u > 1.0f) return -1.0f;
  const glm::vec3 q = glm::cross(s, e1);
  const float v = glm::dot(d, q) * inv;
  if (v < 0.0f || u + v > 1.0f) return -1.0f;
  return glm::dot(e2, q) * inv;
}

bool ray_box(const glm::vec3& o, const glm::vec3& d, const geometry::Bounds& b, float max_distance) {
  float t0 = 0.0f, t1 = max_distance;
  for (int k = 0; k < 3; ++k) {
    const float inv = 1.0f / d[k];
    float a = (b.min[k] - o[k]) * inv, c = (b.max[k] - o[k]) * inv;
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
    if (t0 > t1) return false;
  }
  return true;
}

constexpr float step_height = 0.35f;  // what the walker climbs (a kerb, not a pedestal)
constexpr float body_radius = 0.3f;

}  // namespace

SceneQuery::SceneQuery(const render::SceneRenderer& renderer) : renderer_(renderer) {
  for (std::size_t i = 0; i < renderer.object_count(); ++i) {
    const auto& o = renderer.object(i);
    geometry::Bounds b;
    for (const auto& p : o.mesh.positions) b.extend(glm::vec3(o.model * glm::vec4(p, 1.0f)));
    bounds_.push_back(b);
  }
}

std::optional<SceneQuery::Hit> SceneQuery::cast(const glm::vec3& origin, const glm::vec3& direction, float max_distance) const {
  std::optional<Hit> best;
  for (std::size_t i = 0; i < renderer_.object_count(); ++i) {
    if (bounds_[i].empty() || !ray_box(origin, direction, bounds_[i], best ? best->distance : max_distance)) continue;
    const auto& o = renderer_.object(i);
    const bool identity = o.model == glm::mat4(1.0f);
    const auto& p = o.mesh.positions;
    const auto& idx = o.mesh.indices;
    for (std::size_t f = 0; f + 2 < idx.size(); f += 3) {
      glm::vec3 a = p[idx[f]], b = p[idx[f + 1]], c = p[idx[f + 2]];
      if (!identity) {
        a = glm::vec3(o.model * glm::vec4(a, 1.0f));
        b = glm::vec3(o.model * glm::vec4(b, 1.0f));
        c = glm::vec3(o.model * glm::vec4(c, 1.0f));
      }
      const float t = ray_triangle(origin, direction, a, b, c);
      if (t >= 0.0f && t <= max_distance && (!best || t < best->distance)) best = Hit{t, i, origin + t * direction};
    }
  }
  return best;
}

void fit_clip_planes(scene::Camera& camera, const geometry::Bounds& b) {
  if (b.empty()) return;
  const float radius = b.radius();
  const float to_centre = glm::length(b.center() - camera.eye);
  camera.far_plane = std::max(1.0f, to_centre + radius * 1.05f);
  camera.near_plane = std::clamp(camera.far_plane / 2000.0f, 0.01f, 0.1f);
}

scene::Camera WalkCamera::camera(const geometry::Bounds& scene_bounds) const {
  scene::Camera c;
  c.eye = feet + glm::vec3(0, eye_height, 0);
  c.target = c.eye + scene::direction_from_angles(yaw, pitch);
  c.fov_y_degrees = fov_y_degrees;
  fit_clip_planes(c, scene_bounds);
  return c;
}

void WalkCamera::look(float yaw_delta, float pitch_delta) {
  yaw = std::fmod(yaw + yaw_delta + 360.0f, 360.0f);
  pitch = std::clamp(pitch + pitch_delta, -85.0f, 85.0f);
}

void WalkCamera::walk(float forward, float right, const SceneQuery& query) {
  const glm::vec3 ahead = scene::direction_from_angles(yaw, 0.0f);
  const glm::vec3 side = glm::normalize(glm::cross(ahead, glm::vec3(0, 1, 0)));
  const glm::vec3 move = forward * ahead + right * side;
  const float length = glm::length(move);
  if (length < 1e-6f) return;
  const glm::vec3 dir = move / length;
  // A wall or a pedestal at knee height stops the walker a body radius short of it.
  const glm::vec3 knee = feet + glm::vec3(0, step_height + 0.05f, 0);
  float allowed = length;
  if (auto hit = query.cast(knee, dir, length + body_radius)) allowed = std::max(0.0f, hit->distance - body_radius);
  const glm::vec3 next = feet + dir * allowed;
  // Ground below the next position, within a step up or a drop of a metre; none: stay.
  const glm::vec3 probe = next + glm::vec3(0, step_height, 0);
  if (auto ground = query.cast(probe, glm::vec3(0, -1, 0), step_height + 1.0f)) feet = ground->point;
}

void WalkCamera::settle(const SceneQuery& query) {
  const glm::vec3 probe = feet + glm::vec3(0, eye_height, 0);
  if (auto ground = query.cast(probe, glm::vec3(0, -1, 0), 100.0f)) feet = ground->point;
}

WalkCamera WalkCamera::looking(const scene::Camera& camera, float eye_height) {
  WalkCamera w;
  w.eye_height = eye_height;
  w.feet = camera.eye - glm::vec3(0, eye_height, 0);
  const glm::vec3 d = glm::normalize(camera.target - camera.eye);
  w.yaw = glm::degrees(std::atan2(d.x, d.z));
  w.pitch = glm::degrees(std::asin(std::clamp(d.y, -1.0f, 1.0f)));
  w.fov_y_degrees = camera.fov_y_degrees;
  return w;
}

scene::Camera OrbitCamera::camera(const geometry::Bounds& scene_bounds) const {
  scene::Camera c;
  c.target = target;
  c.eye = target + distance * scene::direction_from_angles(azimuth, elevation);
  c.fov_y_degrees = fov_y_degrees;
  fit_clip_planes(c, scene_bounds);
  return c;
}

OrbitCamera OrbitCamera::around(const geometry::Bounds& bounds, float azimuth, float elevation) {
  OrbitCamera o;
  o.target = bounds.center();
  o.azimuth = azimuth;
  o.elevation = elevation;
  // Fits the bounding sphere in the 45 degree field of view, with a margin.
  o.distance = std::max(0.5f, 1.3f * bounds.radius() / std::sin(glm::radians(22.5f)));
  return o;
}

std::optional<CameraPath> parse_camera_path(std::string_view name) {
  if (name == "none") return CameraPath::None;
  if (name == "tour") return CameraPath::Tour;
  if (name == "turntable") return CameraPath::Turntable;
  return std::nullopt;
}

scene::Camera camera_on_path(CameraPath path, float t, const scene::Camera& start, const geometry::Bounds& bounds) {
  switch (path) {
    case CameraPath::None:
      return start;
    case CameraPath::Tour: {
      WalkCamera w = WalkCamera::looking(start, 0.0f);
      const glm::vec3 ahead = scene::direction_from_angles(w.yaw, 0.0f);
      w.feet += 3.0f * t * ahead;
      w.yaw += -10.0f + 20.0f * t;
      scene::Camera c = w.camera(bounds);
      c.fov_y_degrees = start.fov_y_degrees;
      return c;
    }
    case CameraPath::Turntable: {
      // A full circle around the start camera's target, at its distance and elevation.
      const glm::vec3 offset = start.eye - start.target;
      const float distance = glm::length(offset);
      scene::Camera c = start;
      if (distance <= 0.0f) return c;
      const float azimuth = glm::degrees(std::atan2(offset.x, offset.z)) + 360.0f * t;
      const float elevation = glm::degrees(std::asin(std::clamp(offset.y / distance, -1.0f, 1.0f)));
      c.eye = start.target + distance * scene::direction_from_angles(azimuth, elevation);
      fit_clip_planes(c, bounds);
      return c;
    }
  }
  return start;
}

}  // namespace mesotile::game
