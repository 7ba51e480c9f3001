mesotile_add_executable(mesotile-capture SOURCES main.cpp DEPS mesotile::render CLI11::CLI11)
