# sensors/: measurement models, noise, the fault injector, and the project's RNG (depends on dynamics/ and
# common/'s formatting).
file(GLOB HELISIM_SENSORS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(helisim_sensors STATIC ${HELISIM_SENSORS_SOURCES})
target_include_directories(helisim_sensors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(helisim_sensors PUBLIC helisim_dynamics helisim_common)
target_compile_options(helisim_sensors PRIVATE ${HELISIM_WARNINGS})
