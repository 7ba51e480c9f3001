mesotile_add_executable(mesotile-compare SOURCES main.cpp DEPS mesotile::image CLI11::CLI11)
