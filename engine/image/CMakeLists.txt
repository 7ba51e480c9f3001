find_package(nlohmann_json 3 REQUIRED)  # FidelityMetrics::to_json (Debian: nlohmann-json3-dev)
mesotile_add_module(image
  SOURCES src/image.cpp src/compare.cpp src/fidelity.cpp
  PUBLIC_DEPS mesotile::core
  PRIVATE_DEPS OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
