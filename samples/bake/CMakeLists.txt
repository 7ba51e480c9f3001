# mesotile-bake: materials -> atlas files (CLI11 only here). mesotile-texgen: the procedural
# height fields, albedo and normal maps of assets/textures/.
mesotile_add_executable(mesotile-bake SOURCES main.cpp DEPS mesotile::material CLI11::CLI11)
mesotile_add_executable(mesotile-texgen SOURCES texgen.cpp DEPS mesotile::vdm OpenImageIO::OpenImageIO)
