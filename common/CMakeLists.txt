# common/: the small room every other room may use: errors, exact number formatting, CSV (RFC 4180),
# whole-file and atomic writes, the control names (helisim_common, no dependency), and the one strict
# YAML reader every file format goes through (helisim_common_yaml, yaml-cpp).
include(GNUInstallDirs)
add_library(helisim_common STATIC csv.cpp file.cpp format.cpp)
target_include_directories(helisim_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/helisim>)
target_compile_options(helisim_common PRIVATE ${HELISIM_WARNINGS})
set_target_properties(helisim_common PROPERTIES EXPORT_NAME common POSITION_INDEPENDENT_CODE ON)
add_library(helisim::common ALIAS helisim_common)
install(TARGETS helisim_common EXPORT helisimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES controls.h csv.h errors.h file.h format.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/helisim/common)

if(NOT HELISIM_FDI_ONLY)
  find_package(yaml-cpp REQUIRED)
  add_library(helisim_common_yaml STATIC yaml.cpp)
  target_include_directories(helisim_common_yaml PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/helisim>)
  target_link_libraries(helisim_common_yaml PUBLIC helisim_common yaml-cpp)
  target_compile_options(helisim_common_yaml PRIVATE ${HELISIM_WARNINGS})
  set_target_properties(helisim_common_yaml PROPERTIES EXPORT_NAME common_yaml POSITION_INDEPENDENT_CODE ON)
  add_library(helisim::common_yaml ALIAS helisim_common_yaml)
  install(TARGETS helisim_common_yaml EXPORT helisimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES yaml.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/helisim/common)

  # the loader of the optional shared modules (the PNG renderer, the HDF5 writer): not installed,
  # flight software has no use for it
  add_library(helisim_module STATIC module.cpp)
  target_include_directories(helisim_module PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(helisim_module PUBLIC helisim_common ${CMAKE_DL_LIBS})
  target_compile_options(helisim_module PRIVATE ${HELISIM_WARNINGS})
  # where the test programs find the modules in the build tree
  target_compile_definitions(helisim_module PRIVATE HELISIM_MODULE_BUILD_DIR="${PROJECT_BINARY_DIR}/tools")
endif()
