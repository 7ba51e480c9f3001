#include "panel.h"

#include <mesotile/core/log.h>

#include <imgui.h>

#include <algorithm>
#include <cstdint>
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

void coloured_text(const std::string& text, const ImVec4& colour) {
  ImGui::PushStyleColor(ImGuiCol_Text, colour);
  ImGui::TextWrapped("%s", text.c_str());
  ImGui::PopStyleColor();
}
void error_text(const std::string& text) { coloured_text(text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f)); }
void warning_text(const std::string& text) { coloured_text(text, ImVec4(1.0f, 0.8f, 0.35f, 1.0f)); }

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

// The selected object's tile coordinates: how they were made and what they measure, and the
// controls that rebuild them in the background (World::set_object_tiling). The controls show the
// tiling asked for; the numbers are those of the mesh on screen until the new one is swapped in.
void tiling_editor(const GameState& state, World& world, std::size_t object) {
  const render::ObjectTiling* record = world.tiling_of(object);
  const TilingSlot* slot = world.tiling_slot(object);
  if (!record || !slot) {
    ImGui::TextDisabled("tiling: none (no material)");
    return;
  }
  const TilingRequest target = world.tiling_target(object);
  TilingRequest edit = target;
  bool changed = false;
  ImGui::Separator();
  ImGui::Text("tiling: %s%s", tiling::tiling_mode_name(record->mode),
              record->mode == tiling::TilingMode::Auto ? " (engine-made coordinates)" : " (the model's UVs x repeat)");
  const render::SceneObject& shown = world.renderer().object(object);
  // The warning walks the object's vertices and takes a median (about a millisecond at 100k), so
  // it is asked again when the object, the camera or the frame size changed, and otherwise twice a
  // second (a rebuild, a material or a scene reload shows within half a second), not every frame.
  struct Asked {
    std::size_t object = SIZE_MAX;
    scene::Camera camera;
    int width = 0, height = 0;
    double at = -1.0;
    std::optional<std::string> warning;
  };
  static Asked asked;
  const scene::Camera& c = state.frame_camera;
  const bool same_view = asked.object == object && c.eye == asked.camera.eye && c.target == asked.camera.target &&
                         c.up == asked.camera.up && c.fov_y_degrees == asked.camera.fov_y_degrees &&
                         asked.width == state.frame_width && asked.height == state.frame_height;
  if (!same_view || ImGui::GetTime() - asked.at > 0.5)
    asked = {object, c, state.frame_width, state.frame_height, ImGui::GetTime(),
             render::minified_relief_warning(shown, c, state.frame_width, state.frame_height)};
  if (asked.warning) warning_text(*asked.warning);
  if (slot->has_uvs) {
    int mode = edit.mode == tiling::TilingMode::Auto ? 0 : 1;
    changed |= ImGui::RadioButton("auto##tiling", &mode, 0);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("uv##tiling", &mode, 1);
    edit.mode = mode == 0 ? tiling::TilingMode::Auto : tiling::TilingMode::Uv;
  } else {
    ImGui::TextDisabled("the model has no UVs: auto only");
  }
  if (edit.mode == tiling::TilingMode::Auto) {
    // The slider edits a copy while it is held and asks for one rebuild when it is let go: a
    // rebuild per frame of a drag would queue dozens of parametrizations.
    static float tile_size = 0.0f;
    static std::size_t tile_size_object = SIZE_MAX;
    static bool dragging = false;
    if (!dragging || tile_size_object != object) tile_size = float(edit.options.tile_size);
    tile_size_object = object;
    // 1 cm to 2 m, or to a quarter of the object for models in other units than metres (Fox.glb,
    // 176 units long, needs tens of "metres" for a brick to show).
    const geometry::Bounds bounds = shown.mesh.bounds();
    const float largest = std::max(2.0f, bounds.empty() ? 0.0f : 0.5f * bounds.radius());
    ImGui::SliderFloat("tile size", &tile_size, 0.01f, largest, "%.3f m", ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
    dragging = ImGui::IsItemActive();
    if (ImGui::IsItemDeactivatedAfterEdit()) {
      edit.options.tile_size = tile_size;
      changed = true;
    }
    int symmetry = edit.options.symmetry == 1 ? 0 : edit.options.symmetry == 2 ? 1 : 2;
    if (ImGui::Combo("symmetry", &symmetry, "1 (none)\0" "2 (half turn)\0" "4 (quarter turn)\0")) {
      edit.options.symmetry = symmetry == 0 ? 1 : symmetry == 1 ? 2 : 4;
      changed = true;
    }
    int align = int(edit.options.align);
    if (ImGui::Combo("alignment", &align, "smooth\0curvature\0up\0")) {
      edit.options.align = tiling::Alignment(align);
      changed = true;
    }
    int hard_edges = int(edit.options.hard_edges);  // the enum's order: auto, cut, continue
    if (ImGui::Combo("hard edges", &hard_edges, "auto (cut for symmetry 1, 2)\0cut (pattern starts again)\0continue (cones at corners)\0")) {
      edit.options.hard_edges = tiling::HardEdges(hard_edges);
      changed = true;
    }
    // Midpoint subdivision before the tiling, for coarse models (docs/TILING.md, "Coarse models").
    // The combo's first entry is auto (tiling::kRefineAuto = -1), then 0 to 3 levels.
    int refine = edit.options.refine + 1;
    if (ImGui::Combo("refine", &refine, "auto (measured: up to 2 levels, 50k triangles)\0" "0 (the model as it is)\0" "1 (4x the triangles)\0" "2 (16x)\0" "3 (64x)\0")) {
      edit.options.refine = refine - 1;
      changed = true;
    }
  }
  if (changed) world.set_object_tiling(object, edit);

  if (slot->rebuild) {
    // parametrize() reports no progress: the time so far says it is alive.
    static const char spinner[] = "|/-\\";
    ImGui::Text("%c rebuilding in the background (%.1f s); the old coordinates stay until it is done",
                spinner[int(ImGui::GetTime() * 8.0) % 4], slot->rebuild->seconds());
  } else if (slot->pending) {
    ImGui::TextDisabled("rebuild queued");
  }
  if (record->mode == tiling::TilingMode::Auto) {
    const tiling::TilingStats& st = record->stats;
    ImGui::TextWrapped("on screen: %.3f m tiles, symmetry %d, %s alignment: %zu cones, %zu defect edges, %zu flipped triangles, "
                       "%zu hard edges cut",
                       record->options.tile_size, record->options.symmetry, tiling::alignment_name(record->options.align),
                       record->cones, st.defect_edges, st.flipped_faces, st.crease_edges);
    ImGui::TextWrapped("tile width within 20%% of the tile size on %.1f%% of the area (median %.3f m), anisotropy p95 %.2f; "
                       "%zu triangles (%d %s of refinement%s) tiled in %.2f s",
                       100.0 * st.scale_within_20, st.tile_width_median, st.anisotropy_95, st.faces, record->refine_levels,
                       record->refine_levels == 1 ? "level" : "levels", record->options.refine == tiling::kRefineAuto ? ", chosen" : "",
                       st.seconds);
  }
  if (!slot->error.empty()) error_text(slot->error);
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
  tiling_editor(state, world, std::size_t(selected));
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
  for (std::size_t i = 0; i < world.renderer().object_count(); ++i) {
    const TilingSlot* t = world.tiling_slot(i);
    if (!t) continue;
    if (t->rebuild || t->pending) {
      any = true;
      ImGui::TextWrapped("re-tiling %s%s", world.renderer().object(i).name.c_str(), t->rebuild ? "" : " (queued)");
    }
    if (!t->error.empty()) {
      any = true;
      error_text(t->error);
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
