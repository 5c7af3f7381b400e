# DAQP (a dense dual active-set QP solver, MIT) from the sources scripts/bootstrap puts in
# .deps/daqp-<version>/ (pinned in scripts/requirements-src.txt). Defines the static target
# ahc::daqp. Compiled without DAQP's -ffast-math style flags: results must be bit-identical.
file(STRINGS "${PROJECT_SOURCE_DIR}/scripts/requirements-src.txt" _ahc_daqp_pin REGEX "^daqp==")
string(REGEX REPLACE "^daqp==" "" AHC_DAQP_VERSION "${_ahc_daqp_pin}")
set(AHC_DAQP_DIR "${PROJECT_SOURCE_DIR}/.deps/daqp-${AHC_DAQP_VERSION}/csrc" CACHE PATH
    "DAQP C sources (csrc of its source distribution)")
if(NOT EXISTS "${AHC_DAQP_DIR}/include/api.h")
  message(FATAL_ERROR "DAQP sources not found in ${AHC_DAQP_DIR}: run scripts/bootstrap")
endif()
file(GLOB _ahc_daqp_src "${AHC_DAQP_DIR}/src/*.c")
add_library(ahc_daqp STATIC ${_ahc_daqp_src})
target_include_directories(ahc_daqp SYSTEM PUBLIC "${AHC_DAQP_DIR}/include")
target_compile_options(ahc_daqp PRIVATE -w)
set_target_properties(ahc_daqp PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
target_link_libraries(ahc_daqp PUBLIC m)
add_library(ahc::daqp ALIAS ahc_daqp)
message(STATUS "DAQP ${AHC_DAQP_VERSION} from ${AHC_DAQP_DIR}")
