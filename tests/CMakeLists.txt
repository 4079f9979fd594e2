# One executable per folder, mirroring the source tree; each *_test.cpp in a folder joins it.
function(helisim_test_dir dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  if(NOT srcs)
    return()
  endif()
  set(name ${dir}_tests)
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    HELISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HELISIM_BINARY="$<TARGET_FILE:helisim>")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

helisim_test_dir(common helisim_common helisim_common_yaml)
helisim_test_dir(dynamics helisim_dynamics)
helisim_test_dir(fdi helisim_fdi helisim_fdi_io)
helisim_test_dir(sensors helisim_sensors)
helisim_test_dir(logs helisim_logs)
helisim_test_dir(sim helisim_sim)

# The sanitizer build (HELISIM_SANITIZE, scripts/setup.sh test): the suites above cover every reader of
# user input (common: YAML, CSV; fdi: the FDI core and its model/bank/threshold files; logs: ULog, CSV
# logs, maps; sim: scenarios, the fdi: section, the closed loop) and the fuzz targets smoke-run.
# Left out: the campaign and command-line suites (they fly hundreds of runs through the same code, and
# through processes and MPI; 3-5x slower under ASan than the rest together), the allocation counter
# (it replaces malloc, as ASan does), the golden hashes (another compiler's last bits), the package,
# layering and format checks (no code of ours runs).
if(HELISIM_SANITIZE)
  add_custom_target(sanitize_suite)
  add_dependencies(sanitize_suite common_tests dynamics_tests fdi_tests sensors_tests logs_tests sim_tests)
  if(HELISIM_BUILD_FUZZ)
    add_dependencies(sanitize_suite ulog_fuzz csv_log_fuzz log_map_fuzz model_fuzz thresholds_fuzz fdi_config_fuzz
                     scenario_fuzz campaign_fuzz)
  endif()
  return()
endif()
helisim_test_dir(campaign helisim_campaign)
helisim_test_dir(tools helisim_cli helisim_opencv)
add_dependencies(tools_tests helisim)  # the CLI tests run the built binary
# FdiMonitor::Step allocates nothing: an executable of its own, since it replaces malloc to count
add_executable(fdi_no_alloc_tests fdi/no_alloc/monitor_no_alloc_test.cpp)
target_link_libraries(fdi_no_alloc_tests PRIVATE helisim_fdi GTest::gtest GTest::gtest_main)
target_include_directories(fdi_no_alloc_tests PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(fdi_no_alloc_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

# The installed fdi package links into a project of its own (docs/fdi.md, "Using fdi/ in flight software").
add_test(NAME fdi_package_find_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/run_package_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(fdi_package_find_package PROPERTIES TIMEOUT 300)
# the campaign tests read the HDF5 export back through HDF5's C API
target_include_directories(campaign_tests SYSTEM PRIVATE ${HELISIM_HDF5_INCLUDE_DIR})
target_link_libraries(campaign_tests PRIVATE ${HELISIM_HDF5_LIBRARY})
target_include_directories(tools_tests SYSTEM PRIVATE ${HELISIM_HDF5_INCLUDE_DIR})
target_link_libraries(tools_tests PRIVATE ${HELISIM_HDF5_LIBRARY})

# The layering rule (tests/layering/check_layering.cmake): no room includes a header of a room it
# may not use; and the check itself fails on a tree that breaks the rule.
add_test(NAME layering_forbidden_includes
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layering.cmake)
add_test(NAME layering_check_catches_a_violation
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/layering/fixture -DMIN_FILES=1
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layering.cmake)
set_tests_properties(layering_check_catches_a_violation PROPERTIES
  PASS_REGULAR_EXPRESSION "2 forbidden include\\(s\\):.*dynamics/vehicle.cpp:4: #include \"sensors/rng.h\".*fdi/monitor.h:3: #include \"sim/run.h\"")

# The tree is formatted by .clang-format (skipped where clang-format is not installed).
add_test(NAME format_clang_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format_clang_format PROPERTIES SKIP_RETURN_CODE 77)

# Golden outputs of the default scenario, the FDI example and the quick campaign (tests/golden/).
add_test(NAME golden_outputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden.sh $<TARGET_FILE:helisim> ${PROJECT_SOURCE_DIR})
set_tests_properties(golden_outputs PROPERTIES TIMEOUT 300)
