# The GL layer: the only module that includes GL headers (libepoxy), and only in src/.
mesotile_add_module(render
  SOURCES src/context.cpp src/shader_preprocessor.cpp src/shader_program.cpp src/framebuffer.cpp
          src/gpu_mesh.cpp src/texture.cpp src/uniform_buffer.cpp src/builtin_scene.cpp src/surface_renderer.cpp src/gpu_vdm_table.cpp src/gpu_material.cpp src/reference_mesh.cpp src/gpu_reference_mesh.cpp src/scene_renderer.cpp src/scene_loader.cpp src/window_presenter.cpp src/fidelity.cpp src/shadow_map.cpp src/capture.cpp
  PUBLIC_DEPS mesotile::image mesotile::scene mesotile::material
  PRIVATE_DEPS PkgConfig::EPOXY glfw)
# shaders/common/bindings.h is shared by C++ and GLSL.
target_include_directories(mesotile_render PUBLIC ${PROJECT_SOURCE_DIR}/shaders)
target_compile_definitions(mesotile_render PRIVATE GLFW_INCLUDE_NONE)
