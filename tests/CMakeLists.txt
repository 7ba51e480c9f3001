# unit/: no GL context needed. gl/: needs a GL context (headless EGL on Mesa llvmpipe).
# frame/: capture cases compared with goldens. Each group is a ctest label: ctest -L unit.
# tools/: the shipped programs run as a user runs them, and the Khronos glTF-Validator over what
# they write; no GL, so label unit too.
foreach(group unit gl frame fuzz game tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${group}/CMakeLists.txt AND NOT group IN_LIST MESOTILE_EXCLUDE)
    add_subdirectory(${group})
  endif()
endforeach()
