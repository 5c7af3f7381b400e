# Locates MuJoCo (headers + libmujoco) and defines the imported target ahc::mujoco.
# Search order:
#   1. -DMUJOCO_ROOT=<dir> holding include/mujoco/mujoco.h and lib/libmujoco.so*;
#   2. an installed MuJoCo release (its CMake package config, target mujoco::mujoco);
#   3. the official wheel in .venv (installed by scripts/bootstrap).
# Debian's libmujoco-dev (2.2.2) predates the engine-plugin API and is never used.

set(_ahc_mj_found FALSE)

if(MUJOCO_ROOT)
  find_path(AHC_MUJOCO_INCLUDE_DIR mujoco/mujoco.h PATHS "${MUJOCO_ROOT}/include" NO_DEFAULT_PATH)
  file(GLOB _ahc_mj_libs "${MUJOCO_ROOT}/lib/libmujoco.so*")
  if(NOT AHC_MUJOCO_INCLUDE_DIR OR NOT _ahc_mj_libs)
    message(FATAL_ERROR "MUJOCO_ROOT=${MUJOCO_ROOT}: expected include/mujoco/mujoco.h and "
                        "lib/libmujoco.so*")
  endif()
  list(GET _ahc_mj_libs 0 AHC_MUJOCO_LIBRARY)
  set(AHC_MUJOCO_SOURCE "MUJOCO_ROOT")
  set(_ahc_mj_found TRUE)
endif()

if(NOT _ahc_mj_found)
  find_package(mujoco CONFIG QUIET)
  if(TARGET mujoco::mujoco)
    get_target_property(AHC_MUJOCO_LIBRARY mujoco::mujoco LOCATION)
    get_target_property(AHC_MUJOCO_INCLUDE_DIR mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
    set(AHC_MUJOCO_SOURCE "installed release (${mujoco_DIR})")
    set(_ahc_mj_found TRUE)
  endif()
endif()

if(NOT _ahc_mj_found)
  file(GLOB _ahc_mj_pkgs "${PROJECT_SOURCE_DIR}/.venv/lib/python3*/site-packages/mujoco")
  foreach(_pkg IN LISTS _ahc_mj_pkgs)
    file(GLOB _ahc_mj_libs "${_pkg}/libmujoco.so.*")
    if(_ahc_mj_libs AND EXISTS "${_pkg}/include/mujoco/mujoco.h")
      list(GET _ahc_mj_libs 0 AHC_MUJOCO_LIBRARY)
      set(AHC_MUJOCO_INCLUDE_DIR "${_pkg}/include")
      set(AHC_MUJOCO_SOURCE "wheel in .venv (${_pkg})")
      set(_ahc_mj_found TRUE)
      break()
    endif()
  endforeach()
endif()

if(NOT _ahc_mj_found)
  message(FATAL_ERROR "MuJoCo not found: run scripts/bootstrap (installs the wheel into .venv), "
                      "or pass -DMUJOCO_ROOT=<release dir>.")
endif()

file(STRINGS "${AHC_MUJOCO_INCLUDE_DIR}/mujoco/mujoco.h" _ahc_mj_ver REGEX "#define mjVERSION_HEADER")
string(REGEX REPLACE ".*mjVERSION_HEADER ([0-9]+).*" "\\1" AHC_MUJOCO_VERSION_HEADER "${_ahc_mj_ver}")
if(AHC_MUJOCO_VERSION_HEADER LESS 300)
  message(FATAL_ERROR "MuJoCo ${AHC_MUJOCO_VERSION_HEADER} is too old: the engine-plugin API "
                      "needs 3.x or newer.")
endif()
message(STATUS "MuJoCo ${AHC_MUJOCO_VERSION_HEADER} from ${AHC_MUJOCO_SOURCE}: ${AHC_MUJOCO_LIBRARY}")

get_filename_component(AHC_MUJOCO_LIBDIR "${AHC_MUJOCO_LIBRARY}" DIRECTORY)
add_library(ahc::mujoco SHARED IMPORTED)
set_target_properties(ahc::mujoco PROPERTIES
  IMPORTED_LOCATION "${AHC_MUJOCO_LIBRARY}"
  IMPORTED_NO_SONAME FALSE
  INTERFACE_INCLUDE_DIRECTORIES "${AHC_MUJOCO_INCLUDE_DIR}")
