# Material files (TOML, toml++ kept in src/) and baking a material with its atlas cache.
mesotile_add_module(material
  SOURCES src/material.cpp src/explain.cpp src/bake_material.cpp
  PUBLIC_DEPS mesotile::vdm
  PRIVATE_DEPS tomlplusplus::tomlplusplus)
