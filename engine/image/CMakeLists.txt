mesotile_add_module(image
  SOURCES src/image.cpp src/compare.cpp src/fidelity.cpp
  PUBLIC_DEPS mesotile::core
  PRIVATE_DEPS OpenImageIO::OpenImageIO)
