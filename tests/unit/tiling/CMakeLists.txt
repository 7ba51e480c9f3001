mesotile_add_test(mesotile-unit-tiling LABEL unit
  SOURCES tiling_test.cpp
  DEPS mesotile::tiling mesotile::scene)
