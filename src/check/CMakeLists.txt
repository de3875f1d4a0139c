# The spec, the rules, the per-state checks, the register rule, the
# pipeline that wires one capture to them (pipeline.cpp; its stages: the
# state sources, state_sources.hpp, and the timer registers, timer_stage.cpp), the scan of every channel, and
# the diff of two runs of the same firmware (pulses, or a bus).
servoscope_stage(check
  SOURCES spec.cpp world_file.cpp bench.cpp checker.cpp states.cpp register_check.cpp timer_stage.cpp horn_stage.cpp displacement_stage.cpp pipeline.cpp scan.cpp diff.cpp bus_diff.cpp serial_check.cpp
  LINKS servoscope_world servoscope_horn servoscope_serial servoscope_measure servoscope_read servoscope_avr servoscope_para servoscope_base)
target_link_libraries(servoscope_check PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
