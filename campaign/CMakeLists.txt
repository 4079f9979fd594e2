# campaign/: studies over many runs or logs: Monte Carlo campaigns on threads and MPI ranks, their
# journal, reports and HDF5 training export, the FDI on recorded logs (replay), and the Kalman
# baseline built from the simulator's own linearization. MPI and HDF5 are linked here, privately:
# nothing that flies one run links them.
file(GLOB HELISIM_CAMPAIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM HELISIM_CAMPAIGN_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/hdf5_module.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/mpi_module.cpp)
add_library(helisim_campaign STATIC ${HELISIM_CAMPAIGN_SOURCES})
target_include_directories(helisim_campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(helisim_campaign PUBLIC helisim_sim helisim_logs PRIVATE helisim_module)
target_compile_options(helisim_campaign PRIVATE ${HELISIM_WARNINGS})
# where a log campaign finds the import maps without logs.maps (as `helisim import`)
target_compile_definitions(helisim_campaign PRIVATE HELISIM_DEFAULT_MAPS_DIR="${PROJECT_SOURCE_DIR}/scenarios/maps")
# Open MPI (initialised only under mpirun) and HDF5 (training export) are shared modules next to
# the helisim executable, loaded only when used (common/module.h): libhelisim_mpi.so under mpirun,
# libhelisim_hdf5.so on the first export.
find_package(MPI REQUIRED COMPONENTS CXX)
# HDF5's C API found by hand (FindHDF5 needs the C language enabled): Debian's serial
# libhdf5-dev, else the Open MPI build that libsundials-dev pulls in
find_path(HELISIM_HDF5_INCLUDE_DIR hdf5.h PATH_SUFFIXES hdf5/serial hdf5/openmpi REQUIRED)
find_library(HELISIM_HDF5_LIBRARY NAMES hdf5_serial hdf5 hdf5_openmpi REQUIRED)
add_library(helisim_hdf5 MODULE hdf5_module.cpp)
target_include_directories(helisim_hdf5 PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(helisim_hdf5 SYSTEM PRIVATE ${HELISIM_HDF5_INCLUDE_DIR})
target_link_libraries(helisim_hdf5 PRIVATE ${HELISIM_HDF5_LIBRARY})
add_library(helisim_mpi MODULE mpi_module.cpp)
target_include_directories(helisim_mpi PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(helisim_mpi PRIVATE MPI::MPI_CXX Eigen3::Eigen)
foreach(m helisim_hdf5 helisim_mpi)
  target_compile_options(${m} PRIVATE ${HELISIM_WARNINGS})
  set_target_properties(${m} PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
  install(TARGETS ${m} LIBRARY DESTINATION lib/helisim)
endforeach()
add_dependencies(helisim_campaign helisim_hdf5 helisim_mpi)
