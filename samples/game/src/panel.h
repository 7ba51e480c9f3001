// The Dear ImGui panel: render mode, per-object material and live parameters, the object's tiling
// (mode, tile size, symmetry, alignment, its measurements; edits rebuild it in the background),
// light, camera, loading scenes, frame times, the GL renderer, hot-reload and re-tiling progress
// and errors (FILE:LINE).
#pragma once

#include "game_state.h"
#include "world.h"

namespace mesotile::game {

void draw_panel(GameState& state, World& world, const std::string& gl_renderer);

}  // namespace mesotile::game
