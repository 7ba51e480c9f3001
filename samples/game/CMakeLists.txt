# mesotile-game: the sample game (docs/GAME.md). Dear ImGui comes from Debian's libimgui-dev, a
# static library with the GLFW and OpenGL 3 backends compiled in (imgui.pc; its OpenGL 3 backend
# loads GL itself with dlopen, hence -ldl).
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

# The game's logic without a window: world, cameras, hot reload, unattended runs. Tests and the
# headless mode use it without GLFW or ImGui.
add_library(mesotile_game_core STATIC
  src/world.cpp src/cameras.cpp src/hot_reload.cpp)
target_include_directories(mesotile_game_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mesotile_game_core PUBLIC mesotile::render PRIVATE Threads::Threads)
mesotile_warnings(mesotile_game_core)

mesotile_add_executable(mesotile-game SOURCES main.cpp src/window.cpp src/panel.cpp
  DEPS mesotile_game_core PkgConfig::IMGUI glfw ${CMAKE_DL_LIBS} CLI11::CLI11)
target_compile_definitions(mesotile-game PRIVATE GLFW_INCLUDE_NONE)
