mesotile_add_test(mesotile-unit-core LABEL unit
  SOURCES core/error_test.cpp core/log_test.cpp core/file_test.cpp
  DEPS mesotile::core)
find_package(nlohmann_json 3 REQUIRED)  # the fidelity test parses to_json back
mesotile_add_test(mesotile-unit-image LABEL unit
  SOURCES image/image_test.cpp image/compare_test.cpp image/fidelity_test.cpp
  DEPS mesotile::image nlohmann_json::nlohmann_json)
mesotile_add_test(mesotile-unit-render LABEL unit
  SOURCES render/shader_source_test.cpp render/camera_test.cpp render/tile_pixels_test.cpp
  DEPS mesotile::render)
# One folder per further module (geometry, scene, vdm, material), each with its own CMakeLists.txt.
foreach(module geometry tiling scene vdm material reliability)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
