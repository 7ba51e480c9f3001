mesotile_add_test(mesotile-unit-scene LABEL unit
  SOURCES gltf_test.cpp shared_models_test.cpp assets_test.cpp scene_file_test.cpp
  DEPS mesotile::scene)
