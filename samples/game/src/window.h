// The game's window side: GLFW input (keys, mouse, scroll, dropped files) and Dear ImGui
// (Debian's libimgui-dev: GLFW + OpenGL 3 backends). ImGui installs its GLFW callbacks after
// ours and chains to them, so both see every event.
#pragma once

#include <mesotile/render/context.h>

#include <glm/glm.hpp>

#include <string>
#include <vector>

struct GLFWwindow;

namespace mesotile::game {

class Window {
 public:
  explicit Window(render::GLContext& context);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  void begin_ui();  // ImGui::NewFrame
  void end_ui();    // ImGui::Render and draw it over the frame

  bool key_down(int key) const;
  bool mouse_down(int button) const;
  glm::vec2 cursor() const;                      // window coordinates, top left origin
  glm::vec2 window_size() const;                 // in the same units as cursor()
  bool ui_wants_mouse() const;
  bool ui_wants_keyboard() const;
  // Events since the last call.
  std::vector<int> take_key_presses();
  std::vector<std::string> take_dropped_paths();
  float take_scroll();
  // Mouse-look capture: hides the cursor and reports unbounded motion.
  void capture_cursor(bool on);

 private:
  GLFWwindow* window_;
};

}  // namespace mesotile::game
