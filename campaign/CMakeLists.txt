# campaign/: studies over many runs or logs: Monte Carlo campaigns on threads and MPI ranks, their
# journal, reports and HDF5 training export, the FDI on recorded logs (replay), and the Kalman
# baseline built from the simulator's own linearization. MPI and HDF5 are linked here, privately:
# nothing that flies one run links them.
file(GLOB HELISIM_CAMPAIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(helisim_campaign STATIC ${HELISIM_CAMPAIGN_SOURCES})
target_include_directories(helisim_campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(helisim_campaign PUBLIC helisim_sim helisim_logs)
target_compile_options(helisim_campaign PRIVATE ${HELISIM_WARNINGS})
# Open MPI (initialised only under mpirun) and HDF5 (training export)
find_package(MPI REQUIRED COMPONENTS CXX)
# HDF5's C API found by hand (FindHDF5 needs the C language enabled): Debian's serial
# libhdf5-dev, else the Open MPI build that libsundials-dev pulls in
find_path(HELISIM_HDF5_INCLUDE_DIR hdf5.h PATH_SUFFIXES hdf5/serial hdf5/openmpi REQUIRED)
find_library(HELISIM_HDF5_LIBRARY NAMES hdf5_serial hdf5 hdf5_openmpi REQUIRED)
target_include_directories(helisim_campaign SYSTEM PRIVATE ${HELISIM_HDF5_INCLUDE_DIR})
target_link_libraries(helisim_campaign PRIVATE MPI::MPI_CXX ${HELISIM_HDF5_LIBRARY})
