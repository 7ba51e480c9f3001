mesotile_add_module(geometry
  SOURCES src/mesh.cpp src/procedural.cpp
  PUBLIC_DEPS mesotile::core glm::glm)
