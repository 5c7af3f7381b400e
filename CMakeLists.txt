cmake_minimum_required(VERSION 3.22)
project(ahc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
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
# Binaries find libmujoco through their RPATH, never LD_LIBRARY_PATH.
set(CMAKE_BUILD_RPATH "${AHC_MUJOCO_LIBDIR}")
set(CMAKE_INSTALL_RPATH "$ORIGIN")

enable_testing()
add_subdirectory(src/core)
add_subdirectory(plugin)
add_subdirectory(src/app)
add_subdirectory(tests)
