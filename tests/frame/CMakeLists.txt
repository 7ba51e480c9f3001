mesotile_add_test(mesotile-frame-tests LABEL frame
  SOURCES builtin_scene_frame_test.cpp
  DEPS mesotile::render)
