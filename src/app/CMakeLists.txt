# The command line and its library (runner, renderer, metrics). These may use MuJoCo.
find_package(yaml-cpp REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)

# The version `ahc --version` prints and metrics.json records: the project's, and git describe at
# configure time, in a generated source of its own (a define on the targets would recompile every
# source of ahc_app at each commit).
execute_process(COMMAND git describe --always --dirty WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE AHC_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE AHC_GIT_RESULT)
if(NOT AHC_GIT_RESULT EQUAL 0)
  set(AHC_GIT_DESCRIBE "nogit")
endif()
set(AHC_VERSION_STRING "${PROJECT_VERSION}+${AHC_GIT_DESCRIBE}")
configure_file(version.cc.in ${CMAKE_CURRENT_BINARY_DIR}/version.cc @ONLY)

add_library(ahc_app STATIC
  scenario.cc
  model.cc
  metrics.cc
  roles.cc
  renderer.cc
  case.cc
  monitor.cc
  output.cc
  campaign.cc
  runner.cc
  params_cmd.cc
  study.cc
  predict_cmd.cc
  prediction_study.cc
  lowering_study.cc
  splash_study.cc
  resolved.cc
  bench_cmd.cc
  ${CMAKE_CURRENT_BINARY_DIR}/version.cc
)
target_include_directories(ahc_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ahc_app PUBLIC ahc_core ahc_study ahc_plugin_config ahc::mujoco yaml-cpp
                      tinyxml2::tinyxml2
                      nlohmann_json::nlohmann_json PNG::PNG ${OSMESA_LIBRARY})

add_executable(ahc main.cc)
target_link_libraries(ahc PRIVATE ahc_app CLI11::CLI11)
add_dependencies(ahc ahc_plugin)
