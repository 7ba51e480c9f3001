# Modules, bottom to top; a module links only modules listed before it (docs/ARCHITECTURE.md).
foreach(module core image geometry tiling scene vdm material render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
