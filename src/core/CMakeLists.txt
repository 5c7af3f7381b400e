# The MuJoCo-free core. It gets no MuJoCo include path, so a stray <mujoco/...> include fails.
add_library(ahc_core STATIC
  params.cc
  sea_state.cc
  vessel_motion.cc
  spectrum.cc
  cable.cc
  pendulum.cc
  validity.cc
  wire_rope.cc
  winch.cc
  water.cc
  hydrodynamics.cc
  fatigue.cc
  friction.cc
  faults.cc
  hydraulics.cc
  controller.cc
  valve_gain.cc
  predictor.cc
  planner.cc
)
target_include_directories(ahc_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ahc_core PUBLIC Eigen3::Eigen PRIVATE ahc::daqp)
set_target_properties(ahc_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Paper section III study: needs Ipopt (a maintained NLP/QP solver, Debian coinor-libipopt-dev).
# Kept out of ahc_core so that libahc_plugin.so never links it.
# (Linked as the shared library alone: it carries its own LAPACK/MUMPS dependencies.)
find_library(IPOPT_LIBRARY ipopt REQUIRED)
find_path(IPOPT_INCLUDE_DIR IpStdCInterface.h PATH_SUFFIXES coin coin-or REQUIRED)
add_library(ahc_study STATIC double_integrator.cc ideal.cc)
target_include_directories(ahc_study PRIVATE ${IPOPT_INCLUDE_DIR})
target_compile_definitions(ahc_study PRIVATE HAVE_CSTDDEF)
target_link_libraries(ahc_study PUBLIC ahc_core ${IPOPT_LIBRARY})
