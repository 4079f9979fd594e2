# libFuzzer target for the ULog reader (HELISIM_BUILD_FUZZ=ON; needs clang:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DHELISIM_BUILD_FUZZ=ON
#   cmake --build build-fuzz --target ulog_fuzz
#   build-fuzz/fuzz/ulog_fuzz -max_len=70000 CORPUS_DIR SEED_DIR
# The reader (and the number formatting it uses) is compiled into the target itself, with the fuzzer and
# sanitizer instrumentation.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HELISIM_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
add_executable(ulog_fuzz ulog_fuzz.cpp ${PROJECT_SOURCE_DIR}/logs/ulog.cpp ${PROJECT_SOURCE_DIR}/common/format.cpp)
target_include_directories(ulog_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(ulog_fuzz PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(ulog_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
