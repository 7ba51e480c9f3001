# Engine-made tile coordinates (docs/TILING.md). Eigen and CHOLMOD stay private; threads for the
# rounding's concurrent tries and post-processes.
mesotile_add_module(tiling
  SOURCES src/options.cpp src/surface_graph.cpp src/parametrization.cpp src/injective.cpp src/measure.cpp src/apply.cpp src/cache.cpp
  PUBLIC_DEPS mesotile::geometry
  PRIVATE_DEPS Eigen3::Eigen SuiteSparse::CHOLMOD Threads::Threads)
