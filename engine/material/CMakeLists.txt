# Material files (TOML, toml++ kept in src/) and baking a material with its atlas cache.
# mesotile::tiling is public: Material::Tiling holds its TilingMode and TilingOptions.
mesotile_add_module(material
  SOURCES src/material.cpp src/explain.cpp src/bake_material.cpp src/import.cpp
  PUBLIC_DEPS mesotile::vdm mesotile::tiling
  PRIVATE_DEPS tomlplusplus::tomlplusplus OpenImageIO::OpenImageIO)
