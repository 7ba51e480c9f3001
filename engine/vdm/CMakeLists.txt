# The VDM bake, its compression and the atlas file (DESIGN sections 3 and 4). No GL.
mesotile_add_module(vdm
  SOURCES src/height_field.cpp src/sampling.cpp src/bake.cpp src/crossing.cpp src/theta_max_search.cpp src/compression.cpp src/atlas_file.cpp
  PUBLIC_DEPS mesotile::image
  PRIVATE_DEPS Eigen3::Eigen PkgConfig::HWY)
# The SIMD lanes must round like the scalar walk: no fused multiply-add on the targets that have it.
set_source_files_properties(src/theta_max_search.cpp src/crossing.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# shaders/common/atlas_layout.h: the atlas layout, shared with the GLSL renderer.
target_include_directories(mesotile_vdm PRIVATE ${PROJECT_SOURCE_DIR}/shaders)
