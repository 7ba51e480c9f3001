mesotile_add_module(image
  SOURCES src/image.cpp src/compare.cpp
  PUBLIC_DEPS mesotile::core
  PRIVATE_DEPS OpenImageIO::OpenImageIO)
