mesotile_add_module(core
  SOURCES src/error.cpp src/log.cpp src/file.cpp src/paths.cpp src/config.cpp src/hash.cpp
  PUBLIC_DEPS Threads::Threads tomlplusplus::tomlplusplus)
target_compile_definitions(mesotile_core PRIVATE
  MESOTILE_DEFAULT_SHADER_DIR="${MESOTILE_SHADER_DIR}"
  MESOTILE_DEFAULT_ASSET_DIR="${MESOTILE_ASSET_DIR}"
  MESOTILE_DEFAULT_MATERIAL_DIR="${PROJECT_SOURCE_DIR}/materials"
  MESOTILE_DEFAULT_ATLAS_DIR="${MESOTILE_ATLAS_DIR}"
  MESOTILE_DEFAULT_SHARED_ASSET_DIR="${MESOTILE_SHARED_ASSET_DIR}")
