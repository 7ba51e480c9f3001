# Helpers that give every mesotile target the same flags and layout.

# Warnings per target; -Werror when MESOTILE_WERROR is on (CI).
function(mesotile_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
    $<$<BOOL:${MESOTILE_WERROR}>:-Werror>)
endfunction()

# Where the engine finds its own files when no environment override is set: the source tree.
set(MESOTILE_SHADER_DIR "${PROJECT_SOURCE_DIR}/shaders")
set(MESOTILE_ASSET_DIR "${PROJECT_SOURCE_DIR}/assets")
set(MESOTILE_SHARED_ASSET_DIR "${PROJECT_SOURCE_DIR}/../shared/assets")
set(MESOTILE_ATLAS_DIR "${PROJECT_BINARY_DIR}/atlas")  # the bake cache (paths::atlas_dir, mesotile_bake_materials)

# mesotile_add_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# A module is engine/<name>/ with public headers in include/mesotile/<name>/ and sources in src/.
# It becomes the library target mesotile_<name>, aliased mesotile::<name>.
function(mesotile_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(mesotile_${name} STATIC ${M_SOURCES})
  add_library(mesotile::${name} ALIAS mesotile_${name})
  target_include_directories(mesotile_${name}
    PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(mesotile_${name} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  mesotile_warnings(mesotile_${name})
endfunction()

# mesotile_add_executable(NAME SOURCES ... DEPS ...): a program in build/bin/.
function(mesotile_add_executable name)
  cmake_parse_arguments(E "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${E_SOURCES})
  target_link_libraries(${name} PRIVATE ${E_DEPS})
  mesotile_warnings(${name})
endfunction()

# mesotile_add_test(NAME SOURCES ... DEPS ... LABEL unit|gl|frame)
# A GoogleTest executable whose cases are registered with ctest under the given label, so that
# `ctest -L unit` runs the tests that need no GL context and `ctest -L gl` those that do.
function(mesotile_add_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock ${T_DEPS})
  target_compile_definitions(${name} PRIVATE
    MESOTILE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}/tests"
    MESOTILE_TEST_BINARY_DIR="${PROJECT_BINARY_DIR}/tests")
  mesotile_warnings(${name})
  gtest_discover_tests(${name}
    PROPERTIES LABELS ${T_LABEL}
    DISCOVERY_TIMEOUT 60)
endfunction()
