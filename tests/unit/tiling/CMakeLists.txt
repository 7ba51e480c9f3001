mesotile_add_test(mesotile-unit-tiling LABEL unit
  SOURCES tiling_test.cpp shared_models_tiling_test.cpp hard_edges_test.cpp material_scenes_tiling_test.cpp
  DEPS mesotile::tiling mesotile::scene mesotile::material)
# The untangler's own test (tiling_test.cpp, TilingInjective) reads the tiling's private headers.
target_include_directories(mesotile-unit-tiling PRIVATE ${PROJECT_SOURCE_DIR}/engine/tiling/src)
