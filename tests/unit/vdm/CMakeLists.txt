mesotile_add_test(mesotile-unit-vdm LABEL unit
  SOURCES bake_test.cpp crossing_test.cpp compression_test.cpp atlas_file_test.cpp height_field_test.cpp performance_test.cpp
  DEPS mesotile::vdm)
# crossing_test.cpp: the bake's internal crossing solver (engine/vdm/src/crossing.h).
target_include_directories(mesotile-unit-vdm PRIVATE ${PROJECT_SOURCE_DIR}/shaders ${PROJECT_SOURCE_DIR}/engine/vdm/src)
