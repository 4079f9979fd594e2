# The layering rule, enforced: each room may include only its own headers and those of the rooms
# below it. Run by ctest (`layering_forbidden_includes`) as
#   cmake -DSOURCE_DIR=<top of the tree> -P tests/layering/check_layering.cmake
# and fails naming every file:line that includes a header of a room it may not use.
#
#   common     nothing of ours
#   dynamics   nothing of ours (the helicopter as a pure function)
#   sensors    dynamics, common
#   fdi        common (fdi/io: fdi too); nothing of the simulator
#   logs       common
#   sim        sensors, dynamics, fdi, common
#   campaign   sim, sensors, dynamics, fdi, logs, common
#   tools, python, bench, fuzz: any room
#   tests/<room>: what <room> may use, <room> itself, and tests/
cmake_minimum_required(VERSION 3.22)
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "pass -DSOURCE_DIR=<top of the tree>")
endif()

set(rooms common dynamics sensors fdi logs sim campaign tools python bench fuzz)
set(allowed_common common)
set(allowed_dynamics dynamics)
set(allowed_sensors sensors dynamics common)
set(allowed_fdi fdi common)
set(allowed_logs logs common)
set(allowed_sim sim sensors dynamics fdi common)
set(allowed_campaign campaign sim sensors dynamics fdi logs common)
set(allowed_tools ${rooms})
set(allowed_python ${rooms})
set(allowed_bench ${rooms})
set(allowed_fuzz ${rooms})

set(violations "")
set(checked 0)
foreach(room ${rooms} tests)
  file(GLOB_RECURSE files RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/${room}/*.h ${SOURCE_DIR}/${room}/*.cpp)
  foreach(f ${files})
    if(room STREQUAL "tests")
      string(REGEX MATCH "^tests/([a-z_]+)/" m "${f}")
      set(sub "${CMAKE_MATCH_1}")
      if(sub AND DEFINED allowed_${sub})
        set(ok ${allowed_${sub}} tests)
      else()
        set(ok ${rooms} tests)
      endif()
    else()
      set(ok ${allowed_${room}})
    endif()
    file(STRINGS ${SOURCE_DIR}/${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]+\"")
    file(STRINGS ${SOURCE_DIR}/${f} all_lines)
    math(EXPR checked "${checked} + 1")
    foreach(line ${lines})
      string(REGEX MATCH "\"([a-z_]+)/" m "${line}")
      set(target "${CMAKE_MATCH_1}")
      if(NOT target)
        continue()  # a header beside the file ("fdi_test_util.h")
      endif()
      list(FIND ok ${target} found)
      if(found EQUAL -1)
        list(FIND all_lines "${line}" idx)
        math(EXPR lineno "${idx} + 1")
        string(JOIN " " ok_text ${ok})
        list(APPEND violations "${f}:${lineno}: ${line} (a ${room} file may include only: ${ok_text})")
      endif()
    endforeach()
  endforeach()
endforeach()

if(NOT MIN_FILES)
  set(MIN_FILES 50)
endif()
if(checked LESS MIN_FILES)
  message(FATAL_ERROR "only ${checked} files found under ${SOURCE_DIR}: wrong SOURCE_DIR?")
endif()
if(violations)
  list(LENGTH violations n)
  string(REPLACE ";" "\n" text "${violations}")
  message(FATAL_ERROR "${n} forbidden include(s):\n${text}")
endif()
message(STATUS "layering: ${checked} files, no forbidden include")
