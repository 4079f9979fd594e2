# tools/: the plotting library and the `helisim` command line. Only tools/ decides exit codes.
# The renderer (plot.cpp, OpenCV) is a shared module loaded on the first plot (plot_loader.cpp,
# common/module.h): commands that draw nothing do not load OpenCV's codecs and the GIS libraries
# they bring. It sits next to the helisim executable (installed: <prefix>/lib/helisim).
add_library(helisim_plot_png MODULE plot.cpp)
target_include_directories(helisim_plot_png PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(helisim_plot_png PRIVATE helisim_common helisim_opencv)
target_compile_options(helisim_plot_png PRIVATE ${HELISIM_WARNINGS})
set_target_properties(helisim_plot_png PROPERTIES PREFIX "lib" OUTPUT_NAME helisim_plot_png
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
install(TARGETS helisim_plot_png LIBRARY DESTINATION lib/helisim)
add_library(helisim_plot STATIC plot_loader.cpp)
target_include_directories(helisim_plot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(helisim_plot PUBLIC helisim_common PRIVATE helisim_module)
target_compile_options(helisim_plot PRIVATE ${HELISIM_WARNINGS})
add_dependencies(helisim_plot helisim_plot_png)

file(GLOB HELISIM_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM HELISIM_TOOL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/plot.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/plot_loader.cpp)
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
