# mesotile: view-dependent displacement mapping for game engines.
cmake_minimum_required(VERSION 3.25)
project(mesotile VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every executable lands in build/bin/ (tests included), libraries in build/lib/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

option(MESOTILE_WERROR "Treat warnings as errors (on in CI)" OFF)
option(MESOTILE_BUILD_TESTS "Build the tests" ON)
# Sample and test folders to leave out of this build (a list, e.g. "game;fuzz"), for building
# only part of the tree.
set(MESOTILE_EXCLUDE "" CACHE STRING "sample / test folders not to build")

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(MesotileDependencies)
include(MesotileTargets)
include(MesotileBake)

enable_testing()
add_subdirectory(engine)
add_subdirectory(samples)
# Bakes materials/*.toml into build/atlas/ as a build step (cached: unchanged materials never rebake).
mesotile_bake_materials()
if(MESOTILE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
