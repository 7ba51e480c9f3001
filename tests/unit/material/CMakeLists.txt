mesotile_add_test(mesotile-unit-material LABEL unit
  SOURCES material_test.cpp bake_material_test.cpp
  DEPS mesotile::material)
