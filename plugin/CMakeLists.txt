# libahc_plugin.so: the MuJoCo adapter. Holds the core statically and needs only libmujoco and the
# C/C++ runtime, so it can be dropped into a MuJoCo release's mujoco_plugin/ folder.
# Strict config reading, shared with the app (its metrics read the controller's and the
# cylinder's config through the same declarations).
add_library(ahc_plugin_config STATIC config.cc)
target_include_directories(ahc_plugin_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ahc_plugin_config PUBLIC ahc_core ahc::mujoco)
set_target_properties(ahc_plugin_config PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(ahc_plugin SHARED
  register.cc
  vessel/vessel.cc
  cable/cable.cc
  cable/rope.cc
  sensor/heave.cc
  hydraulics/cylinder.cc
  hydraulics/cylinder_sensor.cc
  control/controller.cc
  winch/winch.cc
  water/water.cc
)
target_include_directories(ahc_plugin PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ahc_plugin PRIVATE ahc_plugin_config ahc_core ahc::mujoco)
set_target_properties(ahc_plugin PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
target_link_options(ahc_plugin PRIVATE -Wl,--as-needed -Wl,--exclude-libs,ALL)
# Every symbol resolved at link time; not in a clang sanitizer (fuzz) build, whose shared objects
# take the sanitizer runtime from the executable that loads them.
if(NOT AHC_FUZZ)
  target_link_options(ahc_plugin PRIVATE -Wl,--no-undefined)
endif()
