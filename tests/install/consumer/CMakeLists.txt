# A C++ program that uses servoscope as an installed CMake package, as a
# hardware-in-the-loop rig would (tests/install/cmake_package.sh builds it).
cmake_minimum_required(VERSION 3.25)
project(servoscope_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(servoscope 0.1 REQUIRED)
add_executable(rig rig.cpp)
target_link_libraries(rig PRIVATE servoscope::core)
