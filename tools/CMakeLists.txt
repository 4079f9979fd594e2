# tools/: the plotting library and the `helisim` command line. Only tools/ decides exit codes.
add_library(helisim_plot STATIC plot.cpp)
target_include_directories(helisim_plot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(helisim_plot PUBLIC helisim_common PRIVATE helisim_opencv)
target_compile_options(helisim_plot PRIVATE ${HELISIM_WARNINGS})

file(GLOB HELISIM_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM HELISIM_TOOL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/plot.cpp)
add_library(helisim_cli STATIC ${HELISIM_TOOL_SOURCES})
target_include_directories(helisim_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(helisim_cli PUBLIC helisim_campaign helisim_logs helisim_sim helisim_fdi_io helisim_plot CLI11::CLI11)
target_compile_options(helisim_cli PRIVATE ${HELISIM_WARNINGS})
target_compile_definitions(helisim_cli PUBLIC HELISIM_VERSION="${PROJECT_VERSION}")
# where `helisim import` finds its shipped maps without --maps-dir or HELISIM_MAPS_DIR
target_compile_definitions(helisim_cli PRIVATE HELISIM_DEFAULT_MAPS_DIR="${PROJECT_SOURCE_DIR}/scenarios/maps")

add_executable(helisim main.cpp)
target_link_libraries(helisim PRIVATE helisim_cli)
target_compile_options(helisim PRIVATE ${HELISIM_WARNINGS})
install(TARGETS helisim RUNTIME DESTINATION bin)
