// The Dear ImGui panel: render mode, per-object material and live parameters, light, camera,
// loading scenes, frame times, the GL renderer, hot-reload progress and errors (FILE:LINE).
#pragma once

#include "game_state.h"
#include "world.h"

namespace mesotile::game {

void draw_panel(GameState& state, World& world, const std::string& gl_renderer);

}  // namespace mesotile::game
