mesotile_add_test(mesotile-unit-material LABEL unit
  SOURCES material_test.cpp bake_material_test.cpp pbr_maps_and_import_test.cpp
  DEPS mesotile::material OpenImageIO::OpenImageIO)
# The procedural textures (assets/textures/): committed = what mesotile-texgen writes, and the
# symmetries the shipped materials' tiling.symmetry relies on. Runs the program, so it depends on it.
mesotile_add_test(mesotile-unit-textures LABEL unit
  SOURCES texture_symmetry_test.cpp
  DEPS mesotile::image mesotile::material)
target_compile_definitions(mesotile-unit-textures PRIVATE
  MESOTILE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MESOTILE_TEXGEN="$<TARGET_FILE:mesotile-texgen>")
add_dependencies(mesotile-unit-textures mesotile-texgen)
