find_package(GTest REQUIRED)
include(GoogleTest)

# Core: MuJoCo-free, links nothing from MuJoCo.
add_executable(core_test core_test.cc hydraulics_core_test.cc double_integrator_test.cc
  predictor_test.cc)
target_link_libraries(core_test PRIVATE ahc_core ahc_study GTest::gtest_main)
gtest_discover_tests(core_test DISCOVERY_TIMEOUT 60)

# Plugin and scene tests load build/lib/libahc_plugin.so like any MuJoCo user would.
add_executable(plugin_test plugin_test.cc)
target_link_libraries(plugin_test PRIVATE ahc_app GTest::gtest_main Threads::Threads)
add_dependencies(plugin_test ahc_plugin)
target_compile_definitions(plugin_test PRIVATE
  AHC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AHC_PLUGIN_PATH="$<TARGET_FILE:ahc_plugin>")
gtest_discover_tests(plugin_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "AHC_PLUGIN_LIB=$<TARGET_FILE:ahc_plugin>")

add_executable(app_test app_test.cc)
target_link_libraries(app_test PRIVATE ahc_app GTest::gtest_main)
add_dependencies(app_test ahc_plugin ahc)
target_compile_definitions(app_test PRIVATE
  AHC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AHC_BINARY_DIR="${PROJECT_BINARY_DIR}")
gtest_discover_tests(app_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "AHC_PLUGIN_LIB=$<TARGET_FILE:ahc_plugin>")

# Benchmark: prints figures, never a pass/fail test. Run: AHC_PLUGIN_LIB=build/lib/libahc_plugin.so build/bin/ahc_bench
add_executable(ahc_bench bench.cc)
target_link_libraries(ahc_bench PRIVATE ahc_app)
target_compile_definitions(ahc_bench PRIVATE AHC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(cylinder_test cylinder_test.cc)
target_link_libraries(cylinder_test PRIVATE ahc_app GTest::gtest_main)
add_dependencies(cylinder_test ahc_plugin)
target_compile_definitions(cylinder_test PRIVATE AHC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(cylinder_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "AHC_PLUGIN_LIB=$<TARGET_FILE:ahc_plugin>")

add_executable(controller_test controller_test.cc)
target_link_libraries(controller_test PRIVATE ahc_app GTest::gtest_main)
add_dependencies(controller_test ahc_plugin)
target_compile_definitions(controller_test PRIVATE AHC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(controller_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "AHC_PLUGIN_LIB=$<TARGET_FILE:ahc_plugin>")

add_executable(mru_test mru_test.cc)
target_link_libraries(mru_test PRIVATE ahc_app GTest::gtest_main)
add_dependencies(mru_test ahc_plugin)
target_compile_definitions(mru_test PRIVATE AHC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(mru_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "AHC_PLUGIN_LIB=$<TARGET_FILE:ahc_plugin>")
