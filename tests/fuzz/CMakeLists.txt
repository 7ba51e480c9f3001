# Fuzz targets for the loaders and the tiling (docs/ERRORS.md, scripts/fuzz.sh). Each target is one
# LLVMFuzzerTestOneInput in fuzz_<name>.cpp:
# * MESOTILE_FUZZ=ON (clang, the whole build with -fsanitize=fuzzer-no-link,address,undefined:
#   scripts/fuzz.sh and scripts/test.sh --sanitize configure it): linked with libFuzzer.
# * otherwise (the gcc build): linked with replay_main.cpp, which runs the target once per input.
# Either way ctest (label fuzz) replays the committed seeds (corpus/<name>/) and every past
# finding (regressions/<name>/) through it.
option(MESOTILE_FUZZ "Link the fuzz targets with libFuzzer (clang with -fsanitize=fuzzer-no-link)" OFF)

set(_fuzz_targets gltf scene material atlas height_map tiling)
set(_deps_gltf mesotile::scene)
set(_deps_scene mesotile::scene)
set(_deps_material mesotile::material)
set(_deps_atlas mesotile::vdm)
set(_deps_height_map mesotile::vdm)
set(_deps_tiling mesotile::tiling)

foreach(_t ${_fuzz_targets})
  set(_sources fuzz_${_t}.cpp)
  if(NOT MESOTILE_FUZZ)
    list(APPEND _sources replay_main.cpp)
  endif()
  add_executable(mesotile-fuzz-${_t} ${_sources})
  target_link_libraries(mesotile-fuzz-${_t} PRIVATE ${_deps_${_t}})
  target_compile_definitions(mesotile-fuzz-${_t} PRIVATE MESOTILE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mesotile_warnings(mesotile-fuzz-${_t})
  if(MESOTILE_FUZZ)
    target_link_options(mesotile-fuzz-${_t} PRIVATE -fsanitize=fuzzer)
  endif()
  foreach(_dir corpus regressions)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/${_t})
  endforeach()
  # -runs=0: libFuzzer executes every input of the folders once and stops (replay_main the same).
  add_test(NAME fuzz.replay_${_t}
    COMMAND mesotile-fuzz-${_t} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${_t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_t})
  # Leaks inside OpenImageIO are not ours (lsan.supp); a finding leaves no file behind in the build.
  set_tests_properties(fuzz.replay_${_t} PROPERTIES LABELS fuzz TIMEOUT 300
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endforeach()

# glTF: tinygltf's own code (JSON, glb chunks, data URIs, stb_image) is fuzzed too. Debian ships
# it as an uninstrumented shared library, invisible to libFuzzer's coverage and to ASan; the
# fuzz build compiles the implementation into the target, where it takes precedence over the
# library's symbols (same version: /usr/include/tiny_gltf.h is the header of that library).
if(MESOTILE_FUZZ)
  target_sources(mesotile-fuzz-gltf PRIVATE tinygltf_implementation.cpp)
  target_include_directories(mesotile-fuzz-gltf PRIVATE /usr/include/stb)
endif()

# Seeds: `mesotile-fuzz-seeds DIR` writes the generated part of corpus/ (small glb meshes, tiny
# baked atlases, small images); scripts/fuzz.sh adds the project's and ../shared's assets.
add_executable(mesotile-fuzz-seeds EXCLUDE_FROM_ALL make_seeds.cpp)
target_link_libraries(mesotile-fuzz-seeds PRIVATE mesotile::scene mesotile::vdm)
mesotile_warnings(mesotile-fuzz-seeds)
