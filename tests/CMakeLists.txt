find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per module; all share the helpers in support.hpp.
# The suites mirror the stages: tests/STAGE/test_*.cpp.
# GoogleTest, fmt and nlohmann-json are parsed once for all of them: a
# precompiled header made with the first suite and reused by the others.
# Regular expressions are compiled once, in text_match.cpp (each file that
# instantiated <regex> itself was among the slowest of the build).
#
# The suites' own code is compiled at -O0 and without the sanitizers: the
# library under test keeps its build's flags (-O2 in the plain build, ASan,
# UBSan and the fuzzer's coverage in the sanitizer build), and the suites,
# half of every build's objects, compile in about 70 % of the time
# (test_serial.cpp: 6.5 s at -O0, 9.1 s at -O1, each with its precompiled
# header).
#
# SERVOSCOPE_TEST_OBJECTS=DIR: link the suites from the objects a plain build
# tree DIR compiled, instead of compiling them again. scripts/test's
# sanitizer build does: the same test code runs against the sanitized
# library and binary, and that build compiles only what it sanitizes (GCC's
# objects link with clang's, as Debian's GoogleTest already does). The plain
# tree lists each suite's objects in DIR/test-objects/; ctest then points
# the suites at this tree's binary (SERVOSCOPE_BINARY, tests/support.hpp).
set(SERVOSCOPE_TEST_OBJECTS "" CACHE PATH "a plain build tree whose compiled test suites this tree links")
if(SERVOSCOPE_TEST_OBJECTS AND NOT EXISTS ${SERVOSCOPE_TEST_OBJECTS}/test-objects/servoscope_test_support.txt)
  message(FATAL_ERROR "SERVOSCOPE_TEST_OBJECTS=${SERVOSCOPE_TEST_OBJECTS}: no test-objects/ there (configure and build that plain tree first)")
endif()

# servoscope_test_sources(TARGET SOURCE…): TARGET compiled from SOURCE, or
# linked from the objects SERVOSCOPE_TEST_OBJECTS lists for it
function(servoscope_test_sources target)
  if(SERVOSCOPE_TEST_OBJECTS)
    set(list ${SERVOSCOPE_TEST_OBJECTS}/test-objects/${target}.txt)
    file(STRINGS ${list} objects)
    # the plain tree's suite gains or loses a file: this tree configures again
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${list})
    set_source_files_properties(${objects} PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
    target_sources(${target} PRIVATE ${objects})
    set_target_properties(${target} PROPERTIES LINKER_LANGUAGE CXX)
  else()
    target_sources(${target} PRIVATE ${ARGN})
    target_compile_options(${target} PRIVATE -O0 -g0)
    if(SERVOSCOPE_SANITIZE OR SERVOSCOPE_FUZZ)
      # a sanitizer tree that compiles its own suites: uninstrumented, as
      # scripts/test's, which links the plain tree's
      target_compile_options(${target} PRIVATE -fno-sanitize=all)
    endif()
    # (the precompiled header is among the first suite's objects, and no object to link)
    file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/test-objects/${target}.txt
         CONTENT "$<JOIN:$<FILTER:$<TARGET_OBJECTS:${target}>,EXCLUDE,\.gch$>,\n>\n")
  endif()
endfunction()

add_library(servoscope_test_support STATIC)
servoscope_test_sources(servoscope_test_support text_match.cpp)
set(servoscope_pch_owner "")
function(servoscope_test stage name)
  add_executable(${name})
  servoscope_test_sources(${name} ${stage}/${name}.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE servoscope_core servoscope_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE
    SERVOSCOPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SERVOSCOPE_BINARY="$<TARGET_FILE:servoscope>")
  if(NOT SERVOSCOPE_TEST_OBJECTS)
    # GCC 12's false alarms on std::string concatenation (GCC bugs 105329,
    # 105651), which the precompiled header's inlining brings out in the tests
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${name} PRIVATE -Wno-array-bounds -Wno-restrict -Wno-stringop-overflow)
    endif()
    if(servoscope_pch_owner STREQUAL "")
      target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <fmt/format.h> <nlohmann/json.hpp> <filesystem> <string> <vector>)
      set(servoscope_pch_owner ${name} PARENT_SCOPE)
    else()
      target_precompile_headers(${name} REUSE_FROM ${servoscope_pch_owner})
    endif()
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "SERVOSCOPE_BINARY=${CMAKE_BINARY_DIR}/servoscope")
endfunction()

servoscope_test(base test_time)
servoscope_test(base test_huge_pages)
servoscope_test(read test_vcd_reader)
servoscope_test(read test_signal_select)
servoscope_test(read test_sigrok_session)
target_link_libraries(test_sigrok_session PRIVATE PkgConfig::LIBZIP)  # it writes sessions
servoscope_test(measure test_pulse)
servoscope_test(horn test_horn)
servoscope_test(horn test_calibration)
servoscope_test(world test_world)
servoscope_test(check test_spec)
servoscope_test(check test_checker)
servoscope_test(check test_long_captures)
add_dependencies(test_long_captures servoscope)
servoscope_test(cli test_cli)
servoscope_test(cli test_trust)
servoscope_test(cli test_regress)
servoscope_test(cli test_limits)
servoscope_test(cli test_channels)
servoscope_test(cli test_manual)
servoscope_test(cli test_ci)
servoscope_test(cli test_watch)
servoscope_test(cli test_rp2040)
servoscope_test(cli test_calibrate)
add_dependencies(test_watch servoscope)
add_dependencies(test_ci servoscope)
add_dependencies(test_manual servoscope servoscope-manual)
add_dependencies(test_channels servoscope)
add_dependencies(test_limits servoscope)
add_dependencies(test_regress servoscope)
add_dependencies(test_trust servoscope)
add_dependencies(test_cli servoscope)

# Firmware in the loop: avr-gcc + simavr regenerate the committed captures,
# which must pass; each firmware fault must fail with its rule.
add_test(NAME simavr.captures_reproduce_and_pass
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware/simavr_capture.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:servoscope>)
add_test(NAME simavr.firmware_faults_are_caught
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware/simavr_faults.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:servoscope>)
add_test(NAME simavr.firmware_styles_judged_for_the_right_reason
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware/simavr_styles.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:servoscope>)
add_test(NAME simavr.probes_pin_simavr_behaviour
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware/simavr_probes.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:servoscope>)
add_test(NAME simavr.dynamixel_corridor_passes_and_its_fault_fails
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware/simavr_dynamixel.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:servoscope>)
set_tests_properties(simavr.captures_reproduce_and_pass simavr.firmware_faults_are_caught
                     simavr.firmware_styles_judged_for_the_right_reason simavr.probes_pin_simavr_behaviour
                     simavr.dynamixel_corridor_passes_and_its_fault_fails
                     PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS firmware)
servoscope_test(para test_para)
servoscope_test(check test_states)
servoscope_test(check test_diff)
add_dependencies(test_diff servoscope)
servoscope_test(check test_sources)
servoscope_test(read test_csv_reader)
servoscope_test(read test_pieces)
target_link_libraries(test_pieces PRIVATE servoscope_fuzz_support)
target_include_directories(test_pieces PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
target_compile_definitions(test_pieces PRIVATE SERVOSCOPE_FUZZ_CORPUS="${PROJECT_BINARY_DIR}/fuzz/corpus")
add_dependencies(test_pieces servoscope)
servoscope_test(read test_firmware_elf)
servoscope_test(avr test_timer)
servoscope_test(avr test_timer_pin)
servoscope_test(rp2040 test_pwm_pin)
servoscope_test(generate test_generate)
servoscope_test(generate test_layouts)
add_dependencies(test_layouts servoscope)
servoscope_test(plot test_plot)
servoscope_test(serial test_serial)
add_dependencies(test_serial servoscope)

add_dependencies(test_plot servoscope)
# The VCDs the generator writes, read by sigrok-cli, vcd2fst and simavr.
add_test(NAME generate.vcd_read_by_other_tools
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/generate/generated_vcd_tools.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:servoscope>)
set_tests_properties(generate.vcd_read_by_other_tools PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Installed like any tool: the tree `cmake --install` writes, the CMake
# package a C++ rig links, and the Debian package cpack builds.
set(install_flags "")
if(SERVOSCOPE_SANITIZE)
  set(install_flags "-fsanitize=address,undefined")
endif()
add_test(NAME install.tree_works_from_its_prefix
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/installed_tree.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
add_test(NAME install.cmake_package_links_a_rig
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/cmake_package.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
                 ${CMAKE_CXX_COMPILER} "${install_flags}")
add_test(NAME install.debian_package
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/debian_package.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(install.tree_works_from_its_prefix install.cmake_package_links_a_rig install.debian_package
                     PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS install)

# The JSON reports against their schema (docs/schema/), the contract for scripts.
add_test(NAME report.json_matches_its_schema
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report/json_schema.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:servoscope>)
set_tests_properties(report.json_matches_its_schema PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The CI job of ci/ (GitHub Actions and GitLab), run as GitHub would.
add_test(NAME ci.firmware_job
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ci/firmware_job.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(ci.firmware_job PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS install)

# The closed corridor loop: the firmware steers a simulated robot in each
# world of worlds/, and check --world judges where it went.
add_test(NAME corridor.worlds_give_their_expected_outcomes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware/corridor_loop.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:servoscope>)
set_tests_properties(corridor.worlds_give_their_expected_outcomes PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS firmware)
if(TARGET servoscope-corridor)
  add_dependencies(test_cli servoscope-corridor)
endif()

# RP2040 firmware in the loop: the corridor controller under rp2040js.
add_test(NAME rp2040.corridor_under_rp2040js
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware/rp2040_corridor.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:servoscope>)
set_tests_properties(rp2040.corridor_under_rp2040js PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS firmware)

# avr8js as a second AVR simulator: its artefact named, the chip's pin judged.
add_test(NAME avr8js.corridor_artefact_named
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware/avr8js_corridor.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:servoscope>)
set_tests_properties(avr8js.corridor_artefact_named PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS firmware)

# servoscope diff on two builds of the corridor firmware.
add_test(NAME simavr.diff_finds_a_moved_table_entry
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware/simavr_diff.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:servoscope>)
set_tests_properties(simavr.diff_finds_a_moved_table_entry PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS firmware)

# The longest first: a fresh tree has no timings of its own yet, and ctest
# then orders by COST (seconds, measured alone). Started last, the RP2040
# runs would make the suite's tail on one core.
set_tests_properties(rp2040.corridor_under_rp2040js PROPERTIES COST 25)
set_tests_properties(simavr.diff_finds_a_moved_table_entry PROPERTIES COST 20)
set_tests_properties(simavr.firmware_faults_are_caught PROPERTIES COST 20)
set_tests_properties(ci.firmware_job simavr.captures_reproduce_and_pass install.cmake_package_links_a_rig
                     corridor.worlds_give_their_expected_outcomes simavr.firmware_styles_judged_for_the_right_reason
                     PROPERTIES COST 8)
