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

# The library, one target per pipeline stage (README: Layout). A stage links
# only the stages below it, and its headers refuse to be included from a
# stage below theirs (include/servoscope/base/stage.hpp), so a wrong include
# fails the build. None of them prints.
set(SERVOSCOPE_STAGES base para avr read measure check generate plot report cli)

# servoscope_stage(NAME SOURCES… [LINKS targets…]): the library of stage NAME.
function(servoscope_stage name)
  cmake_parse_arguments(PARSE_ARGV 1 S "" "" "SOURCES;LINKS")
  string(TOUPPER "${name}" upper)
  add_library(servoscope_${name} STATIC ${S_SOURCES})
  target_include_directories(servoscope_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_compile_definitions(servoscope_${name} PRIVATE SERVOSCOPE_STAGE=SERVOSCOPE_STAGE_${upper})
  target_link_libraries(servoscope_${name} PUBLIC fmt::fmt ${S_LINKS})
endfunction()

find_package(Boost REQUIRED COMPONENTS iostreams system filesystem)
add_subdirectory(src/base)
add_subdirectory(src/para)
add_subdirectory(src/avr)
add_subdirectory(src/read)
add_subdirectory(src/measure)
add_subdirectory(src/check)
add_subdirectory(src/generate)
add_subdirectory(src/plot)
add_subdirectory(src/report)

# Everything but the command line: what a C++ program links to use servoscope.
add_library(servoscope_core INTERFACE)
target_link_libraries(servoscope_core INTERFACE servoscope_report servoscope_plot servoscope_generate
                      servoscope_check servoscope_measure servoscope_read servoscope_avr servoscope_para servoscope_base)

add_subdirectory(src/cli)

# Benchmark input generator (scripts/bench); never part of the tool.
add_executable(servoscope-bench-gen bench/make_vcd.cpp)
add_executable(servoscope-bench-csv bench/make_csv.cpp)

if(SERVOSCOPE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
