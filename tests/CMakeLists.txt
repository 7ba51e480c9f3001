# unit/: no GL context needed. gl/: needs a GL context (headless EGL on Mesa llvmpipe).
# frame/: capture cases compared with goldens. Each group is a ctest label: ctest -L unit.
foreach(group unit gl frame fuzz game)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${group}/CMakeLists.txt AND NOT group IN_LIST MESOTILE_EXCLUDE)
    add_subdirectory(${group})
  endif()
endforeach()
