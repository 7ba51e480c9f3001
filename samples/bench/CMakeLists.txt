# mesotile-bench: bake, memory, render, reference-mesh, tiling and micro measurements (docs/PERFORMANCE.md).
# Whole bakes, frames and tilings with plain timers (the render modes interleaved over rounds, ratios
# taken within a round); the small repeatable measurements (micro.cpp) through Google Benchmark. JSON
# through nlohmann-json (Debian: nlohmann-json3-dev).
find_package(nlohmann_json 3 REQUIRED)
mesotile_add_executable(mesotile-bench SOURCES main.cpp micro.cpp tiling.cpp
  DEPS mesotile::render PkgConfig::EPOXY CLI11::CLI11 benchmark::benchmark nlohmann_json::nlohmann_json)
