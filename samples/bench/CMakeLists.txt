# mesotile-bench: bake, render, memory and tiling measurements (docs/PERFORMANCE.md). Whole bakes,
# frames and tilings with plain timers and GL_TIME_ELAPSED queries (compared within one run); the
# small repeatable measurements (micro.cpp) through Google Benchmark.
mesotile_add_executable(mesotile-bench SOURCES main.cpp micro.cpp tiling.cpp DEPS mesotile::render PkgConfig::EPOXY CLI11::CLI11 benchmark::benchmark)
