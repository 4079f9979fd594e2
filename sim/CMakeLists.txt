# sim/: the closed loop and its components: the loop's stages over one per-tick signals struct, the
# SUNDIALS wrapper, wind, navigation, controller, manoeuvres, scenario loading, the log schema, and
# the Bullet world behind the interfaces dynamics (contact) and sensors (sonar ray) declare.
file(GLOB HELISIM_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(helisim_sim STATIC ${HELISIM_SIM_SOURCES})
target_include_directories(helisim_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(helisim_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(helisim_sim PUBLIC helisim_sensors helisim_dynamics helisim_fdi_io helisim_common_yaml
  PRIVATE SUNDIALS::arkode_shared SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared ${BULLET_LIBRARIES})
target_compile_options(helisim_sim PRIVATE ${HELISIM_WARNINGS})
