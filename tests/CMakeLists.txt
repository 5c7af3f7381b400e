find_package(GTest REQUIRED)
include(GoogleTest)

# Core: MuJoCo-free, links nothing from MuJoCo.
add_executable(core_test core_test.cc hydraulics_core_test.cc double_integrator_test.cc
  predictor_test.cc water_test.cc vessel_motion_test.cc)
target_link_libraries(core_test PRIVATE ahc_core ahc_study GTest::gtest_main)
target_compile_definitions(core_test PRIVATE AHC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(core_test PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(core_test DISCOVERY_TIMEOUT 60)

# Tests that load build/lib/libahc_plugin.so like any MuJoCo user would.
function(ahc_mujoco_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ahc_app GTest::gtest_main Threads::Threads)
  add_dependencies(${name} ahc_plugin ahc)
  target_compile_definitions(${name} PRIVATE AHC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             AHC_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "AHC_PLUGIN_LIB=$<TARGET_FILE:ahc_plugin>")
endfunction()
ahc_mujoco_test(plugin_test)
ahc_mujoco_test(app_test)
ahc_mujoco_test(cylinder_test)
ahc_mujoco_test(controller_test)
ahc_mujoco_test(mru_test)
ahc_mujoco_test(startup_test)
ahc_mujoco_test(rope_test)
ahc_mujoco_test(hydro_test)
ahc_mujoco_test(campaign_test)
ahc_mujoco_test(hardening_test)
ahc_mujoco_test(fault_test)
ahc_mujoco_test(six_dof_test)
ahc_mujoco_test(validity_test)
ahc_mujoco_test(output_test)
# SMOPA and the MRU step allocate nothing once configured: counts every malloc of the process,
# so not under ASan (which owns malloc there).
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  ahc_mujoco_test(alloc_test)
endif()

# Benchmark: prints figures, never a pass/fail test. Run: build/bin/ahc_bench
add_executable(ahc_bench bench.cc)
target_link_libraries(ahc_bench PRIVATE ahc_app)
target_include_directories(ahc_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(ahc_bench PRIVATE AHC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Python (.venv): the example script and the plugin's loading. Not in a sanitizer build (its
# plugin library needs the sanitizer runtime, which the venv's python lacks).
function(ahc_python_test name script)
  add_test(NAME ${name} COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python
           ${PROJECT_SOURCE_DIR}/${script})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT
    "AHC_PLUGIN_LIB=$<TARGET_FILE:ahc_plugin>;AHC_BIN=$<TARGET_FILE:ahc>")
endfunction()
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  ahc_python_test(Python.Example python/examples/quickstart.py)
  ahc_python_test(Python.PluginLoading tests/python/test_loading.py)
  ahc_python_test(Python.Report tests/python/test_report.py)
  ahc_python_test(Python.SimulationError tests/python/test_failure.py)
  ahc_python_test(Python.BadInputs tests/python/test_bad_inputs.py)
  ahc_python_test(Python.RolesInARenamedScene tests/python/test_roles.py)
  ahc_python_test(Python.PaperMapIsTrue tests/python/test_paper_map.py)
  ahc_python_test(Python.DocLinksResolve tests/python/test_doc_links.py)
  # The viewers need a display: a virtual one (Debian's xvfb; scripts/bootstrap installs it).
  add_test(NAME Python.Viewer COMMAND xvfb-run -a -s "-screen 0 1920x1080x24"
           ${PROJECT_SOURCE_DIR}/.venv/bin/python ${PROJECT_SOURCE_DIR}/tests/python/test_viewer.py)
  set_tests_properties(Python.Viewer PROPERTIES ENVIRONMENT
    "AHC_PLUGIN_LIB=$<TARGET_FILE:ahc_plugin>;AHC_BIN=$<TARGET_FILE:ahc>" TIMEOUT 600)
  set_tests_properties(Python.Viewer Python.Report PROPERTIES LABELS slow)
endif()

# After every gtest_discover_tests above: their include files define the tests this one labels.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/slow_labels.cmake)

# Fuzz targets (tests/fuzz): in every build, replayed over their seed corpus and the crashing
# inputs found (Fuzz.Replay.*); with AHC_FUZZ=ON (scripts/fuzz, clang), libFuzzer binaries.
foreach(t scenario heave_csv plugin_config)
  if(AHC_FUZZ)
    add_executable(fuzz_${t} fuzz/fuzz_${t}.cc)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} fuzz/fuzz_${t}.cc fuzz/replay_main.cc)
    add_test(NAME Fuzz.Replay.${t} COMMAND fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${t}
             ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/crashes/${t})
  endif()
  target_link_libraries(fuzz_${t} PRIVATE ahc_app)
  target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(fuzz_${t} PRIVATE AHC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             AHC_PLUGIN_LIBRARY="$<TARGET_FILE:ahc_plugin>")
  add_dependencies(fuzz_${t} ahc_plugin)
endforeach()
