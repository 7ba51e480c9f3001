# mesotile_bake_materials([MATERIALS file...] [OUT_DIR dir] [TARGET name])
#
# Bakes material files into atlas files as a build step: one custom command per material whose
# DEPENDS are the material file, every image it names (height_map, albedo, normal_map, resolved
# relative to the material file) and the baker itself. The baker's own cache (a hash of the
# height-map content, the parameters and the baker version in the atlas header) makes a rerun
# after a baker rebuild a cache hit, so nothing is baked twice. A stamp file is the command's
# output, so a cache hit (which leaves the atlas untouched) does not rerun on every build.
#
# Defaults: MATERIALS = materials/*.toml (the project's own assets only; materials/shared/ needs
# ../shared/assets and is added only when that folder exists), OUT_DIR = <build>/atlas,
# TARGET = mesotile-atlases (part of ALL).
function(mesotile_bake_materials)
  cmake_parse_arguments(B "" "OUT_DIR;TARGET" "MATERIALS" ${ARGN})
  if(NOT B_OUT_DIR)
    set(B_OUT_DIR ${MESOTILE_ATLAS_DIR})
  endif()
  if(NOT B_TARGET)
    set(B_TARGET mesotile-atlases)
  endif()
  if(NOT B_MATERIALS)
    file(GLOB B_MATERIALS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/materials/*.toml)
    if(IS_DIRECTORY ${MESOTILE_SHARED_ASSET_DIR})
      file(GLOB _shared CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/materials/shared/*.toml)
      list(APPEND B_MATERIALS ${_shared})
    endif()
  endif()
  # One bake at a time: each bake already uses every core.
  get_property(_pools GLOBAL PROPERTY JOB_POOLS)
  if(NOT _pools MATCHES "mesotile_bake=")
    set_property(GLOBAL APPEND PROPERTY JOB_POOLS mesotile_bake=1)
  endif()
  set(_stamps)
  foreach(_material ${B_MATERIALS})
    get_filename_component(_material ${_material} ABSOLUTE)
    get_filename_component(_dir ${_material} DIRECTORY)
    get_filename_component(_name ${_material} NAME_WE)
    file(STRINGS ${_material} _name_line REGEX "^[ \t]*name[ \t]*=[ \t]*\"")
    if(_name_line)
      string(REGEX REPLACE "^[^\"]*\"([^\"]*)\".*$" "\\1" _name "${_name_line}")
    endif()
    set(_deps ${_material})
    file(STRINGS ${_material} _image_lines REGEX "^[ \t]*(height_map|albedo|normal_map)[ \t]*=[ \t]*\"")
    foreach(_line ${_image_lines})
      string(REGEX REPLACE "^[^\"]*\"([^\"]*)\".*$" "\\1" _image "${_line}")
      get_filename_component(_image ${_image} ABSOLUTE BASE_DIR ${_dir})
      list(APPEND _deps ${_image})
    endforeach()
    set(_stamp ${B_OUT_DIR}/${_name}.stamp)
    add_custom_command(
      OUTPUT ${_stamp}
      BYPRODUCTS ${B_OUT_DIR}/${_name}.vdm ${B_OUT_DIR}/${_name}.preview.png
      COMMAND mesotile-bake --out ${B_OUT_DIR} ${_material}
      COMMAND ${CMAKE_COMMAND} -E touch ${_stamp}
      DEPENDS ${_deps} mesotile-bake
      COMMENT "mesotile-bake ${_name}"
      JOB_POOL mesotile_bake
      VERBATIM)
    list(APPEND _stamps ${_stamp})
  endforeach()
  add_custom_target(${B_TARGET} ALL DEPENDS ${_stamps})
endfunction()
