# python/: the `helisim` Python package. The extension (_helisim) and the package's Python files are
# put together in <build>/python/helisim, so that PYTHONPATH=<build>/python imports the build tree's
# module without an install step; `cmake --install` puts the same package into the interpreter's
# platform site directory under the prefix (lib/python3/dist-packages on Debian).
# A Python extension is a shared object: the static libraries it links are compiled
# position-independent, without semantic interposition (so that -fPIC inlines and runs like the
# executables' default -fPIE). The executables and tests link the same libraries.
set(HELISIM_PYTHON_LINKED_LIBRARIES helisim_common helisim_common_yaml helisim_module helisim_dynamics helisim_sensors helisim_fdi
    helisim_fdi_io helisim_logs helisim_sim helisim_campaign helisim_plot helisim_cli)
set_target_properties(${HELISIM_PYTHON_LINKED_LIBRARIES} PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(lib ${HELISIM_PYTHON_LINKED_LIBRARIES})
  target_compile_options(${lib} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
endforeach()

set(HELISIM_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/helisim)
file(GLOB HELISIM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimization of the bindings (the simulator's code is in the static
# libraries, compiled as for the executables; LTO would only lengthen the link)
pybind11_add_module(helisim_python MODULE NO_EXTRAS ${HELISIM_PYTHON_SOURCES})
target_link_libraries(helisim_python PRIVATE helisim_cli helisim_campaign helisim_sim helisim_fdi_io)
target_include_directories(helisim_python PRIVATE ${PROJECT_SOURCE_DIR})
# the reader of training.h5 (src/training_data.cpp) calls HDF5 itself: the command line loads HDF5
# only as a module, on the first export (campaign/hdf5_module.cpp)
target_include_directories(helisim_python SYSTEM PRIVATE ${HELISIM_HDF5_INCLUDE_DIR})
target_link_libraries(helisim_python PRIVATE ${HELISIM_HDF5_LIBRARY})
target_compile_options(helisim_python PRIVATE ${HELISIM_WARNINGS})
set_target_properties(helisim_python PROPERTIES OUTPUT_NAME _helisim LIBRARY_OUTPUT_DIRECTORY ${HELISIM_PYTHON_PACKAGE_DIR})

# the pure-Python part, copied beside the extension at every build
file(GLOB HELISIM_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/helisim/*.py)
set(copied "")
foreach(f ${HELISIM_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${HELISIM_PYTHON_PACKAGE_DIR}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${f}
                     ${HELISIM_PYTHON_PACKAGE_DIR}/${name} DEPENDS ${f} VERBATIM)
  list(APPEND copied ${HELISIM_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(helisim_python_files ALL DEPENDS ${copied})
add_dependencies(helisim_python helisim_python_files)

if(NOT HELISIM_PYTHON_INSTALL_DIR)
  # relative to the prefix: Debian's interpreter looks in <prefix>/lib/python3.X/dist-packages for
  # /usr and /usr/local; elsewhere the interpreter's own scheme (lib/python3.X/site-packages)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
            "import sys, sysconfig; v = '%d.%d' % sys.version_info[:2]; print('lib/python' + v + '/dist-packages' if 'deb_system' in sysconfig.get_scheme_names() else sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '', 'base': ''}).lstrip('/'))"
    OUTPUT_VARIABLE HELISIM_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
install(TARGETS helisim_python LIBRARY DESTINATION ${HELISIM_PYTHON_INSTALL_DIR}/helisim)
install(FILES ${HELISIM_PYTHON_FILES} DESTINATION ${HELISIM_PYTHON_INSTALL_DIR}/helisim)

if(HELISIM_BUILD_TESTS)
  # the pytest suite (python/tests), with the build tree's package and CLI
  add_test(NAME python_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_pytest PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;HELISIM_BINARY=$<TARGET_FILE:helisim>;HELISIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};HELISIM_BUILD_DIR=${PROJECT_BINARY_DIR};HELISIM_PYTHON_INSTALL_DIR=${HELISIM_PYTHON_INSTALL_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
