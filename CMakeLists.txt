cmake_minimum_required(VERSION 3.25)
project(servoscope VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(SERVOSCOPE_WERROR "Treat warnings as errors" OFF)
option(SERVOSCOPE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SERVOSCOPE_TESTS "Build the tests" ON)
option(SERVOSCOPE_FUZZ "Build the fuzz harnesses as libFuzzer fuzzers (clang; scripts/fuzz)" OFF)
option(SERVOSCOPE_UNITY "Compile each stage's sources in batches (faster builds)" ON)
# The programs beside the tool: the corridor loop (loop/, run by the firmware
# tests and scripts/corridor) and the benchmark generators (scripts/bench).
# scripts/test's sanitizer build leaves them out: it runs no firmware test.
option(SERVOSCOPE_PROGRAMS "Build the corridor loop and the benchmark generators" ON)

# mold links the forty test programs several times faster than GNU ld (the
# sanitizer build's most of all); the same binaries with either
option(SERVOSCOPE_MOLD "Link with mold when it is installed" ON)
find_program(SERVOSCOPE_MOLD_PATH mold)
if(SERVOSCOPE_MOLD AND SERVOSCOPE_MOLD_PATH)
  add_link_options(-fuse-ld=mold)
endif()

add_compile_options(-Wall -Wextra)
if(SERVOSCOPE_WERROR)
  add_compile_options(-Werror)
endif()
if(SERVOSCOPE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SERVOSCOPE_FUZZ)
  # coverage for libFuzzer in every stage; the harnesses link the fuzzer itself
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency is a Debian package installed by scripts/bootstrap.
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
# sigrok sessions (.sr) are zip archives. Through pkg-config: Debian's libzip
# CMake package insists on the zipcmp tools, which libzip-dev does not ship.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
# The tool loads libzip when a session is first opened (src/read/zip_library.hpp),
# by the SONAME of the library found here.
find_library(LIBZIP_FILE NAMES zip HINTS ${LIBZIP_LIBRARY_DIRS} REQUIRED)
execute_process(COMMAND objdump -p "${LIBZIP_FILE}" OUTPUT_VARIABLE libzip_dynamic ERROR_QUIET)
if(libzip_dynamic MATCHES "SONAME +([^ \n]+)")
  set(LIBZIP_SONAME "${CMAKE_MATCH_1}")
else()
  message(FATAL_ERROR "servoscope: no SONAME found in ${LIBZIP_FILE} (objdump -p)")
endif()

include(GNUInstallDirs)

# The library, one target per pipeline stage (docs/guide.md: Layout). A stage links
# only the stages below it, and its headers refuse to be included from a
# stage below theirs (include/servoscope/base/stage.hpp), so a wrong include
# fails the build. None of them prints.
set(SERVOSCOPE_STAGES base para avr rp2040 read measure serial horn world check generate plot report cli)

# servoscope_stage(NAME SOURCES… [LINKS targets…]): the library of stage NAME.
function(servoscope_stage name)
  cmake_parse_arguments(PARSE_ARGV 1 S "" "" "SOURCES;LINKS")
  string(TOUPPER "${name}" upper)
  add_library(servoscope_${name} STATIC ${S_SOURCES})
  # a stage's sources compiled as one file: the headers every file includes
  # (fmt, the standard library) are parsed, and their templates
  # instantiated, once a stage, which halves the build (SERVOSCOPE_UNITY=OFF
  # for one file at a time; names private to a file must then differ
  # across its stage). Batches of 8 took 84 s of CPU for the library, one
  # batch a stage 63 s; Ninja keeps both cores busy with the other stages.
  set_target_properties(servoscope_${name} PROPERTIES UNITY_BUILD ${SERVOSCOPE_UNITY} UNITY_BUILD_BATCH_SIZE 64)
  target_include_directories(servoscope_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(servoscope_${name} PROPERTIES EXPORT_NAME ${name})
  target_compile_definitions(servoscope_${name} PRIVATE SERVOSCOPE_STAGE=SERVOSCOPE_STAGE_${upper})
  target_link_libraries(servoscope_${name} PUBLIC fmt::fmt ${S_LINKS})
endfunction()

# Boost statically: of boost_iostreams the plots need only the file
# descriptor stream, and linked as shared libraries it and its compression
# libraries (zlib, bzip2, lzma, zstd) cost every run of the tool about 2 ms
# to map before main().
set(Boost_USE_STATIC_LIBS ON)
find_package(Boost REQUIRED COMPONENTS iostreams system filesystem)
add_subdirectory(src/base)
add_subdirectory(src/para)
add_subdirectory(src/avr)
add_subdirectory(src/rp2040)
add_subdirectory(src/read)
add_subdirectory(src/measure)
add_subdirectory(src/serial)
add_subdirectory(src/horn)
add_subdirectory(src/world)
add_subdirectory(src/check)
add_subdirectory(src/generate)
add_subdirectory(src/plot)
add_subdirectory(src/report)

# Everything but the command line: what a C++ program links to use servoscope.
add_library(servoscope_core INTERFACE)
target_link_libraries(servoscope_core INTERFACE servoscope_report servoscope_plot servoscope_generate
                      servoscope_check servoscope_world servoscope_horn servoscope_serial servoscope_measure servoscope_read servoscope_avr servoscope_rp2040 servoscope_para servoscope_base)

set_target_properties(servoscope_core PROPERTIES EXPORT_NAME core)

add_subdirectory(src/cli)
if(SERVOSCOPE_PROGRAMS)
  add_subdirectory(loop)
endif()

# Installed: the tool (bin, man page, bash completion, the example specs) and,
# for C++ programs, the library as a CMake package: find_package(servoscope)
# gives servoscope::core with the public headers (component dev).
install(FILES specs/hobby-servo-180.toml specs/corridor-robot.toml specs/README.md
        DESTINATION ${CMAKE_INSTALL_DATADIR}/servoscope/specs COMPONENT tool)
install(DIRECTORY include/servoscope DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
set(servoscope_libraries servoscope_core)
foreach(stage IN LISTS SERVOSCOPE_STAGES)
  if(TARGET servoscope_${stage})
    list(APPEND servoscope_libraries servoscope_${stage})
  endif()
endforeach()
install(TARGETS ${servoscope_libraries} EXPORT servoscopeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(EXPORT servoscopeTargets NAMESPACE servoscope:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/servoscope
        COMPONENT dev)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/servoscopeConfig.cmake.in ${CMAKE_BINARY_DIR}/servoscopeConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/servoscope)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/servoscopeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/servoscopeConfig.cmake ${CMAKE_BINARY_DIR}/servoscopeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/servoscope COMPONENT dev)

# A Debian package of the tool (scripts/package): its Depends are computed by
# dpkg-shlibdeps from the libraries the binary links (and libzip's package,
# which it loads), not listed by hand.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME servoscope)
set(CPACK_PACKAGE_VENDOR "servoscope")
set(CPACK_PACKAGE_CONTACT "servoscope developers <servoscope@users.noreply.github.com>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "checks servo signals against their manufacturer's timing")
set(CPACK_PACKAGE_DESCRIPTION
    "servoscope reads simavr VCD dumps, oscilloscope and logic-analyser exports and firmware timer-register\n"
    "traces, measures every servo pulse, and checks it against a spec file: pulse width, frame period,\n"
    "lost signal, end-angle dwell, and the Para-analyzer state each pulse should command.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL tool)
set(CPACK_DEBIAN_TOOL_PACKAGE_NAME servoscope)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# libzip is loaded, not linked (src/read/zip_library.hpp), so dpkg-shlibdeps
# cannot see it: its package is named here, found from the library itself
get_filename_component(libzip_real "${LIBZIP_FILE}" REALPATH)
get_filename_component(libzip_dir "${libzip_real}" DIRECTORY)
execute_process(COMMAND dpkg -S "${libzip_dir}/${LIBZIP_SONAME}" COMMAND cut -d: -f1 OUTPUT_VARIABLE libzip_package
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(libzip_package STREQUAL "")
  set(libzip_package libzip4)
endif()
set(CPACK_DEBIAN_TOOL_PACKAGE_DEPENDS "${libzip_package}")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "simavr, sigrok-cli")
set(CPACK_DEBIAN_PACKAGE_SECTION electronics)
include(CPack)

# Benchmark input generator (scripts/bench); never part of the tool.
if(SERVOSCOPE_PROGRAMS)
  add_executable(servoscope-bench-gen bench/make_vcd.cpp)
  add_executable(servoscope-bench-csv bench/make_csv.cpp)
  add_executable(servoscope-bench-stream bench/make_servo_stream.cpp)
endif()

if(SERVOSCOPE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
