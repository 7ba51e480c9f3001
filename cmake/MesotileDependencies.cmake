# All third-party dependencies, found once, with the Debian 12 workarounds recorded next to them
# (see ../shared/docs/PLATFORM.md). scripts/deps.sh installs the packages.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)      # targets OpenMeshCore, OpenMeshTools (no namespace)
find_package(TinyGLTF REQUIRED)      # TinyGLTF::TinyGLTF; never define TINYGLTF_IMPLEMENTATION
find_package(glfw3 3.3 REQUIRED)
find_package(TBB QUIET)
find_package(benchmark REQUIRED)   # Google Benchmark: mesotile-bench micro

# Highway (Debian libhwy-dev): SIMD with dynamic dispatch, the bake's theta_max search across texels.
# Its CMake config is not in Debian 12's package; pkg-config is.
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)

# libepoxy ships no CMake config. It loads libEGL / libGL at run time, so no -lEGL / -lGL.
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)

# OpenImageIO: Debian's exported target lists an opencv4 include folder that does not exist
# without libopencv-dev, which breaks the generate step. Drop that path from the target.
find_package(OpenImageIO 2.4 REQUIRED)
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
if(_oiio_inc)
  list(FILTER _oiio_inc EXCLUDE REGEX "opencv")
  set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}")
endif()

# A shared library found by hand, as an imported target (for packages without a usable CMake config).
function(mesotile_import_library target library include_dir)
  if(NOT TARGET ${target})
    add_library(${target} SHARED IMPORTED GLOBAL)
    set_target_properties(${target} PROPERTIES IMPORTED_LOCATION "${library}" INTERFACE_INCLUDE_DIRECTORIES "${include_dir}")
  endif()
endfunction()

# OpenSubdiv: Debian's OpenSubdivConfig names a libosdCPU.a that is not shipped, so
# find_package(OpenSubdiv) fails. Find the header and shared libraries ourselves.
find_path(OPENSUBDIV_INCLUDE_DIR opensubdiv/version.h REQUIRED)
find_library(OPENSUBDIV_CPU_LIBRARY NAMES osdCPU REQUIRED)
mesotile_import_library(OpenSubdiv::osdCPU "${OPENSUBDIV_CPU_LIBRARY}" "${OPENSUBDIV_INCLUDE_DIR}")

# CHOLMOD (SuiteSparse, Debian libsuitesparse-dev): the supernodal Cholesky the tiling's sparse
# solves use through Eigen's CholmodSupport. Debian 12 ships no CMake config for SuiteSparse 5.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY NAMES cholmod REQUIRED)
mesotile_import_library(SuiteSparse::CHOLMOD "${CHOLMOD_LIBRARY}" "${CHOLMOD_INCLUDE_DIR}")

if(MESOTILE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
