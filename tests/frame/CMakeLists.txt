mesotile_add_test(mesotile-frame-tests LABEL frame
  SOURCES builtin_scene_frame_test.cpp material_goldens_test.cpp tile_view_frame_test.cpp auto_tiling_frame_test.cpp model_look_frame_test.cpp
  DEPS mesotile::render)
add_dependencies(mesotile-frame-tests mesotile-atlases)
