mesotile_add_executable(mesotile-assets SOURCES assets_main.cpp DEPS mesotile::scene CLI11::CLI11)
mesotile_add_executable(mesotile-inspect SOURCES inspect_main.cpp DEPS mesotile::scene CLI11::CLI11)
