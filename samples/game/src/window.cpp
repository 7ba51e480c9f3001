#include "window.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <utility>

namespace mesotile::game {
namespace {

// GLFW calls back on the main thread during glfwPollEvents; one window per process.
struct Events {
  std::vector<int> keys;
  std::vector<std::string> dropped;
  float scroll = 0;
} events;

void on_key(GLFWwindow*, int key, int, int action, int) {
  if (action == GLFW_PRESS) events.keys.push_back(key);
}
void on_drop(GLFWwindow*, int count, const char** paths) {
  for (int i = 0; i < count; ++i) events.dropped.emplace_back(paths[i]);
}
void on_scroll(GLFWwindow*, double, double y) { events.scroll += float(y); }

}  // namespace

Window::Window(render::GLContext& context) : window_(static_cast<GLFWwindow*>(context.native_window())) {
  glfwSetKeyCallback(window_, on_key);
  glfwSetDropCallback(window_, on_drop);
  glfwSetScrollCallback(window_, on_scroll);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini written into the working folder
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 450 core");
}

Window::~Window() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

void Window::begin_ui() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void Window::end_ui() {
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

bool Window::key_down(int key) const { return glfwGetKey(window_, key) == GLFW_PRESS; }
bool Window::mouse_down(int button) const { return glfwGetMouseButton(window_, button) == GLFW_PRESS; }

glm::vec2 Window::cursor() const {
  double x = 0, y = 0;
  glfwGetCursorPos(window_, &x, &y);
  return {float(x), float(y)};
}

glm::vec2 Window::window_size() const {
  int w = 0, h = 0;
  glfwGetWindowSize(window_, &w, &h);
  return {float(w), float(h)};
}

bool Window::ui_wants_mouse() const { return ImGui::GetIO().WantCaptureMouse; }
bool Window::ui_wants_keyboard() const { return ImGui::GetIO().WantCaptureKeyboard; }

std::vector<int> Window::take_key_presses() { return std::exchange(events.keys, {}); }
std::vector<std::string> Window::take_dropped_paths() { return std::exchange(events.dropped, {}); }
float Window::take_scroll() { return std::exchange(events.scroll, 0.0f); }

void Window::capture_cursor(bool on) {
  glfwSetInputMode(window_, GLFW_CURSOR, on ? GLFW_CURSOR_DISABLED : GLFW_CURSOR_NORMAL);
}

}  // namespace mesotile::game
