# The command-line tool: a thin layer over the library, one file per
# subcommand; the only user of CLI11 and the only code that prints.
add_executable(servoscope
  main.cpp measure_command.cpp check_command.cpp signals_command.cpp scan_command.cpp para_command.cpp
  spec_command.cpp generate_command.cpp plot_command.cpp plots.cpp output_file.cpp)
target_compile_definitions(servoscope PRIVATE SERVOSCOPE_STAGE=SERVOSCOPE_STAGE_CLI)
target_link_libraries(servoscope PRIVATE servoscope_core CLI11::CLI11 Threads::Threads nlohmann_json::nlohmann_json)
set_target_properties(servoscope PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
