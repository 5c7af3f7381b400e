# The MuJoCo-free core, one folder per domain: base (parameters, state layout, run validity), sea
# (sea states, spectra, vessel motion, water and its loads), rope (ropes, winch, swing, fatigue),
# hydraulics (cylinder, valve, friction), sensing (MRU, heave prediction), control (VS law,
# planner, valve-gain estimate, faults), studies (the offline optimum, the double integrator).
# Includes run one way: rope -> sea -> base, control -> base; nothing includes upward. It gets
# no MuJoCo include path, so a stray <mujoco/...> include fails.
add_library(ahc_core STATIC
  base/params.cc
  base/validity.cc
  sea/hydrodynamics.cc
  sea/sea_state.cc
  sea/spectrum.cc
  sea/vessel_motion.cc
  sea/water.cc
  rope/cable.cc
  rope/fatigue.cc
  rope/pendulum.cc
  rope/winch.cc
  rope/wire_rope.cc
  hydraulics/friction.cc
  hydraulics/hydraulics.cc
  sensing/predictor.cc
  control/controller.cc
  control/faults.cc
  control/planner.cc
  control/valve_gain.cc
)
target_include_directories(ahc_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ahc_core PUBLIC Eigen3::Eigen PRIVATE ahc::daqp)
set_target_properties(ahc_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Paper section III study: needs Ipopt (a maintained NLP/QP solver, Debian coinor-libipopt-dev).
# Kept out of ahc_core so that libahc_plugin.so never links it.
# (Linked as the shared library alone: it carries its own LAPACK/MUMPS dependencies.)
find_library(IPOPT_LIBRARY ipopt REQUIRED)
find_path(IPOPT_INCLUDE_DIR IpStdCInterface.h PATH_SUFFIXES coin coin-or REQUIRED)
add_library(ahc_study STATIC studies/double_integrator.cc studies/ideal.cc)
target_include_directories(ahc_study PRIVATE ${IPOPT_INCLUDE_DIR})
target_compile_definitions(ahc_study PRIVATE HAVE_CSTDDEF)
target_link_libraries(ahc_study PUBLIC ahc_core ${IPOPT_LIBRARY})
