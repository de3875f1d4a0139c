# servoscope-corridor: the closed corridor loop (docs/corridor.md), a program
# of its own on Debian's libsimavr (libsimavr-dev). Not part of the library
# nor of the tool: built when libsimavr is there, run through scripts/corridor.
find_path(SIMAVR_INCLUDE_DIR sim_avr.h PATH_SUFFIXES simavr)
find_library(SIMAVR_LIBRARY simavr)
if(NOT SIMAVR_INCLUDE_DIR OR NOT SIMAVR_LIBRARY)
  message(STATUS "libsimavr not found: servoscope-corridor (the corridor loop) is not built")
  return()
endif()
add_executable(servoscope-corridor corridor_loop.cpp)
target_include_directories(servoscope-corridor PRIVATE ${SIMAVR_INCLUDE_DIR} ${SIMAVR_INCLUDE_DIR}/avr)
target_link_libraries(servoscope-corridor PRIVATE servoscope_generate servoscope_check servoscope_world servoscope_horn
                      CLI11::CLI11 ${SIMAVR_LIBRARY})
# simavr's headers are C, with warnings of their own
target_compile_options(servoscope-corridor PRIVATE -Wno-pedantic)
set_target_properties(servoscope-corridor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
