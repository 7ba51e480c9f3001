# The VDM bake, its compression and the atlas file (DESIGN sections 3 and 4). No GL.
mesotile_add_module(vdm
  SOURCES src/height_field.cpp src/sampling.cpp src/bake.cpp src/compression.cpp src/atlas_file.cpp
  PUBLIC_DEPS mesotile::image
  PRIVATE_DEPS Eigen3::Eigen)
# shaders/common/atlas_layout.h: the atlas layout, shared with the GLSL renderer.
target_include_directories(mesotile_vdm PRIVATE ${PROJECT_SOURCE_DIR}/shaders)
