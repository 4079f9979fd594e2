# fdi/: identification and fault detection. The core (helisim_fdi) depends on Eigen and common/'s
# dependency-free part only, so that it can be built alone for flight software (HELISIM_FDI_ONLY);
# fdi/io (helisim_fdi_io) adds the model, bank and thresholds files (through common/'s YAML reader).
#
# Installed as a CMake package: find_package(helisim) gives helisim::fdi (and helisim::fdi_io when it
# was built) with helisim::common, headers under <prefix>/include/helisim/ included as
# "fdi/monitor.h".
set(HELISIM_FDI_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
file(GLOB HELISIM_FDI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB HELISIM_FDI_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
file(GLOB HELISIM_FDI_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
file(GLOB HELISIM_FDI_IO_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.h)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

add_library(helisim_fdi STATIC ${HELISIM_FDI_SOURCES})
target_include_directories(helisim_fdi PUBLIC $<BUILD_INTERFACE:${HELISIM_FDI_ROOT}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/helisim>)
target_link_libraries(helisim_fdi PUBLIC helisim_common Eigen3::Eigen)
target_compile_options(helisim_fdi PRIVATE ${HELISIM_WARNINGS})
set_target_properties(helisim_fdi PROPERTIES EXPORT_NAME fdi POSITION_INDEPENDENT_CODE ON)
add_library(helisim::fdi ALIAS helisim_fdi)
install(TARGETS helisim_fdi EXPORT helisimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${HELISIM_FDI_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/helisim/fdi)
set(HELISIM_HAS_FDI_IO OFF)

if(NOT HELISIM_FDI_ONLY)
  find_package(yaml-cpp REQUIRED)
  add_library(helisim_fdi_io STATIC ${HELISIM_FDI_IO_SOURCES})
  target_include_directories(helisim_fdi_io PUBLIC $<BUILD_INTERFACE:${HELISIM_FDI_ROOT}>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/helisim>)
  target_link_libraries(helisim_fdi_io PUBLIC helisim_fdi helisim_common_yaml)
  target_compile_options(helisim_fdi_io PRIVATE ${HELISIM_WARNINGS})
  set_target_properties(helisim_fdi_io PROPERTIES EXPORT_NAME fdi_io POSITION_INDEPENDENT_CODE ON)
  add_library(helisim::fdi_io ALIAS helisim_fdi_io)
  install(TARGETS helisim_fdi_io EXPORT helisimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES ${HELISIM_FDI_IO_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/helisim/fdi/io)
  set(HELISIM_HAS_FDI_IO ON)
endif()

install(EXPORT helisimTargets NAMESPACE helisim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/helisim)
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/helisimConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/helisimConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/helisim)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/helisimConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/helisimConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/helisimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/helisim)
