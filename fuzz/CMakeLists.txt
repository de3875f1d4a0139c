# One libFuzzer harness per input path (fuzz/README.md). With
# SERVOSCOPE_FUZZ (clang) they are fuzzers, run by scripts/fuzz; in every
# other build they get a plain main() that replays their seeds, their
# committed corpus and the regression inputs once, as ctest cases (so the
# ASan+UBSan build of scripts/test replays them too).
#
# fuzz/seeds/TARGET holds the hand-made seeds, readable; fuzz/corpus/TARGET.tar.xz
# what the campaigns grew from them (scripts/fuzz merges and repacks it), unpacked
# here into the build tree.
set(SERVOSCOPE_FUZZ_TARGETS vcd csv timer_trace logs spec schedule elf sr saleae run_json serial)

add_library(servoscope_fuzz_support STATIC harness.cpp capture_harness.cpp pieces_check.cpp)
target_link_libraries(servoscope_fuzz_support PUBLIC servoscope_core)
target_compile_definitions(servoscope_fuzz_support PRIVATE SERVOSCOPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The regression inputs (tests/regress) each harness replays, by file name.
set(regress_vcd "vcd-*")
set(regress_csv "csv-*")
set(regress_timer_trace "*timer_trace-*;*timer-trace-*")
set(regress_logs "sensor_log-*.csv;logs-*")
set(regress_spec "spec-*;hand-spec-*")
set(regress_schedule "schedule-*")
set(regress_elf "elf-*")
set(regress_sr "sr-*")
set(regress_saleae "saleae-*")
set(regress_run_json "run_json-*")
set(regress_serial "serial-*")

# the replay programs' main(), compiled once for all of them
add_library(servoscope_fuzz_replay_main OBJECT replay_main.cpp)

foreach(t IN LISTS SERVOSCOPE_FUZZ_TARGETS)
  # fuzz-TARGET: the libFuzzer fuzzer with SERVOSCOPE_FUZZ, else the replay
  # program; with both the fuzzers and the tests (the sanitizer build of
  # scripts/test, whose objects the fuzzers share) the replay is
  # fuzz-replay-TARGET, linked from the fuzzer's own harness object
  add_library(fuzz-${t}-harness OBJECT fuzz_${t}.cpp)
  target_link_libraries(fuzz-${t}-harness PUBLIC servoscope_fuzz_support)
  add_executable(fuzz-${t})
  target_link_libraries(fuzz-${t} PRIVATE fuzz-${t}-harness)
  if(SERVOSCOPE_FUZZ)
    target_link_options(fuzz-${t} PRIVATE -fsanitize=fuzzer)
    set(replay fuzz-replay-${t})
    if(SERVOSCOPE_TESTS)
      add_executable(${replay})
      target_link_libraries(${replay} PRIVATE fuzz-${t}-harness servoscope_fuzz_replay_main)
    endif()
  else()
    set(replay fuzz-${t})
    target_link_libraries(fuzz-${t} PRIVATE servoscope_fuzz_replay_main)
  endif()
  if(t STREQUAL "sr")
    # it writes the archives it reads (the tool itself loads libzip when needed)
    target_link_libraries(fuzz-sr PRIVATE PkgConfig::LIBZIP)
    if(TARGET fuzz-replay-sr)
      target_link_libraries(fuzz-replay-sr PRIVATE PkgConfig::LIBZIP)
    endif()
  endif()
  if(SERVOSCOPE_TESTS)
    set(inputs "")
    foreach(pattern IN LISTS regress_${t})
      file(GLOB found CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/regress/${pattern})
      list(APPEND inputs ${found})
    endforeach()
    set(archive ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}.tar.xz)
    set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${t})
    file(REMOVE_RECURSE ${corpus})
    file(MAKE_DIRECTORY ${corpus})
    file(ARCHIVE_EXTRACT INPUT ${archive} DESTINATION ${corpus})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${archive})
    add_test(NAME Fuzz.replay.${t}
             COMMAND ${replay} ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${t} ${corpus} ${inputs})
    set_tests_properties(Fuzz.replay.${t} PROPERTIES TIMEOUT 300 LABELS fuzz)
  endif()
endforeach()
if(SERVOSCOPE_TESTS)
  # the largest corpora first (ctest's order in a fresh tree: tests/CMakeLists.txt);
  # under the sanitizers they are that suite's longest tests
  set_tests_properties(Fuzz.replay.vcd Fuzz.replay.csv Fuzz.replay.timer_trace PROPERTIES COST 15)
endif()
