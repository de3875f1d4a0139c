# Capture files to time-ordered value changes: the Reader/CaptureSink
# interface, format detection, signal selection, one reader per format, the
# analog-to-edge conversion, and the logs that travel beside a capture.
servoscope_stage(read
  SOURCES file_source.cpp formats.cpp signal_select.cpp analog_edges.cpp
          timer_trace_reader.cpp sensor_log.cpp
          vcd/vcd_reader.cpp
          csv/csv_dialects.cpp csv/csv_reader.cpp
  LINKS servoscope_avr servoscope_para servoscope_base)
