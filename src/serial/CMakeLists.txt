# Value changes of a serial line to bytes (UART) and bytes to Dynamixel
# Protocol 1.0 packets, with what a goal-position write commands.
servoscope_stage(serial SOURCES uart.cpp dynamixel.cpp serial_capture.cpp LINKS servoscope_read servoscope_base)
