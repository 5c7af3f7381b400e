cmake_minimum_required(VERSION 3.22)
project(ahc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
option(AHC_FUZZ "build the tests/fuzz targets as libFuzzer binaries (clang; scripts/fuzz)" OFF)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
# No -ffast-math: bit-identical results across runs and threads matter more than speed.
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
include(FindAhcMuJoCo)
include(Daqp)
# Relocatable: libmujoco is copied next to the plugin, and binaries find both through a relative
# RPATH (never LD_LIBRARY_PATH, never a build path): bin/ and lib/ can move together (the Ray
# engine ships them to its workers).
file(COPY "${AHC_MUJOCO_LIBRARY}" DESTINATION "${PROJECT_BINARY_DIR}/lib")
set(CMAKE_BUILD_WITH_INSTALL_RPATH ON)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../lib;$ORIGIN")

enable_testing()
add_subdirectory(src/core)
add_subdirectory(plugin)
add_subdirectory(src/app)
add_subdirectory(tests)
