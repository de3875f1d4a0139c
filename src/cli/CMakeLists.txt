# The command-line tool: a thin layer over the library, one file per
# subcommand; the only user of CLI11 and the only code that prints.
add_executable(servoscope
  main.cpp measure_command.cpp check_command.cpp signals_command.cpp scan_command.cpp para_command.cpp
  spec_command.cpp generate_command.cpp plot_command.cpp plots.cpp output_file.cpp manual.cpp progress.cpp diff_command.cpp serial_command.cpp calibrate_command.cpp)
target_compile_definitions(servoscope PRIVATE SERVOSCOPE_STAGE=SERVOSCOPE_STAGE_CLI
                           SERVOSCOPE_VERSION="${PROJECT_VERSION}")
target_link_libraries(servoscope PRIVATE servoscope_core CLI11::CLI11 Threads::Threads nlohmann_json::nlohmann_json)
set_target_properties(servoscope PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# CLI11 is header-only and costs seconds a file: the commands compiled as
# one batch, which instantiates CLI11, fmt and the JSON once (24 s, where
# three batches of 7 took 57 s; Ninja starts it first, beside the library)
set_target_properties(servoscope PROPERTIES UNITY_BUILD ${SERVOSCOPE_UNITY} UNITY_BUILD_BATCH_SIZE 16)

# servoscope(1) and the bash completion, written by the binary from its own
# option definitions, so that they say what --help says.
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/servoscope.1 ${CMAKE_BINARY_DIR}/servoscope.bash-completion
  COMMAND servoscope manual --man > ${CMAKE_BINARY_DIR}/servoscope.1
  COMMAND servoscope manual --bash-completion > ${CMAKE_BINARY_DIR}/servoscope.bash-completion
  DEPENDS servoscope
  COMMENT "servoscope(1) and the bash completion, from the command line's definition")
add_custom_target(servoscope-manual ALL
  DEPENDS ${CMAKE_BINARY_DIR}/servoscope.1 ${CMAKE_BINARY_DIR}/servoscope.bash-completion)

install(TARGETS servoscope RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tool)
install(FILES ${CMAKE_BINARY_DIR}/servoscope.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT tool)
install(FILES ${CMAKE_BINARY_DIR}/servoscope.bash-completion DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME servoscope COMPONENT tool)
