# mesotile-game run as a program, the way a user or CI runs it: under Xvfb (the window path:
# GLFW, ImGui, the present pass) and headless (EGL). Label gl. The cases share one X server at a
# time (RESOURCE_LOCK), since concurrent `xvfb-run -a` can pick the same display number. Named
# mesotile-gl-* so that scripts/test.sh --sanitize builds and runs it too.
add_executable(mesotile-gl-game game_test.cpp)
target_link_libraries(mesotile-gl-game PRIVATE GTest::gtest_main mesotile_game_core)
target_compile_definitions(mesotile-gl-game PRIVATE
  MESOTILE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}/tests"
  MESOTILE_TEST_BINARY_DIR="${PROJECT_BINARY_DIR}/tests"
  MESOTILE_GAME="$<TARGET_FILE:mesotile-game>")
add_dependencies(mesotile-gl-game mesotile-game)
mesotile_warnings(mesotile-gl-game)
gtest_discover_tests(mesotile-gl-game
  PROPERTIES LABELS gl RESOURCE_LOCK mesotile_xvfb TIMEOUT 120
  DISCOVERY_TIMEOUT 60)
