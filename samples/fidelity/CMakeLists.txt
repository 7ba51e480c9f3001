mesotile_add_executable(mesotile-fidelity SOURCES main.cpp DEPS mesotile::render CLI11::CLI11)
