# libahc_plugin.so: the MuJoCo adapter. Holds the core statically and needs only libmujoco and the
# C/C++ runtime, so it can be dropped into a MuJoCo release's mujoco_plugin/ folder.
add_library(ahc_plugin SHARED
  register.cc
  config.cc
  vessel/vessel.cc
  cable/cable.cc
  sensor/heave.cc
  hydraulics/cylinder.cc
  hydraulics/cylinder_sensor.cc
  control/controller.cc
)
target_include_directories(ahc_plugin PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ahc_plugin PRIVATE ahc_core ahc::mujoco)
set_target_properties(ahc_plugin PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
target_link_options(ahc_plugin PRIVATE -Wl,--as-needed -Wl,--no-undefined -Wl,--exclude-libs,ALL)
