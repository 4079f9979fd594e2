# sim/: the closed loop, integrator wrapper, wind, controller, manoeuvres, scenarios, logging.
file(GLOB HELISIM_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(helisim_sim STATIC ${HELISIM_SIM_SOURCES})
target_include_directories(helisim_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(helisim_sim SYSTEM PUBLIC ${BULLET_INCLUDE_DIRS})
target_link_libraries(helisim_sim PUBLIC helisim_sensors helisim_dynamics helisim_fdi_io yaml-cpp
  SUNDIALS::arkode_shared SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared ${BULLET_LIBRARIES})
target_compile_options(helisim_sim PRIVATE ${HELISIM_WARNINGS})
# campaigns: Open MPI (initialised only under mpirun) and HDF5 (training export)
find_package(MPI REQUIRED COMPONENTS CXX)
# HDF5's C API found by hand (FindHDF5 needs the C language enabled): Debian's serial
# libhdf5-dev, else the Open MPI build that libsundials-dev pulls in
find_path(HELISIM_HDF5_INCLUDE_DIR hdf5.h PATH_SUFFIXES hdf5/serial hdf5/openmpi REQUIRED)
find_library(HELISIM_HDF5_LIBRARY NAMES hdf5_serial hdf5 hdf5_openmpi REQUIRED)
target_include_directories(helisim_sim SYSTEM PUBLIC ${HELISIM_HDF5_INCLUDE_DIR})
target_link_libraries(helisim_sim PUBLIC MPI::MPI_CXX ${HELISIM_HDF5_LIBRARY})
