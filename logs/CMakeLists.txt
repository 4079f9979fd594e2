# logs/: recorded flight logs: the PX4 ULog reader, CSV log tables, and the importer that turns a
# ULog, a CSV folder (ALFA) or a CSV into a helisim-style log through a map. Knows nothing of the
# simulator or the FDI.
file(GLOB HELISIM_LOGS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(helisim_logs STATIC ${HELISIM_LOGS_SOURCES})
target_include_directories(helisim_logs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(helisim_logs PUBLIC helisim_common helisim_common_yaml Eigen3::Eigen)
target_compile_options(helisim_logs PRIVATE ${HELISIM_WARNINGS})
