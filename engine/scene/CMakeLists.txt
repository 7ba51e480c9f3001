mesotile_add_module(scene
  SOURCES src/camera.cpp
  PUBLIC_DEPS mesotile::geometry)
