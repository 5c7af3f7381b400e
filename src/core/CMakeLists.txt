# The MuJoCo-free core. It gets no MuJoCo include path, so a stray <mujoco/...> include fails.
add_library(ahc_core STATIC
  params.cc
  sea_state.cc
  spectrum.cc
  cable.cc
  friction.cc
  hydraulics.cc
  controller.cc
)
target_include_directories(ahc_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ahc_core PUBLIC Eigen3::Eigen)
set_target_properties(ahc_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
