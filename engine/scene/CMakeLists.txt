# tiny_gltf.h stays in src/ (PLATFORM.md: 0.9 s per translation unit that includes it).
mesotile_add_module(scene
  SOURCES src/camera.cpp src/gltf_load.cpp src/gltf_write.cpp src/scene_file.cpp
  PUBLIC_DEPS mesotile::geometry mesotile::tiling
  PRIVATE_DEPS TinyGLTF::TinyGLTF)
