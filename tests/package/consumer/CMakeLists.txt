# A flight-software-like project that uses only the installed helisim FDI package (docs/fdi.md's example).
cmake_minimum_required(VERSION 3.22)
project(fdi_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(helisim 0.1 REQUIRED)
add_executable(fdi_consumer main.cpp)
target_link_libraries(fdi_consumer PRIVATE helisim::fdi)
