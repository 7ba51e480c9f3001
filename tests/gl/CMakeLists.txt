mesotile_add_test(mesotile-gl-tests LABEL gl
  SOURCES context_test.cpp shader_program_test.cpp builtin_scene_test.cpp surface_modes_test.cpp vdm_render_test.cpp vdm_compressed_test.cpp
          tile_view_test.cpp vdm_refine_test.cpp pbr_maps_test.cpp
  DEPS mesotile::render PkgConfig::EPOXY)
# The fidelity cases need the baked atlases of materials/ (the build step bakes them).
mesotile_add_test(mesotile-gl-fidelity LABEL gl
  SOURCES fidelity_test.cpp reference_test.cpp seams_test.cpp intersection_test.cpp pipeline_test.cpp vdm_fade_shadow_test.cpp vdm_outline_test.cpp
  DEPS mesotile::render)
add_dependencies(mesotile-gl-fidelity mesotile-atlases)
# Compressed against raw renders of the fidelity cases (issue 14): bytes against image change.
mesotile_add_test(mesotile-gl-compression LABEL gl
  SOURCES compression_image_test.cpp
  DEPS mesotile::render)
add_dependencies(mesotile-gl-compression mesotile-atlases)
target_include_directories(mesotile-gl-compression PRIVATE ${PROJECT_SOURCE_DIR}/shaders)

# The headless path with DISPLAY unset, through the shipped program; and its errors.
add_test(NAME gl.capture_headless_without_display
  COMMAND env -u DISPLAY $<TARGET_FILE:mesotile-capture> --size 64x48 --out ${PROJECT_BINARY_DIR}/tests/scratch/capture/headless.png
          --depth ${PROJECT_BINARY_DIR}/tests/scratch/capture/headless.exr)
add_test(NAME gl.capture_bad_size_is_a_clear_error
  COMMAND sh -c "\"$0\" --size 12 --out x.png 2>&1; test $? -eq 1" $<TARGET_FILE:mesotile-capture>)
set_tests_properties(gl.capture_bad_size_is_a_clear_error PROPERTIES
  PASS_REGULAR_EXPRESSION "error\\[command-line\\]: --size '12' \\(expected: WxH")
# A frame with nothing in it says why (here the camera inside a sphere whose faces look outward).
add_test(NAME gl.capture_empty_frame_says_why
  COMMAND $<TARGET_FILE:mesotile-capture> --gltf ${PROJECT_SOURCE_DIR}/assets/meshes/uv_sphere.glb
          --material ${PROJECT_SOURCE_DIR}/materials/pebbles.toml --mode normal --orbit 30,20,0.1 --size 64x48
          --out ${PROJECT_BINARY_DIR}/tests/scratch/capture/empty.png)
set_tests_properties(gl.capture_empty_frame_says_why PROPERTIES
  PASS_REGULAR_EXPRESSION "warning: no surface in the frame: the camera at \\([^)]*\\) looks at \\(0, 0, 0\\); .* radius 1\\.73, so the camera is inside it")
# Tiles a fraction of a pixel wide show no relief: the capture says so, with the numbers (the
# generated knot, 4.3 m across, from 60 m: its 0.31 m brick tiles are 0.31 px at 48 px high).
add_test(NAME gl.capture_minified_relief_says_why
  COMMAND $<TARGET_FILE:mesotile-capture> --gltf ${PROJECT_SOURCE_DIR}/assets/meshes/torus_knot.glb
          --material ${PROJECT_SOURCE_DIR}/materials/bricks.toml --orbit 30,20,60 --size 64x48
          --out ${PROJECT_BINARY_DIR}/tests/scratch/capture/minified.png)
set_tests_properties(gl.capture_minified_relief_says_why PROPERTIES
  PASS_REGULAR_EXPRESSION "warning: torus_knot[^ ]*: its tiles come out at most 0\\.3[0-9]* px wide from this camera \\(0\\.31[0-9]* m a tile at the median, on a model 4\\.3[0-9]* m across\\), so vdm has faded toward normal mapping everywhere \\(from 8 px per tile, fully at 3\\) and the relief does not show")
set_tests_properties(gl.capture_headless_without_display gl.capture_bad_size_is_a_clear_error gl.capture_empty_frame_says_why
                     gl.capture_minified_relief_says_why
  PROPERTIES LABELS gl)
