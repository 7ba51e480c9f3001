# mesotile-bench: bake, render and memory measurements (docs/PERFORMANCE.md). Plain timers and
# GL_TIME_ELAPSED queries: each measurement is a whole bake or frame, which Google Benchmark's
# repetition model does not fit on a 2-core shared machine (timings are compared within one run).
mesotile_add_executable(mesotile-bench SOURCES main.cpp DEPS mesotile::render PkgConfig::EPOXY CLI11::CLI11)
