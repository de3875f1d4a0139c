# Waveforms from a spec and a schedule: the pulse train, the analog model of a
# scope front end, one writer per output format.
servoscope_stage(generate
  SOURCES schedule.cpp pulse_train.cpp analog_model.cpp vcd_writer.cpp waveform.cpp
          waveform_vcd.cpp waveform_scope_csv.cpp waveform_logic_csv.cpp waveform_timer_trace.cpp dynamixel_line.cpp
  LINKS servoscope_check servoscope_read servoscope_base)
