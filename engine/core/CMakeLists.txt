mesotile_add_module(core
  SOURCES src/error.cpp src/log.cpp src/file.cpp src/paths.cpp
  PUBLIC_DEPS Threads::Threads)
target_compile_definitions(mesotile_core PRIVATE
  MESOTILE_DEFAULT_SHADER_DIR="${MESOTILE_SHADER_DIR}"
  MESOTILE_DEFAULT_ASSET_DIR="${MESOTILE_ASSET_DIR}"
  MESOTILE_DEFAULT_SHARED_ASSET_DIR="${MESOTILE_SHARED_ASSET_DIR}")
