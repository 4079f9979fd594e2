# libFuzzer targets, one per reader of user input (HELISIM_BUILD_FUZZ=ON, clang; the whole build is
# then instrumented with ASan, UBSan and libFuzzer's coverage):
#   cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++ -DHELISIM_BUILD_FUZZ=ON
#   cmake --build build-asan --target scenario_fuzz
#   build-asan/fuzz/scenario_fuzz -max_total_time=1200 CORPUS build-asan/fuzz/seeds/scenario
# Each target's seed corpus is made of the shipped files of its format (build-asan/fuzz/seeds/<name>,
# gathered at configure time). `fuzz_smoke_<name>` (ctest) runs each for a few seconds.
set(HELISIM_FUZZ_SMOKE_SECONDS 4 CACHE STRING "seconds of each fuzz target's smoke run (ctest)")

function(helisim_fuzz name)
  cmake_parse_arguments(F "" "" "LIBS;SEEDS" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_include_directories(${name}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name}_fuzz PRIVATE ${F_LIBS})
  target_compile_definitions(${name}_fuzz PRIVATE HELISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds/${name})
  file(REMOVE_RECURSE ${seeds})
  file(MAKE_DIRECTORY ${seeds})
  foreach(pattern ${F_SEEDS})
    file(GLOB files ${PROJECT_SOURCE_DIR}/${pattern})
    file(COPY ${files} DESTINATION ${seeds})
  endforeach()
  if(HELISIM_BUILD_TESTS)
    add_test(NAME fuzz_smoke_${name}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh $<TARGET_FILE:${name}_fuzz> ${seeds}
                     ${HELISIM_FUZZ_SMOKE_SECONDS})
    set_tests_properties(fuzz_smoke_${name} PROPERTIES TIMEOUT 300 LABELS fuzz)
  endif()
endfunction()

helisim_fuzz(ulog LIBS helisim_logs SEEDS tests/fuzz_seeds/ulog/*)
helisim_fuzz(csv_log LIBS helisim_logs SEEDS tests/fuzz_seeds/csv/*)
helisim_fuzz(log_map LIBS helisim_logs SEEDS scenarios/maps/*.yaml)
helisim_fuzz(model LIBS helisim_fdi_io SEEDS tests/fuzz_seeds/model/*.yaml scenarios/banks/okid.yaml)
helisim_fuzz(thresholds LIBS helisim_fdi_io SEEDS scenarios/banks/*.thresholds.yaml)
helisim_fuzz(fdi_config LIBS helisim_sim SEEDS scenarios/banks/monitor.yaml)
helisim_fuzz(scenario LIBS helisim_sim SEEDS scenarios/*.yaml scenarios/examples/*.yaml)
helisim_fuzz(campaign LIBS helisim_campaign SEEDS scenarios/campaigns/*.yaml scenarios/paper/*.yaml)
