# The shipped programs run as a user runs them (mesotile-inspect --tiling auto, mesotile-assets,
# mesotile-bake --import),
# and the Khronos glTF-Validator (scripts/gltf-validate.js, installed by scripts/deps.sh) over every
# glTF file the engine writes. Label unit: no GL context; the validator needs node, which
# scripts/deps.sh installs like any other dependency.
if(TARGET mesotile-inspect AND TARGET mesotile-assets AND TARGET mesotile-bake)
  find_package(nlohmann_json 3 REQUIRED)  # reads mesotile-inspect --json (Debian: nlohmann-json3-dev)
  mesotile_add_test(mesotile-unit-tools LABEL unit
    SOURCES gltf_validator_test.cpp inspect_tiling_test.cpp bake_import_test.cpp
    DEPS mesotile::scene mesotile::material nlohmann_json::nlohmann_json)
  target_compile_definitions(mesotile-unit-tools PRIVATE
    MESOTILE_INSPECT="$<TARGET_FILE:mesotile-inspect>"
    MESOTILE_ASSETS="$<TARGET_FILE:mesotile-assets>"
    MESOTILE_BAKE="$<TARGET_FILE:mesotile-bake>"
    MESOTILE_VALIDATE_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/gltf-validate.js")
  # The tests run the programs, so building the test builds them (the sanitizer build builds
  # test programs only, scripts/test.sh --sanitize).
  add_dependencies(mesotile-unit-tools mesotile-inspect mesotile-assets mesotile-bake)
endif()
