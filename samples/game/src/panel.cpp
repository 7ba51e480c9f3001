#include "panel.h"

#include <mesotile/core/log.h>

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <numeric>

namespace mesotile::game {
namespace {

const char* const mode_names[] = {"vdm", "pom", "pom-16", "pom-64", "normal", "reference",
                                  "coverage", "distance", "curvature", "theta", "tile"};

std::string label_of(const fs::path& file) {
  const std::string parent = file.parent_path().filename().string();
  return parent == "shared" ? "shared/" + file.stem().string() : file.stem().string();
}

void error_text(const std::string& text) {
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
  ImGui::TextWrapped("%s", text.c_str());
  ImGui::PopStyleColor();
}

void mode_section(GameState& state) {
  int current = 0;
  for (int i = 0; i < int(std::size(mode_names)); ++i)
    if (state.mode_name == mode_names[i]) current = i;
  if (ImGui::Combo("mode", &current, mode_names, int(std::size(mode_names)))) {
    state.mode_name = mode_names[current];
    state.mode = *render::parse_render_mode(state.mode_name);
  }
  ImGui::SliderFloat("render scale", &state.render_scale, 0.25f, 1.0f, "%.2f");
  ImGui::SliderInt("MSAA", &state.msaa, 1, 4);
  ImGui::Checkbox("shadow map", &state.shadows);
}

void frame_section(GameState& state, const std::string& gl_renderer) {
  if (!state.frame_ms.empty()) {
    std::vector<float> ms(state.frame_ms.begin(), state.frame_ms.end());
    const float last = ms.back();
    const float mean = std::accumulate(ms.begin(), ms.end(), 0.0f) / float(ms.size());
    ImGui::Text("frame %.1f ms (mean %.1f ms, %.1f fps)", last, mean, mean > 0 ? 1000.0f / mean : 0.0f);
    ImGui::PlotLines("##frames", ms.data(), int(ms.size()), 0, nullptr, 0.0f, FLT_MAX, ImVec2(0, 40));
  }
  ImGui::TextWrapped("GL: %s", gl_renderer.c_str());
}

void light_camera_section(GameState& state, World& world) {
  ImGui::SliderFloat("light azimuth", &state.light_azimuth, -180.0f, 180.0f, "%.0f deg");
  ImGui::SliderFloat("light elevation", &state.light_elevation, 1.0f, 90.0f, "%.0f deg");
  int kind = state.camera_kind == CameraKind::Walk ? 0 : 1;
  ImGui::RadioButton("walk", &kind, 0);
  ImGui::SameLine();
  ImGui::RadioButton("orbit", &kind, 1);
  state.camera_kind = kind == 0 ? CameraKind::Walk : CameraKind::Orbit;
  if (!world.scene().cameras.empty() && ImGui::BeginCombo("scene camera", "jump to...")) {
    for (const auto& [name, camera] : world.scene().cameras)
      if (ImGui::Selectable(name.c_str())) {
        state.walk = WalkCamera::looking(camera, state.walk.eye_height);
        state.camera_kind = CameraKind::Walk;
      }
    ImGui::EndCombo();
  }
}

void params_editor(World& world, MaterialSlot& slot) {
  auto& p = slot.gpu->params();
  bool geometry_changed = false;
  geometry_changed |= ImGui::SliderFloat("depth", &p.depth, 0.0f, 0.5f, "%.3f tiles");
  geometry_changed |= ImGui::SliderFloat("repeat", &p.repeat, 0.25f, 16.0f, "%.2f /uv");
  bool casters_changed = false;  // what the shadow map holds: displaced depth and silhouettes
  casters_changed |= ImGui::SliderInt("POM steps", &p.pom_steps, 4, 128);
  ImGui::Combo("self-shadows", &p.self_shadows, "off\0hard\0soft\0");
  casters_changed |= ImGui::Combo("silhouettes", &p.vdm.silhouettes, "off\0hard\0soft\0");
  casters_changed |= ImGui::Checkbox("curvature", &p.vdm.curvature);
  ImGui::SliderFloat("ambient", &p.ambient, 0.0f, 1.0f);
  ImGui::SliderFloat("specular", &p.specular, 0.0f, 1.0f);
  ImGui::SliderFloat("shadow bias", &p.shadow_bias, 0.0f, 0.05f, "%.4f");
  if (ImGui::Button("reset to file")) {
    p = slot.file_params;
    geometry_changed = true;
  }
  // The reference mesh is displaced by depth and repeat: rebuild it when they change.
  if (geometry_changed) world.renderer().invalidate_references();  // also drops the shadow map
  if (casters_changed) world.renderer().invalidate_shadows();
}

void objects_section(GameState& state, World& world) {
  auto& renderer = world.renderer();
  static int selected = 0;
  selected = std::clamp(selected, 0, int(renderer.object_count()) - 1);
  if (ImGui::BeginListBox("##objects", ImVec2(-FLT_MIN, 6 * ImGui::GetTextLineHeightWithSpacing()))) {
    for (std::size_t i = 0; i < renderer.object_count(); ++i) {
      const auto m = world.material_of(i);
      const std::string label = renderer.object(i).name + "  [" + (m ? label_of(*m) : "none") + "]";
      if (ImGui::Selectable(label.c_str(), selected == int(i) || state.picked_object == int(i))) selected = int(i);
    }
    ImGui::EndListBox();
  }
  if (state.picked_object >= 0 && state.picked_object < int(renderer.object_count())) selected = state.picked_object;
  const auto current = world.material_of(std::size_t(selected));
  if (ImGui::BeginCombo("material", current ? label_of(*current).c_str() : "none")) {
    for (const auto& file : world.library())
      if (ImGui::Selectable(label_of(file).c_str(), current && *current == file))
        world.set_object_material(std::size_t(selected), file);
    ImGui::EndCombo();
  }
  if (ImGui::Button("orbit this object")) {
    state.picked_object = selected;
    state.camera_kind = CameraKind::Orbit;
  }
  if (current) {
    auto it = world.materials().find(*current);
    if (it != world.materials().end() && it->second.gpu) {
      ImGui::Text("%s (version %d) - edits apply to every object using it", label_of(*current).c_str(), it->second.version);
      params_editor(world, it->second);
    }
  }
}

void reload_section(World& world) {
  bool any = false;
  for (auto& [file, slot] : world.materials()) {
    if (slot.rebake) {
      any = true;
      ImGui::ProgressBar(slot.rebake->progress(), ImVec2(-FLT_MIN, 0), ("baking " + label_of(file)).c_str());
    }
    if (!slot.error.empty()) {
      any = true;
      error_text(slot.error);
    }
  }
  for (const auto& e : world.shader_errors()) {
    any = true;
    error_text(e);
  }
  if (!world.last_error().empty()) {
    any = true;
    error_text(world.last_error());
  }
  if (!any) ImGui::TextDisabled("materials and shaders are watched; edits reload here");
}

void load_section(GameState& state, World& world) {
  ImGui::TextWrapped("%s", world.scene_path().string().c_str());
  if (ImGui::BeginCombo("load scene", "assets/scenes/...")) {
    for (const auto& f : world.scene_files())
      if (ImGui::Selectable(f.filename().string().c_str())) state.load_request = f.string();
    ImGui::EndCombo();
  }
  ImGui::TextDisabled("or drop a .toml scene or a .gltf/.glb onto the window");
}

}  // namespace

void draw_panel(GameState& state, World& world, const std::string& gl_renderer) {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(380, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("mesotile");
  frame_section(state, gl_renderer);
  mode_section(state);
  if (ImGui::CollapsingHeader("objects and materials", ImGuiTreeNodeFlags_DefaultOpen)) objects_section(state, world);
  if (ImGui::CollapsingHeader("light and camera", ImGuiTreeNodeFlags_DefaultOpen)) light_camera_section(state, world);
  if (ImGui::CollapsingHeader("hot reload", ImGuiTreeNodeFlags_DefaultOpen)) reload_section(world);
  if (ImGui::CollapsingHeader("scene")) load_section(state, world);
  if (ImGui::CollapsingHeader("log")) {
    ImGui::BeginChild("##log", ImVec2(0, 140), true);
    for (const auto& line : state.log) {
      if (line.level >= int(log::Level::Error)) error_text(line.text);
      else ImGui::TextWrapped("%s", line.text.c_str());
    }
    ImGui::EndChild();
  }
  ImGui::TextDisabled("F1 panel  Tab walk/orbit  F12 screenshot  Esc quit");
  ImGui::End();
}

}  // namespace mesotile::game
