// What the player controls, shared by the main loop, the input handling and the panel.
#pragma once

#include "cameras.h"

#include <mesotile/render/scene_renderer.h>

#include <deque>
#include <string>

namespace mesotile::game {

enum class CameraKind { Walk, Orbit };

struct GameState {
  render::RenderMode mode;
  std::string mode_name = "vdm";
  CameraKind camera_kind = CameraKind::Walk;
  WalkCamera walk;
  OrbitCamera orbit;
  int picked_object = -1;   // the orbit's object, -1: the scene centre
  float light_azimuth = 45.0f, light_elevation = 45.0f;
  float render_scale = 1.0f;  // offscreen resolution / window resolution
  int msaa = 1;
  bool shadows = true;        // the shadow map (objects shadowing each other)
  bool show_panel = true;
  bool quit = false;
  bool screenshot_requested = false;
  std::string load_request;   // a scene or glTF to load next frame (panel list, drag and drop)
  std::string gltf_material;  // the material a dropped glTF gets
  // The last frame's camera and size (the panel says when an object's tiles are too small to show).
  scene::Camera frame_camera;
  int frame_width = 0, frame_height = 0;

  // Frame times (ms), most recent last.
  std::deque<float> frame_ms;
  void add_frame_time(float ms) {
    frame_ms.push_back(ms);
    while (frame_ms.size() > 120) frame_ms.pop_front();
  }

  // Log lines for the panel (errors first-class: they carry FILE:LINE).
  struct LogLine {
    int level = 0;
    std::string text;
  };
  std::deque<LogLine> log;

  scene::DirectionalLight light() const {
    scene::DirectionalLight l;
    l.direction = scene::direction_from_angles(light_azimuth, light_elevation);
    return l;
  }
};

}  // namespace mesotile::game
