# Value changes to pulses: widths, periods and their statistics.
servoscope_stage(measure SOURCES pulse_detector.cpp LINKS servoscope_read servoscope_base)
