# Reliability: docs/ERRORS.md's catalogue of bad inputs (one test per entry that no module test
# already covers), the loaders' allocation limits, and "nothing lost" (atomic writes, interrupted
# and concurrent bakes). Added from tests/fuzz/CMakeLists.txt.
mesotile_add_test(mesotile-reliability-catalogue LABEL unit
  SOURCES catalogue_test.cpp
  DEPS mesotile::scene mesotile::material)
# Its own program: it replaces the global operator new to record the largest allocation.
mesotile_add_test(mesotile-reliability-limits LABEL unit
  SOURCES limits_test.cpp
  DEPS mesotile::scene mesotile::material)
mesotile_add_test(mesotile-reliability-nothing-lost LABEL unit
  SOURCES nothing_lost_test.cpp
  DEPS mesotile::material)
# The interrupted-bake tests also signal the real program, with its SIGINT/SIGTERM handler.
if(TARGET mesotile-bake)
  add_dependencies(mesotile-reliability-nothing-lost mesotile-bake)
  target_compile_definitions(mesotile-reliability-nothing-lost PRIVATE MESOTILE_BAKE_PROGRAM="$<TARGET_FILE:mesotile-bake>")
endif()
mesotile_add_test(mesotile-reliability-gl LABEL gl
  SOURCES gl_errors_test.cpp
  DEPS mesotile::render)
