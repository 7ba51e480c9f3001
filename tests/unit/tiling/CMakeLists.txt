mesotile_add_test(mesotile-unit-tiling LABEL unit
  SOURCES tiling_test.cpp shared_models_tiling_test.cpp
  DEPS mesotile::tiling mesotile::scene)
