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

add_compile_options(-Wall -Wextra)
if(SERVOSCOPE_WERROR)
  add_compile_options(-Werror)
endif()
if(SERVOSCOPE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency is a Debian package installed by scripts/bootstrap.
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

# The library: readers, measurement, checks and report writers. It never prints.
add_library(servoscope_core STATIC
  src/time.cpp
  src/diagnostic.cpp
  src/file_source.cpp
  src/formats.cpp
  src/vcd_reader.cpp
  src/vcd_writer.cpp
  src/schedule.cpp
  src/pulse_train.cpp
  src/analog_model.cpp
  src/waveform.cpp
  src/waveform_vcd.cpp
  src/waveform_scope_csv.cpp
  src/waveform_logic_csv.cpp
  src/waveform_timer_trace.cpp
  src/csv_dialects.cpp
  src/csv_reader.cpp
  src/analog_edges.cpp
  src/signal_select.cpp
  src/pulse_detector.cpp
  src/para.cpp
  src/spec.cpp
  src/sensor_log.cpp
  src/checker.cpp
  src/states.cpp
  src/timer1.cpp
  src/timer1_pin.cpp
  src/register_check.cpp
  src/timer_trace_reader.cpp
  src/analysis.cpp
  src/report_text.cpp
  src/report_json.cpp
  src/report_junit.cpp
)
target_include_directories(servoscope_core PUBLIC include)
target_link_libraries(servoscope_core PUBLIC fmt::fmt PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)

# Plots and the HTML report: gnuplot through gnuplot-iostream (which needs Boost).
find_package(Boost REQUIRED COMPONENTS iostreams system filesystem)
add_library(servoscope_plot STATIC
  src/plot_data.cpp
  src/plot.cpp
  src/report_html.cpp
)
target_link_libraries(servoscope_plot PUBLIC servoscope_core PRIVATE Boost::iostreams Boost::system Boost::filesystem)

# The command-line tool: a thin layer over the library; only it includes CLI11.
add_executable(servoscope
  src/cli/main.cpp
  src/cli/measure_command.cpp
  src/cli/check_command.cpp
  src/cli/signals_command.cpp
  src/cli/para_command.cpp
  src/cli/spec_command.cpp
  src/cli/generate_command.cpp
  src/cli/plot_command.cpp
  src/cli/plots.cpp
  src/cli/output_file.cpp
)
target_link_libraries(servoscope PRIVATE servoscope_core servoscope_plot CLI11::CLI11 Threads::Threads nlohmann_json::nlohmann_json)
set_target_properties(servoscope PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Benchmark input generator (scripts/bench); never part of the tool.
add_executable(servoscope-bench-gen bench/make_vcd.cpp)
add_executable(servoscope-bench-csv bench/make_csv.cpp)

if(SERVOSCOPE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
